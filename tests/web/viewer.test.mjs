// Browser tests of the page of `isocloud view` (issue 12): run with
// `node --test tests/web/` and ISOCLOUD set to the isocloud binary.

import { test, before, after } from 'node:test';
import assert from 'node:assert/strict';
import { startServer, launchBrowser, openViewer, stats, idle } from './browser.mjs';

let server, browser, page, errors;

before(async () => {
  server = await startServer('steiner', ['--depth', '8']);
  browser = await launchBrowser();
  ({ page, errors } = await openViewer(browser, server.url));
});

after(async () => {
  await browser?.close();
  server?.stop();
});

// The share of the canvas's pixels near a shaded gold or steel blue: the
// colour times a light factor in [0.2, 1.4] (render/shading.cpp's range,
// specular aside), hue kept.
async function shadedShare() {
  return page.evaluate(() => {
    const source = document.getElementById('canvas');
    const c = Object.assign(document.createElement('canvas'), { width: source.width, height: source.height });
    const g = c.getContext('2d');
    g.drawImage(source, 0, 0);
    const data = g.getImageData(0, 0, c.width, c.height).data;
    const bases = [[255, 215, 0], [70, 130, 180]];
    let near = 0;
    for (let i = 0; i < data.length; i += 4) {
      const px = [data[i], data[i + 1], data[i + 2]];
      const hit = bases.some((b) => {
        const k = (px[0] * b[0] + px[1] * b[1] + px[2] * b[2]) / (b[0] ** 2 + b[1] ** 2 + b[2] ** 2);
        return k > 0.2 && k < 1.4 && px.every((v, j) => Math.abs(v - Math.min(255, k * b[j])) < 24);
      });
      if (hit) ++near;
    }
    return near / (data.length / 4);
  });
}

test('the page loads with no console errors', async () => {
  const s = await stats(page);
  assert.deepEqual(errors, []);
  assert.equal(s.lastError, null);
  assert.ok(s.points > 1000, `points ${s.points}`);
  assert.ok(s.firstPictureMs > 0);
});

test('the canvas shows the surface in its shaded colours', async () => {
  const share = await shadedShare();
  assert.ok(share > 0.03, `only ${(share * 100).toFixed(1)}% of the pixels are shaded gold or steel blue`);
});

test('a changed formula re-renders', async () => {
  const before = await stats(page);
  const shot = await page.locator('#canvas').screenshot();
  assert.equal(await page.evaluate(() => window.isocloud.setFormula('x^2+y^2+z^2-1')), true);
  await idle(page);
  const after = await stats(page);
  assert.notEqual(after.points, before.points);
  assert.ok(!shot.equals(await page.locator('#canvas').screenshot()), 'the picture did not change');
  assert.ok(await shadedShare() > 0.03);
});

test('a bad formula shows its positioned error', async () => {
  assert.equal(await page.evaluate(() => window.isocloud.setFormula('x^2 + * y')), false);
  const text = await page.locator('#error').textContent();
  assert.match(text, /:1:7:/);
  assert.match(text, /\^/);
  assert.ok(await page.locator('#error').isVisible());
  assert.deepEqual(errors.filter((e) => !/status of 400/.test(e)), []);
});

test("zooming 16x onto Steiner's z ray refines the view", async () => {
  assert.equal(await page.evaluate(() => window.isocloud.setSurface('steiner')), true);
  await idle(page);
  await page.evaluate(() => window.isocloud.lookAt([0, 0, 0.4], [3.1, 1.8, 2.1]));
  await idle(page);
  const before = await stats(page);
  await page.evaluate(() => window.isocloud.zoom(16));
  const zoomed = await stats(page);
  await idle(page);
  const after = await stats(page);
  assert.ok(after.requests > before.requests, 'no refinement request');
  assert.ok(after.refinements > before.refinements, 'no refinement drawn');
  assert.ok(after.layers > 1);
  assert.ok(after.pointsInView > zoomed.pointsInView, `points in view ${zoomed.pointsInView} -> ${after.pointsInView}`);
  assert.ok(await shadedShare() > 0.3, 'the zoomed view has gaps');
});

test('zooming back out drops the refinement layers', async () => {
  const zoomed = await stats(page);
  assert.ok(zoomed.layers > 1);
  await page.evaluate(() => window.isocloud.zoom(1 / 16));
  await idle(page);
  const out = await stats(page);
  assert.ok(out.layers < zoomed.layers, `layers ${zoomed.layers} -> ${out.layers}`);
  assert.ok(out.points < zoomed.points);
  assert.ok(await shadedShare() > 0.03);
});

test('a camera inside the box refines the surface it sees', async () => {
  assert.equal(await page.evaluate(() => window.isocloud.setFormula('x^2+y^2+z^2-1')), true);
  await idle(page);
  const before = await stats(page);
  // From near the centre of the sphere, looking at its inside wall.
  await page.evaluate(() => window.isocloud.lookAt([0.95, 0, 0], [0.2, 0.05, 0.05]));
  await idle(page);
  const after = await stats(page);
  assert.ok(after.refinements > before.refinements, 'no refinement drawn');
  assert.ok(after.pointsInView > 1000, `points in view ${after.pointsInView}`);
  assert.ok(await shadedShare() > 0.3, 'the wall in view has gaps');
  assert.deepEqual(errors.filter((e) => !/status of 400/.test(e)), []);
});
