// Schedules refinement: ~120 ms after the camera stops, plans what the view
// needs (refine.js), drops the layers finer than it needs, and asks for
// the visible region at the needed depth, one level coarser first when
// that is still finer than the base (a quarter of the points: refined
// points on screen sooner, with no gaps, then the full detail); a newer
// request cancels the older one on the server (its seq) and here (its fetch).

import { getCloud } from './api.js';
import { frontPoints, plan } from './refine.js';
import { inside } from './layers.js';

const SETTLE_MS = 120;

export class Refinement {
  constructor(viewer) {
    this.viewer = viewer;
    Object.assign(this, { timer: null, inFlight: null, stoppedAt: 0, count: 0, lastMs: null, firstMs: null,
      lastResult: null, paused: false, lastPlan: null, generation: 0 });
  }

  get pending() { return this.timer !== null || this.inFlight !== null; }

  cameraMoved() {
    ++this.generation;  // ends the stages of the view before
    this.stoppedAt = performance.now();
    clearTimeout(this.timer);
    this.timer = this.paused ? null : setTimeout(() => this.check(), SETTLE_MS);
  }

  cancel() {
    ++this.generation;
    clearTimeout(this.timer);
    this.timer = null;
    this.inFlight?.abort();
    this.inFlight = null;
  }

  check() {
    this.timer = null;
    const v = this.viewer, s = v.stage, layers = v.layers;
    if (!layers.base || v.base.inFlight) return;
    const p = plan({ front: frontPoints(layers, s.camera, v.keeps), camera: s.camera, heightPx: s.fullHeightPx,
      box: s.box, boxSide: layers.boxSide, maxDepth: v.limits.max_depth,
      targetDistance: s.camera.position.distanceTo(s.controls.target),
      cameraInside: inside(s.box, ...s.camera.position.toArray(), 0) });
    this.lastPlan = p;
    if (!p) return;
    const before = layers.list.length;
    layers.drop((layer) => layer.depth > p.need + 1);
    if (layers.list.length !== before) { s.dirty = true; v.showFigures(); }
    this.inFlight?.abort();
    this.inFlight = null;
    if (p.region) this.refine({ region: p.region, halfSpaces: p.halfSpaces }, p.depth, layers.base.depth);
  }

  // The stages of one view's refinement; a newer view (generation) ends them.
  async refine(part, depth, baseDepth) {
    const generation = ++this.generation, stoppedAt = this.stoppedAt;
    this.firstMs = this.lastMs = null;
    const stages = depth - 1 > baseDepth + 1 ? [depth - 1, depth] : [depth];
    for (const d of stages) {
      if (generation !== this.generation || !(await this.fetch(part, d, stoppedAt))) return;
      this.firstMs ??= this.lastMs;
    }
  }

  // `part`: {region, halfSpaces}, what of the box to refine. Resolves to
  // whether its points were drawn.
  async fetch(part, depth, stoppedAt) {
    const v = this.viewer, abort = new AbortController();
    this.inFlight = abort;
    let result;
    try {
      // The base's contour levels, so that a refinement's lines continue the base's, not levels of its own part.
      const levels = v.request().levels ?? v.base.result?.levels ?? undefined;
      result = await getCloud(v.request({ ...part, depth, levels, client: v.client, seq: v.nextSeq() }), abort.signal);
    } catch (error) {
      if (this.inFlight === abort) this.inFlight = null;
      if (!error.cancelled) v.fail(error);
      return false;
    }
    if (this.inFlight !== abort) return false;
    // A part cut short by the point budget is drawn over the coarser points, hiding none of them.
    v.layers.add(result, result.stopped === 'finished' ? part : null);
    this.lastResult = result;
    ++this.count;
    v.showFigures();
    await v.stage.drawn();
    this.lastMs = performance.now() - stoppedAt;
    if (this.inFlight === abort) this.inFlight = null;
    return true;
  }
}
