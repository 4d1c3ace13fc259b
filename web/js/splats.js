// The splat material: every point is a round, depth-tested disc as wide as
// its node's projected diagonal (docs/rendering.md, "Splats and the
// z-buffer"), shaded as render/shading.cpp does: two-sided Phong with two
// lights fixed to the camera, singular points unlit in crimson, curves and
// contours unlit in black, other surfaces pale cyan, the field on the
// diverging map of render/color.cpp.

import * as THREE from 'three';

export const MAX_HIDE_BOXES = 8;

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
uniform float boxSide, splat, viewportHeight, fieldRange;
uniform bool orthographic, useField, clipEnabled;
uniform vec3 front, back, singular, curve, cut, otherFront, otherBack;
uniform vec3 lightDir[2];
uniform float lightIntensity[2];
uniform vec4 clipPlane;
uniform int hideCount;
uniform vec3 hideMin[${MAX_HIDE_BOXES}], hideMax[${MAX_HIDE_BOXES}];
attribute vec4 info;  // flags, plot depth, kind, object
attribute float field;
varying vec3 vColor;

const float ambient = 0.22, diffuseK = 0.78, specularK = 0.3, shininess = 40.0;

bool bit(float flags, float b) { return mod(floor(flags / b), 2.0) == 1.0; }

// A finer layer covers the nodes lying wholly inside its region: the point
// within one node side of the region's inside stands for such a node.
bool hidden(vec3 p, float side) {
  for (int i = 0; i < ${MAX_HIDE_BOXES}; ++i) {
    if (i >= hideCount) break;
    if (all(greaterThanEqual(p, hideMin[i] + side)) && all(lessThanEqual(p, hideMax[i] - side))) return true;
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
  gl_PointSize = max(1.0, diagonal * splat * projectionMatrix[1][1] * 0.5 * viewportHeight / gl_Position.w);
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
// the boxes set by setHideBoxes.
export function splatMaterial(shared) {
  return new THREE.ShaderMaterial({
    uniforms: {
      ...shared,
      hideCount: { value: 0 },
      hideMin: { value: Array.from({ length: MAX_HIDE_BOXES }, () => new THREE.Vector3()) },
      hideMax: { value: Array.from({ length: MAX_HIDE_BOXES }, () => new THREE.Vector3()) },
    },
    vertexShader,
    fragmentShader,
  });
}

// Sets the regions ([x0,x1,y0,y1,z0,z1] each, at most MAX_HIDE_BOXES) in
// which `material`'s points are covered by a finer layer.
export function setHideBoxes(material, boxes) {
  const u = material.uniforms;
  u.hideCount.value = Math.min(boxes.length, MAX_HIDE_BOXES);
  boxes.slice(0, MAX_HIDE_BOXES).forEach((b, i) => {
    u.hideMin.value[i].set(b[0], b[2], b[4]);
    u.hideMax.value[i].set(b[1], b[3], b[5]);
  });
}

// The THREE.Points of a parsed cloud, drawn with `material`.
export function splatPoints(cloud, material) {
  const geometry = new THREE.BufferGeometry();
  geometry.setAttribute('position', new THREE.BufferAttribute(cloud.position, 3));
  geometry.setAttribute('normal', new THREE.BufferAttribute(cloud.normal, 3));
  const info = new Uint8Array(cloud.count * 4);
  for (let i = 0; i < cloud.count; ++i) {
    info[4 * i] = cloud.flags[i];
    info[4 * i + 1] = cloud.depth[i];
    info[4 * i + 2] = cloud.kind[i];
    info[4 * i + 3] = cloud.object[i];
  }
  geometry.setAttribute('info', new THREE.BufferAttribute(info, 4));
  geometry.setAttribute('field', new THREE.BufferAttribute(cloud.field ?? new Float32Array(cloud.count), 1));
  geometry.computeBoundingSphere();
  const points = new THREE.Points(geometry, material);
  points.frustumCulled = false;
  return points;
}
