// The cloud's layers: the base cloud of the whole box and the refinements,
// each a finer cloud of one part of it (a region box and the half-spaces of
// the view it was asked for). A finer layer's part hides the coarser
// layers' points there (splats.js), nested zooms stack layers, and the
// refinements' points stay within a budget, the oldest dropped first.

import * as THREE from 'three';
import { splatMaterial, splatPoints, setHideParts, MAX_HIDE_BOXES } from './splats.js';

// True when `p` (x, y, z) lies inside `box` shrunk by `margin`.
export function inside(box, x, y, z, margin) {
  return x >= box[0] + margin && x <= box[1] - margin && y >= box[2] + margin && y <= box[3] - margin &&
    z >= box[4] + margin && z <= box[5] - margin;
}

// True when the node of side `side` around (x, y, z) lies wholly inside
// `part` ({region, halfSpaces}), as splats.js's shader decides it.
export function covers(part, x, y, z, side) {
  if (!inside(part.region, x, y, z, side)) return false;
  return (part.halfSpaces ?? []).every(([a, b, c, d]) => a * x + b * y + c * z + d >= side * (Math.abs(a) + Math.abs(b) + Math.abs(c)));
}

export class Layers {
  // `scene`: where the layers are drawn; `shared`: splats.js's shared
  // uniforms; `budget`: the most points of all layers together.
  constructor(scene, shared, budget) {
    this.scene = scene;
    this.shared = shared;
    this.budget = budget;
    this.list = [];  // [0] the base; then refinements, oldest first
    this.boxSide = 1;
  }

  get base() { return this.list[0] ?? null; }
  get refinements() { return this.list.slice(1); }
  get totalPoints() { return this.list.reduce((n, l) => n + l.cloud.count, 0); }

  // Replaces every layer by the base cloud `result` (api.getCloud's).
  setBase(result, boxSide) {
    this.boxSide = boxSide;
    this.shared.boxSide.value = boxSide;
    for (const layer of this.list) this.dispose(layer);
    this.list = [];
    this.add(result, null);
  }

  // Adds the refinement `result` of `part` ({region, halfSpaces}; null: the
  // whole box), then drops the oldest refinements beyond the budget or the
  // hide parts' count.
  add(result, part) {
    const material = splatMaterial(this.shared);
    const layer = { cloud: result.cloud, depth: result.depth, part, material, hides: [],
      points: splatPoints(result.cloud, material) };
    this.list.push(layer);
    this.scene.add(layer.points);
    while (this.list.length > 1 && (this.list.length - 1 > MAX_HIDE_BOXES || this.totalPoints > this.budget) &&
           this.list[1] !== layer)
      this.remove(this.list[1]);
    this.updateHides();
    return layer;
  }

  // Drops the refinements for which `unneeded(layer)` holds.
  drop(unneeded) {
    for (const layer of this.refinements) if (unneeded(layer)) this.remove(layer);
    this.updateHides();
  }

  remove(layer) {
    this.list = this.list.filter((l) => l !== layer);
    this.dispose(layer);
  }

  dispose(layer) {
    this.scene.remove(layer.points);
    layer.points.geometry.dispose();
    layer.material.dispose();
  }

  // Each layer hides its points inside the parts of the finer layers.
  updateHides() {
    for (const layer of this.list) {
      layer.hides = this.list.filter((l) => l.part && l.depth > layer.depth).map((l) => l.part);
      setHideParts(layer.material, layer.hides);
    }
  }

  // Calls visit(x, y, z, side, layer) for each drawn point: not hidden by a
  // finer layer nor removed by `keeps` (the clip plane; null keeps all).
  forEachDrawn(keeps, visit) {
    for (const layer of this.list) {
      const { floats, bytes, stride, at, count } = layer.cloud;
      const step = stride / 4, depthAt = at.info + 1;
      for (let i = 0; i < count; ++i) {
        const p = i * step + at.position;
        const x = floats[p], y = floats[p + 1], z = floats[p + 2];
        const side = this.boxSide * 2 ** -bytes[i * stride + depthAt];
        if (keeps && !keeps(x, y, z)) continue;
        if (layer.hides.some((h) => covers(h, x, y, z, side))) continue;
        visit(x, y, z, side, layer);
      }
    }
  }

  // The number of drawn points inside `camera`'s view frustum.
  pointsInView(camera, keeps) {
    const m = new THREE.Matrix4().multiplyMatrices(camera.projectionMatrix, camera.matrixWorldInverse).elements;
    let n = 0;
    this.forEachDrawn(keeps, (x, y, z) => {
      const w = m[3] * x + m[7] * y + m[11] * z + m[15];
      const cx = m[0] * x + m[4] * y + m[8] * z + m[12], cy = m[1] * x + m[5] * y + m[9] * z + m[13];
      const cz = m[2] * x + m[6] * y + m[10] * z + m[14];
      if (w > 0 && Math.abs(cx) <= w && Math.abs(cy) <= w && Math.abs(cz) <= w) ++n;
    });
    return n;
  }
}
