// The splat material: every point is a round, depth-tested disc as wide as
// its node's projected diagonal (docs/rendering.md, "Splats and the
// z-buffer"), shaded as render/shading.cpp does: two-sided Phong with two
// lights fixed to the camera, singular points unlit in crimson, curves and
// contours unlit in black, other surfaces pale cyan, the field on the
// diverging map of render/color.cpp.

import * as THREE from 'three';

export const MAX_HIDE_BOXES = 8;
const HIDE_PLANES = 6;  // a view frustum's

// While the camera moves, a layer of more than MOVING_POINTS points draws
// every k-th of them (their Morton order spreads those evenly) with splats
// sqrt(k) times wider, so that frames stay quick on a slow GPU (or none);
// the whole layer is drawn again when the camera stops.
const MOVING_POINTS = 300_000;

// A colour as render/color.cpp takes it: the bytes over 255, no colour management.
const rgb = (hex) => new THREE.Vector3(((hex >> 16) & 255) / 255, ((hex >> 8) & 255) / 255, (hex & 255) / 255);

// render::Shading's defaults; light directions in camera space (x right, y up, z towards the viewer).
const lights = [[-0.4, 0.6, 0.7, 0.85], [0.6, -0.2, 0.5, 0.35]];

// Uniforms shared by every layer's material; the viewer sets their values.
export function sharedUniforms() {
  return {
    boxSide: { value: 1 },
    splat: { value: 1 },
    viewportHeight: { value: 1 },
    orthographic: { value: false },
    front: { value: rgb(0xffd700) },
    back: { value: rgb(0x4682b4) },
    singular: { value: rgb(0xdc143c) },
    curve: { value: rgb(0x000000) },
    cut: { value: rgb(0x808080) },
    otherFront: { value: rgb(0xc4ecf2) },
    otherBack: { value: rgb(0x8cb4c4) },
    lightDir: { value: lights.map(([x, y, z]) => new THREE.Vector3(x, y, z).normalize()) },
    lightIntensity: { value: lights.map((l) => l[3]) },
    useField: { value: false },
    fieldRange: { value: 1 },
    clipEnabled: { value: false },
    clipPlane: { value: new THREE.Vector4(1, 0, 0, 0) },  // keeps dot(xyz, p) <= w
  };
}

const vertexShader = /* glsl */ `
uniform float boxSide, splat, viewportHeight, fieldRange, thin;
uniform bool orthographic, useField, clipEnabled;
uniform vec3 front, back, singular, curve, cut, otherFront, otherBack;
uniform vec3 lightDir[2];
uniform float lightIntensity[2];
uniform vec4 clipPlane;
uniform int hideCount;
uniform vec3 hideMin[${MAX_HIDE_BOXES}], hideMax[${MAX_HIDE_BOXES}];
uniform vec4 hidePlanes[${MAX_HIDE_BOXES * HIDE_PLANES}];  // n . p + w >= 0 inside; zero: none
attribute vec4 info;  // flags, plot depth, kind, object
attribute float field;
varying vec3 vColor;

const float ambient = 0.22, diffuseK = 0.78, specularK = 0.3, shininess = 40.0;

bool bit(float flags, float b) { return mod(floor(flags / b), 2.0) == 1.0; }

// A finer layer covers the nodes lying wholly inside its part (region and
// half-spaces): the point one node side inside them stands for such a node.
bool covered(int i, vec3 p, float side) {
  if (!all(greaterThanEqual(p, hideMin[i] + side)) || !all(lessThanEqual(p, hideMax[i] - side))) return false;
  for (int k = 0; k < ${HIDE_PLANES}; ++k) {
    vec4 h = hidePlanes[i * ${HIDE_PLANES} + k];
    if (dot(h.xyz, p) + h.w < side * dot(abs(h.xyz), vec3(1.0))) return false;
  }
  return true;
}

bool hidden(vec3 p, float side) {
  for (int i = 0; i < ${MAX_HIDE_BOXES}; ++i) {
    if (i >= hideCount) break;
    if (covered(i, p, side)) return true;
  }
  return false;
}

// render/color.cpp's diverging map: blue below 0, white at 0, red above.
vec3 diverging(float t) {
  t = clamp(t, -1.0, 1.0);
  vec3 white = vec3(0.97);
  return t < 0.0 ? mix(white, vec3(42.0, 79.0, 168.0) / 255.0, -t) : mix(white, vec3(176.0, 32.0, 37.0) / 255.0, t);
}

vec3 shade(vec3 n, vec3 v, bool isCut) {
  if (bit(info.x, 4.0) || dot(n, n) == 0.0) return singular;
  if (info.z > 0.5) return curve;
  n = normalize(n);
  bool facing = dot(n, v) >= 0.0;
  if (!facing) n = -n;
  vec3 base = isCut ? cut : info.w > 0.5 ? (facing ? otherFront : otherBack)
            : useField ? diverging(field / fieldRange) : (facing ? front : back);
  float diffuse = 0.0, specular = 0.0;
  for (int i = 0; i < 2; ++i) {
    float lambert = dot(n, lightDir[i]);
    if (lambert <= 0.0) continue;
    diffuse += lightIntensity[i] * lambert;
    vec3 reflected = 2.0 * lambert * n - lightDir[i];
    specular += lightIntensity[i] * pow(max(0.0, dot(reflected, v)), shininess);
  }
  return min(vec3(1.0), base * (ambient + diffuseK * diffuse) + specularK * specular);
}

void main() {
  float side = boxSide * exp2(-info.y);
  float clipped = clipEnabled ? dot(clipPlane.xyz, position) - clipPlane.w : -1e30;
  if (clipped > 0.0 || hidden(position, side)) {
    gl_Position = vec4(2.0, 2.0, 2.0, 1.0);  // outside the clip volume: not drawn
    gl_PointSize = 0.0;
    return;
  }
  vec4 mv = modelViewMatrix * vec4(position, 1.0);
  vec3 v = orthographic ? vec3(0.0, 0.0, 1.0) : normalize(-mv.xyz);
  float diagonal = 1.7320508 * side;
  if (info.z > 0.5) mv.xyz += v * diagonal;  // curves and contours drawn over the surface they lie on
  gl_Position = projectionMatrix * mv;
  gl_PointSize = max(1.0, thin * diagonal * splat * projectionMatrix[1][1] * 0.5 * viewportHeight / gl_Position.w);
  vColor = shade(normalMatrix * normal, v, clipped > -side);
}
`;

