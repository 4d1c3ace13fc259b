// The cloud's layers: the base cloud of the whole box and the refinements,
// each a finer cloud of one region. A finer layer's region hides the coarser
// layers' points there (splats.js), nested zooms stack layers, and the
// refinements' points stay within a budget, the oldest dropped first.

import * as THREE from 'three';
import { splatMaterial, splatPoints, setHideBoxes, MAX_HIDE_BOXES } from './splats.js';

// True when `p` (x, y, z) lies inside `box` shrunk by `margin`.
export function inside(box, x, y, z, margin) {
  return x >= box[0] + margin && x <= box[1] - margin && y >= box[2] + margin && y <= box[3] - margin &&
    z >= box[4] + margin && z <= box[5] - margin;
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

  // Adds the refinement `result` of `region` (null: the whole box), then
  // drops the oldest refinements beyond the budget or the hide boxes' count.
  add(result, region) {
    const material = splatMaterial(this.shared);
    const layer = { cloud: result.cloud, depth: result.depth, region, material, hides: [],
      points: splatPoints(result.cloud, material), born: performance.now() };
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

  // Each layer hides its points inside the regions of the finer layers.
  updateHides() {
    for (const layer of this.list) {
      layer.hides = this.list.filter((l) => l.region && l.depth > layer.depth).map((l) => l.region);
      setHideBoxes(layer.material, layer.hides);
    }
  }

  // Calls visit(x, y, z, side, layer) for each drawn point: not hidden by a
  // finer layer nor removed by `keeps` (the clip plane; null keeps all).
  forEachDrawn(keeps, visit) {
    for (const layer of this.list) {
      const { position, depth, count } = layer.cloud;
      for (let i = 0; i < count; ++i) {
        const x = position[3 * i], y = position[3 * i + 1], z = position[3 * i + 2];
        const side = this.boxSide * 2 ** -depth[i];
        if (keeps && !keeps(x, y, z)) continue;
        if (layer.hides.some((h) => inside(h, x, y, z, side))) continue;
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
