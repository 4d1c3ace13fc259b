// Camera placement as `isocloud render` does it (docs/rendering.md, "The
// camera"): azimuth about z from the x axis, elevation above the xy plane,
// z up, the eye far enough for the framed box's bounding sphere to fit the
// field of view.

import * as THREE from 'three';
import { coordinate, depthOf } from './ply.js';

const radians = THREE.MathUtils.degToRad;

// The unit vector from the centre towards the eye for a view (degrees).
export function viewDirection(azimuth, elevation) {
  const a = radians(azimuth), e = radians(elevation);
  return new THREE.Vector3(Math.cos(e) * Math.cos(a), Math.cos(e) * Math.sin(a), Math.sin(e));
}

export const boxCenter = (b) => new THREE.Vector3((b[0] + b[1]) / 2, (b[2] + b[3]) / 2, (b[4] + b[5]) / 2);
export const boxRadius = (b) => Math.hypot(b[1] - b[0], b[3] - b[2], b[5] - b[4]) / 2;
export const boxSide = (b) => Math.max(b[1] - b[0], b[3] - b[2], b[5] - b[4]);

// The box [x0,x1,y0,y1,z0,z1] of a cloud's points, each grown by half its
// node's side (render's Framing::Points); null for an empty cloud.
export function pointsBox(cloud, side) {
  if (cloud.count === 0) return null;
  const b = [Infinity, -Infinity, Infinity, -Infinity, Infinity, -Infinity];
  for (let i = 0; i < cloud.count; ++i) {
    const h = side * 2 ** -depthOf(cloud, i) / 2;
    for (let k = 0; k < 3; ++k) {
      const v = coordinate(cloud, i, k);
      b[2 * k] = Math.min(b[2 * k], v - h);
      b[2 * k + 1] = Math.max(b[2 * k + 1], v + h);
    }
  }
  return b;
}

// Places `camera` (and the orbit `controls`' target) to look at `box`'s
// centre from (azimuth, elevation), and zooms so that its corners fill the
// view with a small margin; a view straight down z keeps y up on screen.
export function frame(camera, controls, box, azimuth, elevation, fov) {
  const center = boxCenter(box);
  const distance = boxRadius(box) / Math.sin(radians(fov) / 2);
  const direction = viewDirection(azimuth, elevation);
  camera.up.set(0, 0, 1);
  if (Math.abs(direction.z) > 0.9999) direction.set(-1e-4, 0, Math.sign(direction.z));
  controls.target.copy(center);
  camera.position.copy(center).addScaledVector(direction, distance);
  camera.lookAt(center);
  camera.zoom = 1;
  camera.updateMatrixWorld();
  camera.updateProjectionMatrix();
  camera.zoom = 0.95 / projectedExtent(camera, box);
  camera.updateProjectionMatrix();
  controls.update();
}

// The largest |x| or |y| of `box`'s corners in normalised device coordinates.
function projectedExtent(camera, box) {
  let extent = 1e-9;
  for (let i = 0; i < 8; ++i) {
    const corner = new THREE.Vector3(box[i & 1], box[2 + ((i >> 1) & 1)], box[4 + ((i >> 2) & 1)]).project(camera);
    extent = Math.max(extent, Math.abs(corner.x), Math.abs(corner.y));
  }
  return extent;
}

// Keeps the near and far planes about what the camera can see of `box`,
// so that a camera close to (or inside) the surface still resolves depth.
export function fitClipRange(camera, controls, box) {
  const toCenter = camera.position.distanceTo(boxCenter(box));
  const radius = boxRadius(box);
  const target = camera.position.distanceTo(controls.target);
  // Not nearer than a thousandth of the target's distance: zoomed in, inside the box's sphere, a
  // near plane at 1e-6 would leave the depth buffer too coarse to tell close sheets apart.
  camera.near = Math.max(1e-6, target * 1e-3, Math.min(target * 0.05, toCenter - radius));
  camera.far = toCenter + radius * 1.01;
  camera.updateProjectionMatrix();
}
