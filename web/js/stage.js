// The WebGL stage: renderer, cameras (perspective and orthographic), orbit
// controls with mouse and touch, and a render loop that draws only when
// something changed (or continuously while `spinning`), lighter while the
// camera moves (thinned layers at half the resolution), whole when it stops.

import * as THREE from 'three';
import { OrbitControls } from 'three/addons/controls/OrbitControls.js';
import { fitClipRange } from './views.js';
import { setMoving } from './splats.js';

const MOVING_MS = 200;  // the camera counts as moving this long after its last change

export const FOV = 30;  // render's default --fov

export class Stage {
  // `uniforms`: splats.js's shared uniforms, whose viewport height and
  // projection the stage keeps.
  constructor(canvas, uniforms, onCameraChange) {
    this.canvas = canvas;
    this.uniforms = uniforms;
    this.renderer = new THREE.WebGLRenderer({ canvas, antialias: false, preserveDrawingBuffer: true });
    this.renderer.setPixelRatio(window.devicePixelRatio);
    this.renderer.setClearColor(0xffffff, 1);
    this.scene = new THREE.Scene();
    this.perspective = new THREE.PerspectiveCamera(FOV, 1, 0.01, 100);
    this.orthographicCamera = new THREE.OrthographicCamera(-1, 1, 1, -1, 0.01, 100);
    for (const c of [this.perspective, this.orthographicCamera]) c.up.set(0, 0, 1);
    this.camera = this.perspective;
    this.controls = new OrbitControls(this.camera, canvas);
    this.controls.zoomToCursor = true;
    this.controls.addEventListener('change', () => { this.dirty = true; this.changedAt = performance.now(); onCameraChange(); });
    this.changedAt = -Infinity;
    this.moving = false;
    this.box = [-1, 1, -1, 1, -1, 1];
    this.dirty = true;
    this.spinning = null;  // a function called before each frame while set
    this.afterDraw = [];   // called once after the next drawn frame
    this.frames = 0;
    new ResizeObserver(() => this.resize()).observe(canvas);
    this.resize();
    this.renderer.setAnimationLoop(() => this.frame());
  }

  // The drawing buffer's height in pixels now (what gl_PointSize counts in; halved while moving).
  get heightPx() { return this.renderer.getDrawingBufferSize(new THREE.Vector2()).y; }
  // The canvas in device pixels: the still picture's size, which refinement and the PNG are for.
  get fullHeightPx() { return Math.max(1, Math.round(this.canvas.clientHeight * window.devicePixelRatio)); }
  get fullWidthPx() { return Math.max(1, Math.round(this.canvas.clientWidth * window.devicePixelRatio)); }

  resize() {
    const w = Math.max(1, this.canvas.clientWidth), h = Math.max(1, this.canvas.clientHeight);
    this.renderer.setSize(w, h, false);
    this.perspective.aspect = w / h;
    this.fitOrthographic();
    this.perspective.updateProjectionMatrix();
    this.uniforms.viewportHeight.value = this.heightPx;
    this.dirty = true;
  }

  // The orthographic frustum as wide at the target as the perspective view.
  fitOrthographic() {
    const o = this.orthographicCamera, aspect = this.perspective.aspect;
    const p = this.perspective;
    const half = (p.position.distanceTo(this.controls.target) * Math.tan(THREE.MathUtils.degToRad(FOV) / 2)) / p.zoom;
    Object.assign(o, { top: half, bottom: -half, left: -half * aspect, right: half * aspect });
    o.updateProjectionMatrix();
  }

  // Switches between perspective and orthographic projection, keeping the view.
  toggleOrthographic() {
    const from = this.camera;
    if (from === this.perspective) {
      this.fitOrthographic();
      this.orthographicCamera.zoom = 1;
      this.camera = this.orthographicCamera;
    } else {
      const half = (from.top - from.bottom) / 2 / from.zoom;
      const d = (half * this.perspective.zoom) / Math.tan(THREE.MathUtils.degToRad(FOV) / 2);
      const direction = from.position.clone().sub(this.controls.target).normalize();
      this.camera = this.perspective;
      from.position.copy(this.controls.target).addScaledVector(direction, d);
    }
    this.camera.position.copy(from.position);
    this.camera.quaternion.copy(from.quaternion);
    this.controls.object = this.camera;
    this.uniforms.orthographic.value = this.camera.isOrthographicCamera;
    this.controls.update();
  }

  frame() {
    if (this.spinning) this.spinning();
    const moving = this.spinning !== null || performance.now() - this.changedAt < MOVING_MS;
    if (moving !== this.moving) {
      this.moving = moving;
      for (const object of this.scene.children) setMoving(object, moving);
      // Half the resolution while moving: a quarter of the fragments, the cost of software WebGL.
      this.renderer.setPixelRatio(window.devicePixelRatio / (moving ? 2 : 1));
      this.resize();
    }
    if (!this.dirty && !this.spinning) return;
    fitClipRange(this.camera, this.controls, this.box);
    this.renderer.render(this.scene, this.camera);
    this.dirty = false;
    ++this.frames;
    const callbacks = this.afterDraw;
    this.afterDraw = [];
    for (const f of callbacks) f();
  }

  // A promise resolved once the next frame is drawn.
  drawn() {
    this.dirty = true;
    return new Promise((resolve) => this.afterDraw.push(resolve));
  }
}
