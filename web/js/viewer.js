// The page's entry: loads the library, draws the cloud of the chosen
// surface, and refines it on zoom (refinement.js). window.isocloud
// (hook.js) exposes it to tests and measurements.

import * as THREE from 'three';
import { getSurfaces, getSurface, getCloud, getRender, cloudUrl } from './api.js';
import { Stage } from './stage.js';
import { Layers } from './layers.js';
import { sharedUniforms } from './splats.js';
import { Panel } from './panel.js';
import { Refinement } from './refinement.js';
import { frame, pointsBox, boxSide } from './views.js';
import { bindKeys } from './keys.js';
import { installHook } from './hook.js';

const POINT_BUDGET = 6_000_000;

export class Viewer {
  constructor() {
    this.client = Math.random().toString(36).slice(2, 10);
    this.shared = sharedUniforms();
    this.stage = new Stage(document.getElementById('canvas'), this.shared, () => this.refinement.cameraMoved());
    this.layers = new Layers(this.stage.scene, this.shared, POINT_BUDGET);
    this.refinement = new Refinement(this);
    this.panel = new Panel({
      surface: (name) => this.setFormula(name),
      formula: (text) => this.setFormula(text),
      parameter: (name, value) => this.setParameter(name, value),
      engine: () => this.loadBase(false),
      clip: () => this.updateClip(),
      style: () => this.loadBase(false),
      png: () => this.downloadPng(),
    });
    Object.assign(this, { entry: null, surface: '', parameters: {}, seq: 0, requests: 0, lastError: null,
      firstPictureMs: null, base: { inFlight: null, pending: false, result: null } });
    let resolveReady;
    this.ready = new Promise((resolve) => { resolveReady = resolve; });
    this.resolveReady = resolveReady;
  }

  async start() {
    const info = await getSurfaces();
    this.limits = info.limits;
    this.panel.setSurfaces(info.surfaces);
    this.panel.maxDepth = info.limits.max_depth;
    const url = new URLSearchParams(location.search);
    this.panel.depth = Number(url.get('depth') ?? info.initial.depth);
    await this.setFormula(url.get('surface') ?? info.initial.surface);
  }

  // The cloud request for the current settings; `extra` adds region, depth, client and seq.
  request(extra = {}) {
    const style = this.panel.style;
    return { surface: this.surface, parameters: this.parameters, depth: this.panel.depth, test: this.panel.test,
      intersect: style.intersect, colorBy: style.colorBy || undefined, contour: style.contour || undefined,
      levels: style.levels || undefined, ...extra };
  }

  nextSeq() { ++this.requests; return ++this.seq; }

  // Shows a library surface or a typed formula; resolves to false (and
  // shows the error) when the server refuses it, true once it is drawn.
  async setFormula(text) {
    let entry;
    try {
      entry = await getSurface(text);
    } catch (error) {
      this.fail(error);
      return false;
    }
    this.panel.showError(null);
    this.entry = entry;
    this.surface = entry.name || text;
    this.parameters = Object.fromEntries(entry.parameters.map((p) => [p.name, p.value]));
    this.panel.showSurface({ ...entry, formula: entry.name ? entry.formula : text });
    return this.loadBase(true);
  }

  fail(error) {
    this.lastError = error.message;
    this.panel.showError(error);
  }

  // A slider moved: the cloud follows, one request at a time, the latest values winning.
  setParameter(name, value) {
    this.parameters = { ...this.parameters, [name]: value };
    if (this.base.inFlight) this.base.pending = true;
    else this.loadBase(false);
  }

  // Asks for the base cloud (cancelling an older one) and draws it;
  // `reframe` puts the camera at the surface's view. Resolves to true once drawn.
  async loadBase(reframe) {
    this.base.inFlight?.abort();
    this.refinement.cancel();
    const abort = new AbortController();
    this.base.inFlight = abort;
    let result;
    try {
      result = await getCloud(this.request({ client: this.client, seq: this.nextSeq() }), abort.signal);
    } catch (error) {
      if (this.base.inFlight === abort) this.base.inFlight = null;
      if (!error.cancelled) this.fail(error);
      return false;
    }
    if (this.base.inFlight !== abort) return false;
    this.base.inFlight = null;
    this.showBase(result, reframe);
    await this.stage.drawn();
    this.drawnFirst();
    if (this.base.pending) { this.base.pending = false; this.loadBase(false); }
    return true;
  }