const fragmentShader = /* glsl */ `
varying vec3 vColor;
void main() {
  vec2 c = 2.0 * gl_PointCoord - 1.0;
  if (dot(c, c) > 1.0) discard;
  gl_FragColor = vec4(vColor, 1.0);
}
`;

// A material for one layer, sharing `shared` and hiding its points inside
// the parts set by setHideParts.
export function splatMaterial(shared) {
  return new THREE.ShaderMaterial({
    uniforms: {
      ...shared,
      hideCount: { value: 0 },
      thin: { value: 1 },
      hideMin: { value: Array.from({ length: MAX_HIDE_BOXES }, () => new THREE.Vector3()) },
      hideMax: { value: Array.from({ length: MAX_HIDE_BOXES }, () => new THREE.Vector3()) },
      hidePlanes: { value: Array.from({ length: MAX_HIDE_BOXES * HIDE_PLANES }, () => new THREE.Vector4()) },
    },
    vertexShader,
    fragmentShader,
  });
}

// Sets the parts ({region: [x0,x1,y0,y1,z0,z1], halfSpaces: up to
// HIDE_PLANES [nx,ny,nz,offset]}, at most MAX_HIDE_BOXES) in which
// `material`'s points are covered by a finer layer.
export function setHideParts(material, parts) {
  const u = material.uniforms;
  u.hideCount.value = Math.min(parts.length, MAX_HIDE_BOXES);
  parts.slice(0, MAX_HIDE_BOXES).forEach(({ region: b, halfSpaces = [] }, i) => {
    u.hideMin.value[i].set(b[0], b[2], b[4]);
    u.hideMax.value[i].set(b[1], b[3], b[5]);
    for (let k = 0; k < HIDE_PLANES; ++k) u.hidePlanes.value[i * HIDE_PLANES + k].set(...(halfSpaces[k] ?? [0, 0, 0, 0]));
  });
}

// The THREE.Points of a parsed cloud (ply.js), drawn with `material`: its
// records are the vertex buffers as they are, read through interleaved attributes.
export function splatPoints(cloud, material) {
  const geometry = new THREE.BufferGeometry();
  const floats = new THREE.InterleavedBuffer(cloud.floats, cloud.stride / 4);
  const bytes = new THREE.InterleavedBuffer(cloud.bytes, cloud.stride);
  geometry.setAttribute('position', new THREE.InterleavedBufferAttribute(floats, 3, cloud.at.position));
  geometry.setAttribute('normal', new THREE.InterleavedBufferAttribute(floats, 3, cloud.at.normal));
  geometry.setAttribute('info', new THREE.InterleavedBufferAttribute(bytes, 4, cloud.at.info));
  // Without a field the shader does not read it (useField); x stands in, so nothing is allocated.
  geometry.setAttribute('field', new THREE.InterleavedBufferAttribute(floats, 1, cloud.at.field >= 0 ? cloud.at.field : cloud.at.position));
  const points = new THREE.Points(geometry, material);
  if (cloud.count > MOVING_POINTS) {
    const k = Math.ceil(cloud.count / MOVING_POINTS);
    const every = Uint32Array.from({ length: Math.ceil(cloud.count / k) }, (_, i) => i * k);
    points.userData.sparse = { index: new THREE.BufferAttribute(every, 1), k };
  }
  points.frustumCulled = false;
  return points;
}

// Draws `points` thinned (every k-th point, wider splats) while `moving`, whole otherwise.
export function setMoving(points, moving) {
  const sparse = points.userData.sparse;
  if (!sparse) return;
  points.geometry.setIndex(moving ? sparse.index : null);
  points.material.uniforms.thin.value = moving ? Math.sqrt(sparse.k) : 1;
}
