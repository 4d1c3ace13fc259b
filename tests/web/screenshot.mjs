// The README's screenshot of the viewer (not a test): from the repository
// root with ISOCLOUD set, `node tests/web/screenshot.mjs OUT.png [SURFACE]`.

import { startServer, launchBrowser, openViewer } from './browser.mjs';

const [out = 'docs/viewer.png', surface = 'steiner'] = process.argv.slice(2);
const browser = await launchBrowser();
const server = await startServer(surface);
try {
  const { page } = await openViewer(browser, server.url, { width: 1200, height: 760 });
  await page.screenshot({ path: out });
  console.log(`wrote ${out}`);
} finally {
  await browser.close();
  server.stop();
}
