// The dashboard's page test: the real service binary on an ephemeral loopback port, and
// Debian's Chromium, headless, driven by playwright-core. It loads the page (checking its
// weight, compression and cache headers), plans the map3 course pair from the form, waits
// for the animation to play through in real time, checks the status, plots, diagnostics
// and traces, then plans an invalid goal and checks that the problem is shown inline,
// drives the sliders and the other map inputs (pasted, uploaded, JSON boxes), and last
// plans a pair the field cannot finish, which plays its path rows with no trajectory.
// Any request that leaves the service fails the test (the page works with no internet).
// Run by scripts/dashboard-test.sh (PANDA_PLANNER_BIN, CHROMIUM, DASHBOARD_SCREENSHOT).

import assert from 'node:assert/strict';
import { mkdirSync } from 'node:fs';
import { dirname } from 'node:path';
import { test } from 'node:test';
import { diagnosticsTable, drawnObstacles, launchBrowser, startService, stopService } from './harness.mjs';

const SCREENSHOT = process.env.DASHBOARD_SCREENSHOT || 'target/dashboard/page.png';
/** The page with its meshes must load in less than this many bytes over the wire. */
const PAGE_BUDGET_BYTES = 3_000_000;
const MAP3_DEMO = { start: [-1.2, 0.4, 0.7, -1.5, -0.2, 1.8, 0.707], goal: [1.2, 0.4, -0.7, -1.5, 0.2, 1.8, 0.707] };

/** Every response's URL, headers and bytes on the wire, from the DevTools protocol. */
async function recordNetwork(page) {
  const cdp = await page.context().newCDPSession(page);
  await cdp.send('Network.enable');
  const responses = new Map();
  cdp.on('Network.responseReceived', ({ requestId, response }) => {
    const headers = Object.fromEntries(Object.entries(response.headers).map(([k, v]) => [k.toLowerCase(), v]));
    responses.set(requestId, { url: response.url, status: response.status, headers, bytes: 0 });
  });
  cdp.on('Network.loadingFinished', ({ requestId, encodedDataLength }) => {
    const r = responses.get(requestId);
    if (r) r.bytes = encodedDataLength;
  });
  return responses;
}

test('a service with tokens: the page says so, and plans with the token the user gives', { timeout: 60_000 }, async () => {
  const TOKEN = 'dashboard-token-0123456789';
  const { url, child } = await startService({ PANDA_PLANNER_TOKENS: `${TOKEN} plan,read` });
  const browser = await launchBrowser();
  try {
    const page = await browser.newPage();
    const sent = [];
    page.on('request', (request) => {
      if (new URL(request.url()).pathname.startsWith('/v1/')) sent.push(request.headers().authorization || '');
    });
    await page.goto(`${url}/`);
    await page.waitForFunction(() => document.getElementById('load-state').textContent.startsWith('could not start'), null, { timeout: 30_000 });
    assert.match(await page.textContent('#load-state'), /authorization: this service needs .*give an access token/);
    assert.ok(sent.length > 0 && sent.every((h) => h === ''), 'no token is sent before the user gives one');

    await page.fill('#token', TOKEN);
    await Promise.all([page.waitForEvent('load'), page.click('#token-form button')]);
    await page.waitForFunction(() => document.getElementById('load-state').textContent.startsWith('ready'), null, { timeout: 30_000 });
    assert.equal(await page.evaluate(() => sessionStorage.getItem('panda-planner-token')), TOKEN);
    assert.equal(await page.inputValue('#token'), TOKEN, 'the form shows the token in use (masked)');
    assert.equal(await page.getAttribute('#token', 'type'), 'password');
    const answered = page.waitForResponse((r) => r.url().endsWith('/v1/plan'));
    await page.click('#plan-button');
    assert.equal((await answered).status(), 200);
    assert.equal(sent.at(-1), `Bearer ${TOKEN}`, 'the plan request carries the token');

    // Another tab (a new session) starts without it.
    const other = await browser.newPage();
    await other.goto(`${url}/`);
    await other.waitForFunction(() => document.getElementById('load-state').textContent.startsWith('could not start'), null, { timeout: 30_000 });
  } finally {
    await browser.close();
    await stopService(child);
  }
});

