// Parses the binary little-endian PLY of `isocloud points` (and /cloud.ply).
// The header is read generically: each vertex property's type gives its
// offset in the record, so an extra property (the `field` of color_by) or a
// reordering needs no change here.

const sizes = { char: 1, uchar: 1, int8: 1, uint8: 1, short: 2, ushort: 2, int16: 2, uint16: 2,
  int: 4, uint: 4, int32: 4, uint32: 4, float: 4, float32: 4, double: 8, float64: 8 };

const readers = {
  1: (view, at, signed) => (signed ? view.getInt8(at) : view.getUint8(at)),
  2: (view, at, signed) => (signed ? view.getInt16(at, true) : view.getUint16(at, true)),
  4: (view, at, signed, float) => (float ? view.getFloat32(at, true) : signed ? view.getInt32(at, true) : view.getUint32(at, true)),
  8: (view, at) => view.getFloat64(at, true),
};

// The header's text up to and including "end_header\n", and where the records start.
function headerOf(bytes) {
  const limit = Math.min(bytes.length, 64 * 1024);
  const text = new TextDecoder('latin1').decode(bytes.subarray(0, limit));
  const end = text.indexOf('end_header\n');
  if (!text.startsWith('ply\n') || end < 0) throw new Error('not a PLY file');
  return { text: text.slice(0, end), start: end + 'end_header\n'.length };
}

// The vertex element's count and its properties with their offsets.
function layoutOf(text) {
  let count = -1, stride = 0, inVertex = false;
  const properties = {};
  for (const line of text.split('\n')) {
    const words = line.trim().split(/\s+/);
    if (words[0] === 'format' && words[1] !== 'binary_little_endian') throw new Error(`unsupported PLY format ${words[1]}`);
    if (words[0] === 'element') {
      inVertex = words[1] === 'vertex';
      if (inVertex) count = Number(words[2]);
      else if (Number(words[2]) > 0) throw new Error(`unsupported PLY element ${words[1]}`);
    } else if (words[0] === 'property' && inVertex) {
      const size = sizes[words[1]];
      if (!size) throw new Error(`unsupported PLY property type ${words[1]}`);
      properties[words[2]] = { offset: stride, size, signed: !words[1].startsWith('u') && words[1] !== 'float',
        float: words[1].startsWith('float') };
      stride += size;
    }
  }
  if (count < 0) throw new Error('PLY file without a vertex element');
  return { count, stride, properties };
}

// Copies property `name` of every record into a new array of type `Type`
// (all zeros when the file has no such property).
function column(view, start, layout, name, Type) {
  const out = new Type(layout.count);
  const p = layout.properties[name];
  if (!p) return out;
  const read = readers[p.size];
  for (let i = 0, at = start + p.offset; i < layout.count; ++i, at += layout.stride) out[i] = read(view, at, p.signed, p.float);
  return out;
}

// Interleaves three columns into one array of triples.
function triples(a, b, c) {
  const out = new Float32Array(a.length * 3);
  for (let i = 0; i < a.length; ++i) { out[3 * i] = a[i]; out[3 * i + 1] = b[i]; out[3 * i + 2] = c[i]; }
  return out;
}

// Returns {count, position, normal (Float32Array triples), flags, depth,
// kind, object (Uint8Array), field (Float32Array or null)}. Throws on a
// malformed or truncated file.
export function parsePly(buffer) {
  const bytes = new Uint8Array(buffer);
  const { text, start } = headerOf(bytes);
  const layout = layoutOf(text);
  if (start + layout.count * layout.stride > bytes.length) throw new Error('PLY file shorter than its header says');
  const view = new DataView(buffer);
  const get = (name, Type = Float32Array) => column(view, start, layout, name, Type);
  return {
    count: layout.count,
    position: triples(get('x'), get('y'), get('z')),
    normal: triples(get('nx'), get('ny'), get('nz')),
    flags: get('flags', Uint8Array),
    depth: get('depth', Uint8Array),
    kind: get('kind', Uint8Array),
    object: get('object', Uint8Array),
    field: layout.properties.field ? get('field') : null,
  };
}
