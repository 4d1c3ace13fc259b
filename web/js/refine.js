// Refinement on zoom (issue 12): once the camera stops, find the visible
// surface's nodes that project larger than about 1.5 px, and ask for the
// region they fill at the depth at which a node covers about one pixel.

import * as THREE from 'three';

export const MAX_NODE_PIXELS = 1.5;

// The world size of one pixel at view distance `distance`, for a drawing
// buffer `heightPx` pixels high.
export function pixelSize(camera, distance, heightPx) {
  if (camera.isOrthographicCamera) return (camera.top - camera.bottom) / camera.zoom / heightPx;
  return (2 * distance * Math.tan(THREE.MathUtils.degToRad(camera.fov) / 2)) / camera.zoom / heightPx;
}

// The nearest drawn point in each cell of a grid×grid grid over the view:
// what is visible, sampled, so that occluded surface is not refined. Each
// is {x, y, z, side (its node's), distance (along the view direction)}.
export function frontPoints(layers, camera, keeps, grid = 64) {
  const m = new THREE.Matrix4().multiplyMatrices(camera.projectionMatrix, camera.matrixWorldInverse).elements;
  const v = camera.matrixWorldInverse.elements;
  const cells = new Map();
  layers.forEachDrawn(keeps, (x, y, z, side) => {
    const w = m[3] * x + m[7] * y + m[11] * z + m[15];
    const cx = (m[0] * x + m[4] * y + m[8] * z + m[12]) / w, cy = (m[1] * x + m[5] * y + m[9] * z + m[13]) / w;
    const cz = (m[2] * x + m[6] * y + m[10] * z + m[14]) / w;
    if (!(w > 0) || Math.abs(cx) > 1 || Math.abs(cy) > 1 || Math.abs(cz) > 1) return;
    const distance = -(v[2] * x + v[6] * y + v[10] * z + v[14]);
    const cell = Math.min(grid - 1, Math.floor((cx + 1) / 2 * grid)) * grid + Math.min(grid - 1, Math.floor((cy + 1) / 2 * grid));
    const best = cells.get(cell);
    if (!best || distance < best.distance) cells.set(cell, { x, y, z, side, distance });
  });
  return [...cells.values()];
}

function quantile(values, q) {
  const sorted = [...values].sort((a, b) => a - b);
  return sorted[Math.min(sorted.length - 1, Math.floor(q * sorted.length))];
}

// What the view needs, from its front points: {need (the depth at which a
// node covers about a pixel, 0.75 to 1.5, at the reference distance: the orbit target's, or the
// nearest visible surface's when the camera is inside the box), region
// (the box of the visible nodes larger than MAX_NODE_PIXELS within 1.5 times
// that distance, clipped to `box`; null when none is), depth (need clamped
// to maxDepth), halfSpaces (the view's frustum, frustumHalfSpaces)}. Null
// when nothing is in view.
export function plan({ front, camera, heightPx, box, boxSide, maxDepth, targetDistance, cameraInside }) {
  if (front.length === 0) return null;
  const reference = cameraInside ? quantile(front.map((p) => p.distance), 0.1) : targetDistance;
  const pixel = pixelSize(camera, reference, heightPx);
  // The coarsest depth whose nodes are at most MAX_NODE_PIXELS (0.75 to 1.5 px): about
  // a pixel, and the fewest points that leave no node over the threshold that asks for them.
  const need = Math.max(2, Math.ceil(Math.log2(boxSide / (MAX_NODE_PIXELS * pixel))));
  const depth = Math.min(need, maxDepth);
  const coarse = front.filter((p) => p.side > MAX_NODE_PIXELS * pixel * 1.0001 && p.distance <= 1.5 * reference &&
    p.side > boxSide * 2 ** -depth);
  if (coarse.length === 0) return { need, depth, region: null };
  const r = [Infinity, -Infinity, Infinity, -Infinity, Infinity, -Infinity];
  for (const p of coarse) {
    [p.x, p.y, p.z].forEach((c, k) => {
      r[2 * k] = Math.min(r[2 * k], c - p.side);
      r[2 * k + 1] = Math.max(r[2 * k + 1], c + p.side);
    });
  }
  for (let k = 0; k < 3; ++k) {
    r[2 * k] = Math.max(r[2 * k], box[2 * k]);
    r[2 * k + 1] = Math.min(r[2 * k + 1], box[2 * k + 1]);
  }
  const widest = Math.max(...coarse.map((p) => p.side));
  return { need, depth, region: r, halfSpaces: frustumHalfSpaces(camera, widest, 1.5 * reference) };
}

// The camera's view frustum as half-spaces [nx, ny, nz, offset] (n . p +
// offset >= 0 inside), its far plane at `far` along the view, each moved
// out by `margin`: the server computes only the nodes in view, and the
// coarse nodes across the view's edges stay covered.
export function frustumHalfSpaces(camera, margin, far) {
  camera.updateMatrixWorld();
  const m = new THREE.Matrix4().multiplyMatrices(camera.projectionMatrix, camera.matrixWorldInverse);
  const planes = new THREE.Frustum().setFromProjectionMatrix(m).planes;
  const forward = camera.getWorldDirection(new THREE.Vector3());
  planes[4] = new THREE.Plane(forward.clone().negate(), forward.dot(camera.position) + far);  // three.js's far plane
  return planes.map((p) => [p.normal.x, p.normal.y, p.normal.z, p.constant + margin]);
}