test('the dashboard plans the map3 course pair and shows it, then shows a refusal inline', { timeout: 110_000 }, async () => {
  const { url, child } = await startService();
  const browser = await launchBrowser();
  try {
    const page = await browser.newPage({ viewport: { width: 1440, height: 1000 } });
    const consoleErrors = [];
    page.on('console', (message) => { if (message.type() === 'error') consoleErrors.push(message.text()); });
    page.on('pageerror', (error) => consoleErrors.push(`page error: ${error.message}`));
    const network = await recordNetwork(page);
    // The page must work with no internet: any request leaving the service is refused and
    // remembered.
    const outside = [];
    await page.route((requested) => requested.origin !== url, (route) => {
      outside.push(route.request().url());
      return route.abort('internetdisconnected');
    });

    // The page and everything it loads: weight, compression, cache policy.
    await page.goto(`${url}/`);
    await page.waitForFunction(() => document.getElementById('load-state').textContent.startsWith('ready'), null, { timeout: 30_000 });
    await page.waitForLoadState('networkidle');
    assert.deepEqual(outside, [], 'the page asks for nothing outside the service');
    const loaded = [...network.values()];
    const pageBytes = loaded.reduce((sum, r) => sum + r.bytes, 0);
    console.log(`page load: ${loaded.length} responses, ${pageBytes} bytes over the wire (budget ${PAGE_BUDGET_BYTES})`);
    assert.ok(pageBytes < PAGE_BUDGET_BYTES, `the page loads in ${pageBytes} bytes, over the ${PAGE_BUDGET_BYTES} budget`);
    const assets = loaded.filter((r) => new URL(r.url).pathname.startsWith('/assets/'));
    const encodings = new Set();
    assert.ok(assets.some((r) => r.url.endsWith('.stl')), 'the arm is drawn from its STL meshes');
    assert.ok(assets.some((r) => r.url.endsWith('/three.module.js')), 'three.js is loaded');
    for (const r of assets) {
      assert.equal(r.status, 200, r.url);
      assert.match(r.headers['content-encoding'] ?? 'none', /^(br|gzip)$/, `${r.url} comes compressed`);
      encodings.add(r.headers['content-encoding']);
      const versioned = /^\/assets\/(vendor|robot)\//.test(new URL(r.url).pathname);
      assert.equal(r.headers['cache-control'], versioned ? 'public, max-age=31536000, immutable' : 'no-cache', r.url);
    }
    console.log(`assets: ${assets.length} files, ${assets.reduce((sum, r) => sum + r.bytes, 0)} bytes, encoded ${[...encodings].join(', ')}`);
    const index = loaded.find((r) => new URL(r.url).pathname === '/');
    assert.match(index.headers['content-encoding'] ?? 'none', /^(br|gzip)$/, 'the page comes compressed');
    assert.ok(index.headers.etag, 'the page carries an ETag');

    // The URDF's end effector is the service's, at the handout pose (the traces use it).
    const robot = await (await fetch(`${url}/v1/robot`)).json();
    const served = robot.control_points.find((p) => p.name === 'end_effector').position;
    const drawn = await page.evaluate((q) => window.dashboard.panda.endEffectorAt(q), robot.reference_configuration);
    const offset = Math.hypot(...drawn.map((v, i) => v - served[i]));
    console.log(`end effector at the handout pose: drawn ${offset.toFixed(6)} m from the service's`);
    assert.ok(offset < 1e-3, `the drawn end effector is ${offset} m from the service's`);

    // Plan the map3 course pair from the form, with the potential field (whose path the
    // student debugs; `auto` would take RRT-Connect's straight line here).
    await page.selectOption('#course-pair', 'map3-demo');
    await page.selectOption('#planner', 'apf');
    assert.equal(await page.inputValue('#map-name'), 'map3');
    assert.deepEqual((await page.inputValue('#start')).split(',').map(Number), MAP3_DEMO.start);
    assert.deepEqual((await page.inputValue('#goal')).split(',').map(Number), MAP3_DEMO.goal);
    const answered = page.waitForResponse((r) => r.url().endsWith('/v1/plan'));
    await page.click('#plan-button');
    const plan = await (await answered).json();
    assert.equal(plan.status, 'reached', plan.message);
    assert.equal(plan.diagnostics.planner, 'apf');

    // The status in words, and the animation playing through in real time.
    await page.waitForSelector('#playback[data-playing="true"]', { timeout: 10_000 });
    const playingSince = Date.now();
    assert.equal(await page.textContent('#status .status-chip'), 'reached');
    assert.equal(await page.textContent('#status .status-message'), plan.message);
    const duration = plan.trajectory.samples.at(-1).t;
    await page.waitForSelector('#playback[data-playing="false"]', { timeout: (duration + 20) * 1000 });
    const played = (Date.now() - playingSince) / 1000;
    assert.ok(played > 0.8 * duration, `the ${duration} s trajectory played in ${played} s`);
    assert.equal(await page.textContent('#clock'), `${duration.toFixed(2)} / ${duration.toFixed(2)} s`);
    const shown = await page.evaluate(() => Object.values(window.dashboard.panda.robot.joints)
      .filter((j) => /^panda_joint[1-7]$/.test(j.name)).map((j) => j.angle));
    shown.forEach((q, j) => assert.ok(Math.abs(q - MAP3_DEMO.goal[j]) < 1e-9, `joint ${j + 1} ends at the goal`));

    // Scrub to a sample: the clock and the arm show it; Play and Pause toggle the playback.
    const middle = plan.trajectory.samples[Math.floor(plan.trajectory.samples.length / 2)];
    await page.locator('#scrub').fill(String(middle.t));
    assert.equal(await page.textContent('#clock'), `${middle.t.toFixed(2)} / ${duration.toFixed(2)} s`);
    const scrubbed = await page.evaluate(() => window.dashboard.panda.robot.joints.panda_joint1.angle);
    assert.ok(Math.abs(scrubbed - middle.position[0]) < 1e-9, `q1 at ${middle.t} s is ${scrubbed}`);
    await page.click('#play');
    await page.waitForSelector('#playback[data-playing="true"]');
    await page.click('#play');
    await page.waitForSelector('#playback[data-playing="false"]');
    assert.equal(await page.textContent('#play'), 'Play');
    await page.locator('#scrub').fill(String(duration));

    // Plots: positions and velocities over time (7 joints each), distance and clearance along the path.
    for (const id of ['plot-positions', 'plot-velocities', 'plot-distance', 'plot-clearance']) {
      assert.equal(await page.locator(`#${id} canvas`).count(), 1, `${id} is drawn`);
    }
    assert.equal(await page.locator('#plot-positions .u-legend .u-series').count(), 8);
    assert.equal(await page.locator('#plot-velocities .u-legend .u-series').count(), 8);
    // Each joint's limits are drawn: both position bounds, and ± the velocity limit.
    const byValue = (a, b) => a - b;
    const drawnGuides = async (id) => JSON.parse(await page.getAttribute(`#${id} .uplot`, 'data-guides')).sort(byValue);
    const limits = robot.joint_limits;
    assert.deepEqual(await drawnGuides('plot-positions'), [...limits.lower, ...limits.upper].sort(byValue));
    assert.deepEqual(await drawnGuides('plot-velocities'), limits.velocity.flatMap((v) => [v, -v]).sort(byValue));
    assert.equal(plan.path_distance_to_goal.length, plan.path.length);
    assert.equal(plan.path_clearance.length, plan.path.length);

    // The diagnostics table says what the response says.
    const table = await diagnosticsTable(page);
    assert.equal(table.iterations, String(plan.diagnostics.iterations));
    assert.equal(table.planner, plan.diagnostics.planner);
    assert.equal(table.robot, plan.robot);
    assert.match(table['final check'], /^passed: \d+ samples/);
    assert.equal(table.seed, String(plan.diagnostics.seed));
    assert.match(table['minimum clearance'], /mm, link .+, box 0 at path row \d+/);
    assert.equal(table['param step_size'], String(plan.diagnostics.params.step_size));

    // Two end-effector traces in the scene: the planner's path and the timed trajectory.
    assert.equal(await page.evaluate(() => window.dashboard.view.traces.children.length), 2);
    assert.deepEqual(consoleErrors, [], 'no console errors while loading and planning');
    mkdirSync(dirname(SCREENSHOT), { recursive: true });
    await page.screenshot({ path: SCREENSHOT, fullPage: true });

    // An invalid goal: the service's problem is shown inline, with its detail.
    await page.fill('#goal', '1.2, 0.4, -0.7, -1.5, 0.2, -1.57, 0.707');
    const refused = page.waitForResponse((r) => r.url().endsWith('/v1/plan'));
    await page.click('#plan-button');
    assert.equal((await refused).status(), 422);
    await page.waitForSelector('#problem:not([hidden])');
    assert.equal(await page.textContent('#problem .problem-detail'), "goal[5] = -1.57 is below joint 6's lower limit -0.0175");
    assert.match(await page.textContent('#problem strong'), /^422 Invalid request value$/);
    // Chromium logs every non-2xx fetch as an error; that one line is the only new one.
    assert.deepEqual(consoleErrors.map((e) => e.replace(/\(.*\)$/, '').trim()),
      ['Failed to load resource: the server responded with a status of 422']);

    // The sliders move the start (or the goal), and the arm follows them live.
    await page.locator('#slider-q1').fill('0.5');
    assert.match(await page.inputValue('#start'), /^0\.5, 0\.4, 0\.7, /);
    assert.equal(await page.evaluate(() => window.dashboard.panda.robot.joints.panda_joint1.angle), 0.5);
    await page.check('input[name="slider-target"][value="goal"]');
    // The goal is still the refused one: its q6 = -1.57 shows at the slider's lower end.
    assert.equal(await page.inputValue('#slider-q6'), '-0.0175', 'the sliders show the goal');
    assert.equal(await page.inputValue('#slider-q1'), '1.2');

    // Another robot profile bounds the sliders by its own limits.
    const fr3 = robot.profiles.find((p) => p.name === 'fr3');
    await page.selectOption('#robot', 'fr3');
    assert.equal(await page.getAttribute('#slider-q4', 'min'), String(fr3.joint_limits.lower[3]));
    await page.selectOption('#robot', robot.name);
    assert.equal(await page.getAttribute('#slider-q4', 'min'), String(robot.joint_limits.lower[3]));

    // A course map file, pasted or uploaded, and boxes as JSON are drawn as they are given.
    const drawnBoxes = () => page.evaluate(() => window.dashboard.view.boxes.children.length / 2);
    await page.check('input[name="map-source"][value="text"]');
    await page.fill('#map-text', '# two boxes\nblock 0.3 -0.2 0.0 0.5 0.2 0.3\nblock -0.5 -0.5 0 -0.4 0.5 1\n');
    assert.equal(await drawnBoxes(), 2);
    await page.setInputFiles('#map-file', { name: 'lab.txt', mimeType: 'text/plain', buffer: Buffer.from('block 0.3 -0.2 0.0 0.5 0.2 0.3\n') });
    await page.waitForFunction(() => document.getElementById('map-text').value.startsWith('block 0.3'));
    assert.equal(await drawnBoxes(), 1);
    await page.check('input[name="map-source"][value="boxes"]');
    await page.fill('#map-boxes', '[[0.2, -0.1, 0.05, 0.6, 0.1, 0.45], [0, 0.5, 0, 0.1, 0.6, 0.1], [0, -0.6, 0, 0.1, -0.5, 0.1]]');
    assert.equal(await drawnBoxes(), 3);
    // Posed objects and MoveIt's collision objects are drawn at their poses, and planned.
    const turn = [0, 0, Math.sin(Math.PI / 12), Math.cos(Math.PI / 12)];
    await page.fill('#map-boxes', JSON.stringify({ objects: [
      { id: 'block', type: 'box', size: [0.3, 0.2, 0.3], position: [0.42, 0, 0.2], orientation: turn },
      { id: 'can', type: 'cylinder', height: 0.2, radius: 0.04, position: [0.76, 0, 0.45] },
      { type: 'sphere', radius: 0.05, position: [-0.4, 0, 0.6] }] }));
    assert.equal(await drawnBoxes(), 3);
    const objects = await drawnObstacles(page);
    assert.deepEqual(objects.map((o) => o.kind), ['BoxGeometry', 'CylinderGeometry', 'SphereGeometry']);
    assert.deepEqual(objects[0].q.map((c) => c.toFixed(6)), turn.map((c) => c.toFixed(6)));
    await page.fill('#map-boxes', JSON.stringify({ collision_objects: [{
      header: { frame_id: 'panda_link0' }, id: 'cell',
      pose: { position: { x: 0.5, y: 0, z: 0.25 }, orientation: { x: 0, y: 0, z: Math.SQRT1_2, w: Math.SQRT1_2 } },
      primitives: [{ type: 1, dimensions: [0.1, 0.1, 0.1] }, { type: 'SPHERE', dimensions: [0.03] }],
      primitive_poses: [{ position: { x: 0.1, y: 0, z: 0 } }, { position: { x: 0, y: 0, z: 0.3 } }] }] }));
    const cell = await drawnObstacles(page);
    assert.deepEqual(cell.map((o) => o.kind), ['BoxGeometry', 'SphereGeometry']);
    // The object turned 90° about z carries its box's x offset onto the base's y.
    assert.deepEqual(cell[0].p.map((c) => c.toFixed(6)), [0.5, 0.1, 0.25].map((c) => c.toFixed(6)));
    await page.selectOption('#course-pair', 'map3-demo');
    await page.check('input[name="map-source"][value="boxes"]');
    await page.fill('#map-boxes', JSON.stringify({ objects: [
      { id: 'can', type: 'cylinder', height: 0.2, radius: 0.04, position: [0.76, 0, 0.45] }] }));
    const planned = page.waitForResponse((r) => r.url().endsWith('/v1/plan'));
    await page.click('#plan-button');
    const amongObjects = await (await planned).json();
    assert.equal(amongObjects.status, 'reached', amongObjects.message);
    assert.equal(amongObjects.diagnostics.min_clearance.id, 'can');
    await page.waitForSelector('#playback[data-playing="false"]', { timeout: 30_000 });

    // A plan the field cannot finish (map1's plate) has no trajectory: the page steps
    // through its path rows instead and says why there are no velocities.
    await page.selectOption('#course-pair', 'map1-demo');
    await page.waitForFunction(() => window.dashboard.view.boxes.children.length === 2, null, { timeout: 5_000 });
    const stopped = page.waitForResponse((r) => r.url().endsWith('/v1/plan'));
    await page.click('#plan-button');
    const failed = await (await stopped).json();
    assert.notEqual(failed.status, 'reached');
    assert.equal(failed.trajectory, null);
    await page.waitForFunction((status) => document.querySelector('#status .status-chip')?.textContent === status.replaceAll('_', ' '), failed.status);
    assert.equal(await page.textContent('#status .status-message'), failed.message);
    assert.match(await page.textContent('#plot-velocities'), /^no timed trajectory, so no velocities: no trajectory: the plan ended with status /);
    await page.waitForSelector('#playback[data-playing="false"]', { timeout: 30_000 });
    const rows = failed.path.length;
    assert.equal(await page.textContent('#clock'), `${((rows - 1) * 0.01).toFixed(2)} / ${((rows - 1) * 0.01).toFixed(2)} s`);
    assert.equal(consoleErrors.length, 1, 'no new console errors');
    assert.deepEqual(outside, [], 'the page asked for nothing outside the service while planning');
  } finally {
    await browser.close();
    await stopService(child);
  }
});
