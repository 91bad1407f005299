// The lab examples in the dashboard: the real service binary on an ephemeral loopback port
// and headless Chromium. The map picker offers lab-shelf among the built-in maps; picked, its
// posed objects are drawn as the service's document gives them (type, position, turn); its
// example button plans its start and goal by name in one click, and the motion plays through
// to the goal with the final check passed.
// Run by scripts/dashboard-test.sh (PANDA_PLANNER_BIN, CHROMIUM).

import assert from 'node:assert/strict';
import { test } from 'node:test';
import { diagnosticsTable, drawnObstacles, launchBrowser, startService, stopService } from './harness.mjs';

const GEOMETRY = { box: 'BoxGeometry', cylinder: 'CylinderGeometry', sphere: 'SphereGeometry' };

test('the dashboard draws lab-shelf with its objects at their poses and plans it with a click', { timeout: 90_000 }, async () => {
  const { url, child } = await startService();
  const browser = await launchBrowser();
  try {
    const page = await browser.newPage({ viewport: { width: 1440, height: 1000 } });
    const errors = [];
    page.on('pageerror', (error) => errors.push(error.message));
    await page.goto(`${url}/`);
    await page.waitForFunction(() => document.getElementById('load-state').textContent.startsWith('ready'), null, { timeout: 30_000 });
    const shelf = await (await fetch(`${url}/v1/maps/lab-shelf`)).json();
    const pair = (await (await fetch(`${url}/v1/course-pairs`)).json()).pairs.find((p) => p.name === 'lab-shelf-demo');

    // The picker lists the lab examples apart from the course maps, with their object counts.
    const groups = await page.$$eval('#map-name optgroup', (gs) => gs.map((g) => [g.label, [...g.children].map((o) => o.textContent)]));
    assert.deepEqual(groups.map(([label]) => label), ['course maps', 'lab examples']);
    assert.ok(groups[1][1].includes(`lab-shelf (${shelf.objects.length} objects)`), JSON.stringify(groups));

    // Picked, its objects are drawn: one solid (and its outline) per object, at its pose.
    await page.selectOption('#map-name', 'lab-shelf');
    await page.waitForFunction((count) => window.dashboard.view.boxes.children.length === 2 * count, shelf.objects.length, { timeout: 5_000 });
    assert.equal(await page.textContent('#map-description'), shelf.description);
    const solids = await drawnObstacles(page);
    assert.deepEqual(solids.map((s) => s.kind), shelf.objects.map((o) => GEOMETRY[o.type]));
    shelf.objects.forEach((object, i) => {
      const near = (a, b) => a.every((v, k) => Math.abs(v - b[k]) < 1e-6);
      assert.ok(near(solids[i].p, object.position), `${object.id} is drawn at its position`);
      assert.ok(near(solids[i].q, object.orientation ?? [0, 0, 0, 1]), `${object.id} is drawn turned as it is`);
    });
    assert.ok(solids.some((s) => Math.abs(s.q[2]) > 1e-3), 'the shelf is drawn turned about z');

    // One click plans the example's start and goal by name, and the motion plays to the goal.
    const answered = page.waitForResponse((r) => r.url().endsWith('/v1/plan'));
    await page.click('#lab-examples button[data-pair="lab-shelf-demo"]');
    const response = await answered;
    const sent = response.request().postDataJSON();
    assert.equal(sent.map, 'lab-shelf');
    assert.deepEqual([sent.start, sent.goal].map((q) => q.map((v) => v.toFixed(5))), [pair.start, pair.goal].map((q) => q.map((v) => v.toFixed(5))));
    const plan = await response.json();
    assert.equal(plan.status, 'reached', plan.message);
    assert.equal(await page.inputValue('#course-pair'), 'lab-shelf-demo');
    assert.equal(await page.evaluate(() => window.dashboard.view.boxes.children.length), 2 * shelf.objects.length);
    await page.waitForSelector('#playback[data-playing="true"]', { timeout: 10_000 });
    const duration = plan.trajectory.samples.at(-1).t;
    await page.waitForSelector('#playback[data-playing="false"]', { timeout: (duration + 20) * 1000 });
    assert.equal(await page.textContent('#clock'), `${duration.toFixed(2)} / ${duration.toFixed(2)} s`);
    const end = plan.trajectory.samples.at(-1).position;
    const shown = await page.evaluate(() => Object.values(window.dashboard.panda.robot.joints)
      .filter((j) => /^panda_joint[1-7]$/.test(j.name)).map((j) => j.angle));
    shown.forEach((q, j) => assert.ok(Math.abs(q - end[j]) < 1e-9, `joint ${j + 1} ends where the motion ends`));
    const table = await diagnosticsTable(page);
    assert.match(table['final check'], /^passed: \d+ samples/);
    const nearest = plan.diagnostics.min_clearance;
    assert.ok(shelf.objects.some((o) => o.id === nearest.id), `the nearest obstacle is one of the shelf's: ${nearest.id}`);
    assert.match(table['minimum clearance'], new RegExp(`, link ${nearest.link}, object "${nearest.id}" \\(box ${nearest.box}\\) at path row \\d+$`));
    assert.deepEqual(errors, []);
  } finally {
    await browser.close();
    await stopService(child);
  }
});
