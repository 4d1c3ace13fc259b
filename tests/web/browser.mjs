// Shared by the browser tests and the measurements: starts `isocloud view`
// on a free port and opens its page in headless Chromium (playwright-core
// from web/node_modules, driving Debian's chromium with SwiftShader).

import { spawn } from 'node:child_process';
import { createInterface } from 'node:readline';
import { createRequire } from 'node:module';
import { fileURLToPath } from 'node:url';
import path from 'node:path';

const root = path.resolve(path.dirname(fileURLToPath(import.meta.url)), '../..');
const require = createRequire(path.resolve(process.env.NODE_PATH?.split(':')[0] || path.join(root, 'web/node_modules'), 'x'));
const { chromium } = require('playwright-core');

// Starts `$ISOCLOUD view SURFACE --port 0 ...args`; resolves to {url, stop()}
// once its first stdout line names the address it serves.
export function startServer(surface = 'steiner', args = []) {
  const binary = process.env.ISOCLOUD;
  if (!binary) throw new Error('set ISOCLOUD to the isocloud binary');
  const child = spawn(binary, ['view', surface, '--port', '0', ...args], { stdio: ['ignore', 'pipe', 'inherit'] });
  return new Promise((resolve, reject) => {
    const lines = createInterface({ input: child.stdout });
    child.on('exit', (code) => reject(new Error(`isocloud view exited with ${code} before serving`)));
    lines.once('line', (line) => {
      const match = /serving (http:\/\/\S+)/.exec(line);
      if (!match) { child.kill(); reject(new Error(`unexpected first line: ${line}`)); return; }
      const origin = new URL(match[1]).origin;
      resolve({ url: `${origin}/`, stop: () => child.kill() });
    });
  });
}

export async function launchBrowser() {
  return chromium.launch({
    executablePath: process.env.CHROMIUM || '/usr/bin/chromium',
    args: ['--no-sandbox', '--use-angle=swiftshader', '--enable-unsafe-swiftshader'],
  });
}

// Opens `url` in a new page of `browser`, collecting console errors and
// uncaught exceptions into the returned `errors`; resolves once the first cloud is drawn.
export async function openViewer(browser, url, viewport = { width: 900, height: 700 }) {
  const page = await browser.newPage({ viewport });
  const errors = [];
  page.on('console', (m) => { if (m.type() === 'error') errors.push(m.text()); });
  page.on('pageerror', (e) => errors.push(e.message));
  await page.goto(url);
  await page.evaluate(() => window.isocloud.ready);
  await page.evaluate(() => window.isocloud.idle());
  return { page, errors };
}

export const stats = (page) => page.evaluate(() => window.isocloud.stats());
export const idle = (page) => page.evaluate(() => window.isocloud.idle());
