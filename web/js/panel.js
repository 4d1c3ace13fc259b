// The side panel: library list, formula box and its error, parameter
// sliders, engine, clip, colour and curve settings, downloads and figures.
// It holds no state of its own beyond the DOM; it reports changes through
// the handlers it is given.

const $ = (id) => document.getElementById(id);

// The range a parameter's slider spans about its value.
function sliderRange(value) {
  const span = value === 0 ? 2 : 2 * Math.abs(value);
  return { min: value - span, max: value + span, step: span / 200 };
}

export class Panel {
  // handlers: surface(name), formula(text), parameter(name, value, final),
  // engine(), clip(), style(), png().
  constructor(handlers) {
    this.handlers = handlers;
    $('surfaces').addEventListener('change', () => handlers.surface($('surfaces').value));
    $('apply').addEventListener('click', () => handlers.formula($('formula').value.trim()));
    $('formula').addEventListener('keydown', (e) => {
      if (e.key === 'Enter' && (e.ctrlKey || e.metaKey)) { e.preventDefault(); handlers.formula($('formula').value.trim()); }
    });
    for (const id of ['depth', 'test']) $(id).addEventListener('change', () => handlers.engine());
    for (const id of ['clip', 'clip-axis', 'clip-flip', 'clip-position']) $(id).addEventListener('input', () => handlers.clip());
    $('color-by').addEventListener('change', () => handlers.style());
    for (const id of ['intersect', 'contour', 'levels'])
      $(id).addEventListener('keydown', (e) => { if (e.key === 'Enter') handlers.style(); });
    for (const id of ['intersect', 'contour', 'levels']) $(id).addEventListener('change', () => handlers.style());
    $('download-png').addEventListener('click', () => handlers.png());
  }

  setSurfaces(surfaces) {
    $('surfaces').replaceChildren(...surfaces.map((s) => new Option(`${s.name} — ${s.title}`, s.name)));
  }

  // Shows a surface's entry (api.getSurface's) and builds its sliders.
  showSurface(entry) {
    $('surfaces').value = entry.name;
    $('description').textContent = entry.name ? entry.description : '';
    $('formula').value = entry.formula ?? '';
    const sliders = entry.parameters.map((p) => this.slider(p));
    $('parameters').replaceChildren(...sliders);
  }

  slider({ name, value }) {
    const { min, max, step } = sliderRange(value);
    const label = document.createElement('label');
    label.className = 'parameter';
    const out = document.createElement('output');
    out.textContent = String(value);
    const input = Object.assign(document.createElement('input'), { type: 'range', min, max, step, value });
    input.dataset.name = name;
    input.addEventListener('input', () => { out.textContent = input.value; this.handlers.parameter(name, Number(input.value), false); });
    input.addEventListener('change', () => this.handlers.parameter(name, Number(input.value), true));
    label.append(name, out, input);
    return label;
  }

  // The error under the formula box (an ApiError or null to clear it).
  showError(error) {
    $('error').hidden = !error;
    $('error').textContent = error ? error.message : '';
  }

  get depth() { return Number($('depth').value); }
  set depth(d) { $('depth').value = String(d); }
  set maxDepth(d) { $('depth').max = String(d); }
  get test() { return $('test').value; }

  // The clip plane's settings: {on, axis (0..2), fraction (0..1 across the box), flip}.
  get clip() {
    return { on: $('clip').checked, axis: 'xyz'.indexOf($('clip-axis').value), fraction: Number($('clip-position').value) / 1000,
      flip: $('clip-flip').checked };
  }
  toggleClip() { $('clip').checked = !$('clip').checked; this.handlers.clip(); }

  // {colorBy, intersect[], contour, levels} as the cloud request takes them.
  get style() {
    const intersect = $('intersect').value.trim();
    return { colorBy: $('color-by').value, intersect: intersect ? [intersect] : [], contour: $('contour').value.trim(),
      levels: $('levels').value.replace(/\s+/g, '') };
  }

  setPlyUrl(url) { $('download-ply').href = url; }

  // Rows of [label, value].
  setFigures(rows) {
    $('figures').replaceChildren(...rows.map(([k, v]) => {
      const tr = document.createElement('tr');
      tr.append(Object.assign(document.createElement('td'), { textContent: k }),
        Object.assign(document.createElement('td'), { textContent: v }));
      return tr;
    }));
  }
}
