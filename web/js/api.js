// The calls to the isocloud view server (docs/viewer.md): surfaces, clouds
// as PLY, and the server-rendered PNG. Errors come back as ApiError.

import { parsePly } from './ply.js';

// A failed request: the server's message (with the formula's caret line
// when it is a formula error), its HTTP status, and line/column (1-based) if any.
export class ApiError extends Error {
  constructor(status, message, line, column) {
    super(message);
    this.status = status;
    this.line = line;
    this.column = column;
  }
  get cancelled() { return this.status === 409 || this.name === 'AbortError'; }
}

async function failure(response) {
  let body = {};
  try { body = await response.json(); } catch { body = { error: `${response.status} ${response.statusText}` }; }
  return new ApiError(response.status, body.error ?? `HTTP ${response.status}`, body.line, body.column);
}

async function fetchOk(url, options) {
  let response;
  try {
    response = await fetch(url, options);
  } catch (e) {
    if (e.name === 'AbortError') { const a = new ApiError(0, 'aborted'); a.name = 'AbortError'; throw a; }
    throw new ApiError(0, `cannot reach the server: ${e.message}`);
  }
  if (!response.ok) throw await failure(response);
  return response;
}

// The library, the limits and what the server was started with.
export async function getSurfaces() {
  return (await fetchOk('/api/surfaces')).json();
}

// One surface (a library name or a typed formula) with its formula text;
// `parameters` maps names to values.
export async function getSurface(surface, parameters = {}) {
  const query = new URLSearchParams({ surface });
  for (const [name, value] of Object.entries(parameters)) query.append(`p.${name}`, String(value));
  return (await fetchOk(`/api/surface?${query}`)).json();
}

const joined = (numbers) => numbers.map((v) => Number(v.toPrecision(9))).join(',');

// The query string of a cloud (and of a render: it takes the same keys)
// from a request description: {surface, parameters, box, depth, test,
// prune, region, halfSpaces[] ([nx,ny,nz,offset] each), intersect[],
// colorBy, contour, levels, client, seq}.
export function cloudQuery(r) {
  const q = new URLSearchParams({ surface: r.surface });
  for (const [name, value] of Object.entries(r.parameters ?? {})) q.append(`p.${name}`, String(value));
  if (r.box) q.set('box', joined(r.box));
  if (r.depth !== undefined) q.set('depth', String(r.depth));
  if (r.test) q.set('test', r.test);
  if (r.prune === false) q.set('prune', '0');
  if (r.region) q.set('region', joined(r.region));
  for (const h of r.halfSpaces ?? []) q.append('half_space', joined(h));
  for (const g of r.intersect ?? []) q.append('intersect', g);
  if (r.colorBy) q.set('color_by', r.colorBy);
  if (r.contour) { q.set('contour', r.contour); if (r.levels) q.set('levels', r.levels); }
  if (r.client) { q.set('client', r.client); q.set('seq', String(r.seq)); }
  return q;
}

const numbers = (text) => (text ? text.split(',').map(Number) : null);

// Fetches and parses a cloud. Resolves to {cloud (parsePly's), points,
// engineMs, box, depth, stopped, fieldRange, levels, requestMs}; `signal` aborts it.
export async function getCloud(request, signal) {
  const started = performance.now();
  const response = await fetchOk(`/cloud.ply?${cloudQuery(request)}`, { signal });
  const buffer = await response.arrayBuffer();
  const h = (name) => response.headers.get(`X-Isocloud-${name}`);
  return {
    cloud: parsePly(buffer),
    points: Number(h('Points')),
    engineMs: Number(h('Engine-Ms')),
    box: numbers(h('Box')) ?? request.box,
    depth: Number(h('Depth') ?? request.depth),
    stopped: h('Stopped') ?? 'finished',
    fieldRange: Number(h('Field-Range') ?? 1) || 1,
    levels: h('Levels')?.split(';')[0] ?? null,  // the (first) contour's levels, given or chosen
    requestMs: performance.now() - started,
  };
}

// The server's full-quality picture of `request` seen by `view`
// ({width, height, eye, target, fov, orthographic}), as a Blob.
export async function getRender(request, view) {
  const q = cloudQuery({ ...request, client: undefined });
  q.set('width', String(view.width));
  q.set('height', String(view.height));
  q.set('eye', joined(view.eye));
  q.set('target', joined(view.target));
  q.set('fov', String(view.fov));
  if (view.orthographic) q.set('orthographic', '1');
  return (await fetchOk(`/render.png?${q}`)).blob();
}

// The URL of the cloud's PLY, for the download link.
export function cloudUrl(request) {
  return `/cloud.ply?${cloudQuery({ ...request, client: undefined })}`;
}