  showBase(result, reframe) {
    this.panel.showError(null);
    this.base.result = result;
    const side = boxSide(result.box);
    this.layers.setBase(result, side);
    this.shared.useField.value = result.cloud.at.field >= 0;
    this.shared.fieldRange.value = result.fieldRange;
    this.stage.box = result.box;
    if (reframe) this.resetView();
    this.updateClip();
    this.panel.setPlyUrl(cloudUrl(this.request()));
    this.showFigures();
    this.refinement.cameraMoved();
  }

  drawnFirst() {
    if (this.firstPictureMs !== null) return;
    this.firstPictureMs = performance.now();
    this.resolveReady();
  }

  // The surface's own view (azimuth, elevation), framing its points.
  resetView() {
    const v = this.entry?.view ?? { azimuth: 30, elevation: 25 };
    this.setView(v.azimuth, v.elevation);
  }

  setView(azimuth, elevation) {
    const r = this.base.result;
    if (!r) return;
    const box = pointsBox(r.cloud, boxSide(r.box)) ?? r.box;
    frame(this.stage.perspective, this.stage.controls, box, azimuth, elevation, this.stage.perspective.fov);
    if (this.stage.camera.isOrthographicCamera) this.stage.toggleOrthographic();
  }

  // The clip plane from the panel: a plane across the box, keeping dot(n, p) <= w.
  updateClip() {
    const c = this.panel.clip, box = this.stage.box;
    const at = box[2 * c.axis] + c.fraction * (box[2 * c.axis + 1] - box[2 * c.axis]);
    const n = [0, 0, 0];
    n[c.axis] = c.flip ? -1 : 1;
    this.shared.clipEnabled.value = c.on;
    this.shared.clipPlane.value.set(n[0], n[1], n[2], c.flip ? -at : at);
    this.keeps = c.on ? (x, y, z) => n[0] * x + n[1] * y + n[2] * z <= (c.flip ? -at : at) : null;
    this.stage.dirty = true;
    this.refinement.cameraMoved();
  }

  changeDepth(by) {
    this.panel.depth = Math.min(this.limits.max_depth, Math.max(2, this.panel.depth + by));
    this.loadBase(false);
  }

  // The field of view that the server's camera (looking at the target, unfitted) needs to show what
  // the page shows: the cameras' zoom folded in; orthographic, the height seen at the eye's distance.
  viewAngle() {
    const camera = this.stage.camera, degrees = THREE.MathUtils.radToDeg;
    if (!camera.isOrthographicCamera)
      return degrees(2 * Math.atan(Math.tan(THREE.MathUtils.degToRad(camera.fov) / 2) / camera.zoom));
    const height = (camera.top - camera.bottom) / camera.zoom, distance = camera.position.distanceTo(this.stage.controls.target);
    return degrees(2 * Math.atan(height / (2 * distance)));
  }

  async downloadPng() {
    const s = this.stage, camera = s.camera;
    try {
      const blob = await getRender(this.request(), { width: s.fullWidthPx, height: s.fullHeightPx, eye: camera.position.toArray(),
        target: s.controls.target.toArray(), fov: this.viewAngle(), orthographic: camera.isOrthographicCamera });
      const a = Object.assign(document.createElement('a'), { href: URL.createObjectURL(blob), download: 'isocloud.png' });
      a.click();
      URL.revokeObjectURL(a.href);
    } catch (error) {
      this.fail(error);
    }
  }

  showFigures() {
    const r = this.base.result;
    if (!r) return;
    const layers = this.layers.list;
    this.panel.setFigures([
      ['points shown', this.layers.totalPoints.toLocaleString('en')],
      ['engine ms (last)', (this.refinement.lastResult ?? r).engineMs.toFixed(1)],
      ['request ms (last)', (this.refinement.lastResult ?? r).requestMs.toFixed(0)],
      ['depth', layers.map((l) => l.depth).join(' → ')],
      ['refinement layers', String(layers.length - 1)],
      ['stopped', r.stopped],
    ]);
  }
}

const viewer = new Viewer();
installHook(viewer);
bindKeys(viewer);
viewer.start().catch((error) => viewer.fail(error));
