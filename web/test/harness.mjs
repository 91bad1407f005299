// What the page tests share: the real service binary on an ephemeral loopback port, and
// Debian's Chromium, headless, driven by playwright-core (PANDA_PLANNER_BIN, CHROMIUM).

import assert from 'node:assert/strict';
import { spawn } from 'node:child_process';
import { chromium } from 'playwright-core';

const BINARY = process.env.PANDA_PLANNER_BIN;
const CHROMIUM = process.env.CHROMIUM || '/usr/bin/chromium';

/** Starts `panda-planner serve` on 127.0.0.1:0 with `env` added; resolves with its URL once it listens. */
export function startService(env = {}) {
  assert.ok(BINARY, 'PANDA_PLANNER_BIN names the service binary');
  const child = spawn(BINARY, ['serve'], {
    env: { ...process.env, PANDA_PLANNER_ADDR: '127.0.0.1:0', PANDA_PLANNER_LOG: 'info', PANDA_PLANNER_LOG_FORMAT: 'text', ...env },
    stdio: ['ignore', 'ignore', 'pipe'],
  });
  let log = '';
  return new Promise((resolve, reject) => {
    const timer = setTimeout(() => reject(new Error(`the service did not start:\n${log}`)), 20_000);
    child.stderr.on('data', (chunk) => {
      log += chunk;
      const match = /listening on (\d+\.\d+\.\d+\.\d+:\d+)/.exec(log);
      if (match) {
        clearTimeout(timer);
        resolve({ url: `http://${match[1]}`, child });
      }
    });
    child.on('exit', (code) => reject(new Error(`the service exited with ${code}:\n${log}`)));
  });
}

export async function stopService(child) {
  const exited = new Promise((resolve) => child.on('exit', (code) => resolve(code)));
  child.kill('SIGTERM');
  assert.equal(await exited, 0, 'the service exits 0 on SIGTERM');
}

/**
 * The obstacles the scene draws, in order: each solid's geometry type, position and
 * quaternion (every obstacle is a solid and its outline; the outlines are left out).
 */
export function drawnObstacles(page) {
  return page.evaluate(() => window.dashboard.view.boxes.children
    .filter((_, i) => i % 2 === 0)
    .map((m) => ({ kind: m.geometry.type, p: m.position.toArray(), q: m.quaternion.toArray() })));
}

/** The diagnostics table as {row heading: cell text}. */
export async function diagnosticsTable(page) {
  return Object.fromEntries(await page.$$eval('#diagnostics tr', (rows) =>
    rows.map((tr) => [tr.querySelector('th').textContent, tr.querySelector('td').textContent])));
}

/** Headless Chromium with software WebGL and nothing that talks to the internet by itself. */
export function launchBrowser() {
  return chromium.launch({
    executablePath: CHROMIUM,
    headless: true,
    args: ['--no-sandbox', '--use-angle=swiftshader', '--enable-unsafe-swiftshader', '--disable-gpu-sandbox',
      '--disable-background-networking', '--disable-component-update', '--disable-sync', '--no-first-run', '--disable-quic'],
  });
}
