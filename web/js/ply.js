// Parses the binary little-endian PLY of `isocloud points` (and /cloud.ply).
// The header is read generically: each vertex property's type gives its
// offset in the record, so an extra property (the `field` of color_by) needs
// no change here. The records stay interleaved, as the GPU takes them: no
// per-value copying, which was most of the time of a large cloud.

const sizes = { char: 1, uchar: 1, int8: 1, uint8: 1, short: 2, ushort: 2, int16: 2, uint16: 2,
  int: 4, uint: 4, int32: 4, uint32: 4, float: 4, float32: 4, double: 8, float64: 8 };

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
      properties[words[2]] = { offset: stride, type: words[1] };
      stride += size;
    }
  }
  if (count < 0) throw new Error('PLY file without a vertex element');
  return { count, stride, properties };
}

// The offset of property `name`, checked to be of `type` and followed by
// the `more` properties of the same type (x then y, z; flags then depth, ...).
function offsetOf(layout, type, names) {
  const first = layout.properties[names[0]];
  if (!first) throw new Error(`PLY file without property ${names[0]}`);
  names.forEach((name, k) => {
    const p = layout.properties[name];
    if (!p || p.type !== type || p.offset !== first.offset + k * sizes[type])
      throw new Error(`PLY properties ${names.join(', ')} must be consecutive ${type}s`);
  });
  return first.offset;
}

// Returns the cloud with its records as they came, copied once to a
// 4-byte aligned buffer that both the GPU (interleaved attributes) and the
// page read: {count, stride (bytes), floats (Float32Array) and bytes
// (Uint8Array) over the records, at: {position, normal, field (-1: none)}
// in floats and {info} in bytes (flags, depth, kind, object)}. The points
// are in isocloud's layout (float x, y, z, nx, ny, nz, uchar flags, depth,
// kind, object, then an optional float field); throws otherwise, or on a
// malformed or truncated file.
export function parsePly(buffer) {
  const bytes = new Uint8Array(buffer);
  const { text, start } = headerOf(bytes);
  const layout = layoutOf(text);
  if (start + layout.count * layout.stride > bytes.length) throw new Error('PLY file shorter than its header says');
  if (layout.stride % 4 !== 0) throw new Error('PLY records must be a whole number of floats');
  // isocloud pads its header to a multiple of 4 bytes: its records are used in place.
  const records = start % 4 === 0 ? buffer : bytes.slice(start, start + layout.count * layout.stride).buffer;
  const first = start % 4 === 0 ? start : 0, floats = layout.count * layout.stride / 4;
  const field = layout.properties.field;
  return {
    count: layout.count,
    stride: layout.stride,
    floats: new Float32Array(records, first, floats),
    bytes: new Uint8Array(records, first, layout.count * layout.stride),
    at: {
      position: offsetOf(layout, 'float', ['x', 'y', 'z']) / 4,
      normal: offsetOf(layout, 'float', ['nx', 'ny', 'nz']) / 4,
      field: field ? offsetOf(layout, 'float', ['field']) / 4 : -1,
      info: offsetOf(layout, 'uchar', ['flags', 'depth', 'kind', 'object']),
    },
  };
}

// Point i's coordinate k (0: x, 1: y, 2: z) and plot depth.
export const coordinate = (cloud, i, k) => cloud.floats[i * cloud.stride / 4 + cloud.at.position + k];
export const depthOf = (cloud, i) => cloud.bytes[i * cloud.stride + cloud.at.info + 1];
