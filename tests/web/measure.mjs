// Measurements for issue 12's closing note (not a test): run from the
// repository root with ISOCLOUD set, `node tests/web/measure.mjs`. Prints
// page load to first picture for three surfaces, frames per second while
// rotating a ~2-million-point cloud, and zoom stop to refined points for
// Steiner's surface zoomed 16x onto its z ray.

import { startServer, launchBrowser, openViewer, stats, idle } from './browser.mjs';

// The ~2M-point cloud: the unit sphere at depth 10 (the sphere's own box).
const BIG = { surface: 'sphere', depth: 10 };

const rows = [];
const browser = await launchBrowser();
const server = await startServer('steiner');
try {
  for (const surface of ['steiner', 'chmutov8', 'boy']) {
    const { page } = await openViewer(browser, `${server.url}?surface=${surface}`);
    const s = await stats(page);
    rows.push([`first picture, ${surface} (depth ${s.depth}, ${s.points} points)`, `${s.firstPictureMs.toFixed(0)} ms`]);
    await page.close();
  }
  {
    const { page } = await openViewer(browser, `${server.url}?surface=${BIG.surface}&depth=${BIG.depth}`);
    const s = await stats(page);
    const fps = await page.evaluate(() => window.isocloud.measureFps(5));
    rows.push([`fps rotating ${BIG.surface} depth ${BIG.depth} (${s.points} points)`, fps.toFixed(1)]);
    await page.close();
  }
  {
    const { page } = await openViewer(browser, `${server.url}?surface=steiner`);
    await page.evaluate(() => window.isocloud.lookAt([0, 0, 0.4], [3.1, 1.8, 2.1]));
    await idle(page);
    await page.evaluate(() => window.isocloud.zoom(16));
    await idle(page);
    const s = await stats(page);
    const [first, last] = await page.evaluate(() => [window.isocloud.firstRefinementMs, window.isocloud.lastRefinementMs]);
    rows.push([`zoom stop to refined points, steiner 16x, first stage (depth ${s.plan?.depth - 1})`, `${first?.toFixed(0)} ms`]);
    rows.push([`zoom stop to refined points, steiner 16x, full (depth ${s.plan?.depth}, ${s.points} points)`, `${last?.toFixed(0)} ms`]);
    await page.screenshot({ path: process.env.SCREENSHOT || '/tmp/isocloud-zoom.png' });
    await page.close();
  }
} finally {
  await browser.close();
  server.stop();
}
const width = Math.max(...rows.map((r) => r[0].length));
for (const [k, v] of rows) console.log(`${k.padEnd(width)}  ${v}`);
