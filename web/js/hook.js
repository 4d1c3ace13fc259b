// window.isocloud: the hook tests and measurements drive the page by.

import * as THREE from 'three';

// Resolves after `ms` milliseconds.
const sleep = (ms) => new Promise((resolve) => setTimeout(resolve, ms));

export function installHook(viewer) {
  const stage = viewer.stage;
  window.isocloud = {
    ready: viewer.ready,
    stats: () => ({
      points: viewer.layers.totalPoints,
      pointsInView: viewer.layers.pointsInView(stage.camera, viewer.keeps),
      layers: viewer.layers.list.length,
      requests: viewer.requests,
      refinements: viewer.refinement.count,
      lastError: viewer.lastError,
      firstPictureMs: viewer.firstPictureMs,
      depth: viewer.base.result?.depth ?? null,
      engineMs: viewer.base.result?.engineMs ?? null,
      plan: viewer.refinement.lastPlan,
    }),
    setFormula: (text) => viewer.setFormula(text),
    setSurface: (name) => viewer.setFormula(name),
    // Dollies towards the orbit target by `factor` (orthographic: zooms).
    zoom(factor) {
      const camera = stage.camera, target = stage.controls.target;
      if (camera.isOrthographicCamera) { camera.zoom *= factor; camera.updateProjectionMatrix(); }
      else camera.position.sub(target).divideScalar(factor).add(target);
      stage.controls.update();
    },
    lookAt(target, eye) {
      stage.controls.target.fromArray(target);
      stage.camera.position.fromArray(eye);
      stage.controls.update();
    },
    // Resolves once no cloud request is in flight or pending and the last change is drawn.
    async idle() {
      while (viewer.base.inFlight || viewer.base.pending || viewer.refinement.pending || stage.moving) await sleep(20);
      await stage.drawn();
    },
    // Turns the camera about the target's vertical for `seconds`; resolves to frames per second.
    measureFps(seconds) {
      const axis = new THREE.Vector3(0, 0, 1);
      viewer.refinement.paused = true;
      return new Promise((resolve) => {
        const start = performance.now(), frames = stage.frames;
        stage.spinning = () => {
          const offset = stage.camera.position.clone().sub(stage.controls.target).applyAxisAngle(axis, 0.02);
          stage.camera.position.copy(stage.controls.target).add(offset);
          stage.camera.lookAt(stage.controls.target);
          if (performance.now() - start < seconds * 1000) return;
          stage.spinning = null;
          viewer.refinement.paused = false;
          resolve((stage.frames - frames) / ((performance.now() - start) / 1000));
        };
      });
    },
    // Camera stop to the last refinement's points drawn, in full and at its first (coarser) stage.
    get lastRefinementMs() { return viewer.refinement.lastMs; },
    get firstRefinementMs() { return viewer.refinement.firstMs; },
  };
}
