// The dashboard's Experiments view in headless Chromium against the real service: it builds
// a small study of the map3 course pair in the form (α × two gain shapes × two seeds), runs
// it, and checks that the progress bar reaches the total, that the summary table and the
// plots show the summaries the service streamed, and that a click on a cell plans exactly
// that cell again in the plan view (same request, same iterations). Then it checks that a
// refused document shows the service's detail naming the field (a value out of range, an
// unknown parameter, too many cells), and that Stop ends a running experiment.
// Run by scripts/dashboard-test.sh (PANDA_PLANNER_BIN, CHROMIUM, EXPERIMENTS_SCREENSHOT).

import assert from 'node:assert/strict';
import { mkdirSync } from 'node:fs';
import { dirname } from 'node:path';
import { test } from 'node:test';
import { readEvents } from '../src/sse.js';
import { launchBrowser, startService, stopService } from './harness.mjs';

const SCREENSHOT = process.env.EXPERIMENTS_SCREENSHOT || 'target/dashboard/experiments.png';
/** The service's cell limit in this test, so that a document over it is quick to write. */
const CELL_LIMIT = 200;
const STUDY = {
  problems: [{ course_pair: 'map3-demo' }],
  grid: { step_size: [0.01, 0.03], attractive_gain: ['scalar', 'increasing'] },
  seeds: 2,
  timeout_ms: 2000,
  planner: 'apf',
};

/** The events of an SSE body already read whole, `data` parsed. */
async function eventsOf(text) {
  const body = new Blob([text]).stream();
  const events = [];
  for await (const { event, data } of readEvents(body)) events.push({ event, data: JSON.parse(data) });
  return events;
}

test('the Experiments view runs a study, shows its summary and plots, and loads a cell into the plan view', { timeout: 170_000 }, async (t) => {
  const { url, child } = await startService({ PANDA_PLANNER_MAX_EXPERIMENT_CELLS: String(CELL_LIMIT) });
  // A binary built before the experiments branch has no such route: say so instead of
  // failing on it (any other answer, a refusal included, means the route is there).
  const probe = await fetch(`${url}/v1/experiments`, { method: 'POST', headers: { 'content-type': 'application/json' }, body: '{}' });
  await probe.body?.cancel();
  if (probe.status === 404 || probe.status === 405) {
    await stopService(child);
    t.skip(`this service binary does not serve POST /v1/experiments (HTTP ${probe.status})`);
    return;
  }
  const browser = await launchBrowser();
  try {
    const page = await browser.newPage({ viewport: { width: 1440, height: 1000 } });
    const pageErrors = [];
    page.on('pageerror', (error) => pageErrors.push(error.message));
    await page.route((requested) => requested.origin !== url, (route) => route.abort('internetdisconnected'));
    await page.goto(`${url}/`);
    await page.waitForFunction(() => document.getElementById('load-state').textContent.startsWith('ready'), null, { timeout: 30_000 });

    // The form writes the document: the shown course pair is already the problem, and the
    // grid starts with α and the three gain shapes; narrow it to two shapes and two seeds.
    const gridValues = page.locator('#exp-grid .grid-values');
    assert.equal(await page.locator('#exp-grid .grid-key').nth(0).inputValue(), 'step_size');
    assert.equal(await page.locator('#exp-grid .grid-key').nth(1).inputValue(), 'attractive_gain');
    await gridValues.nth(1).fill('scalar, increasing');
    await page.fill('#exp-seeds', '2');
    assert.deepEqual(JSON.parse(await page.inputValue('#exp-document')), STUDY);

    // Run it: the stream is read as it comes, and the progress bar reaches the total.
    // A small study can finish before the test looks, so the page records each change of
    // its running state, with whether Stop was enabled at that moment.
    await page.evaluate(() => {
      const view = document.getElementById('experiments');
      const stop = document.getElementById('exp-stop');
      window.runningStates = [];
      new MutationObserver(() => window.runningStates.push([view.dataset.running, !stop.disabled]))
        .observe(view, { attributes: true, attributeFilter: ['data-running'] });
    });
    const streamed = page.waitForResponse((r) => r.url().endsWith('/v1/experiments'));
    await page.click('#exp-run');
    const response = await streamed;
    assert.equal(response.status(), 200);
    assert.match(response.headers()['content-type'], /^text\/event-stream/);
    await page.waitForSelector('#experiments[data-running="false"]', { timeout: 90_000 });
    assert.deepEqual(await page.evaluate(() => window.runningStates), [['true', true], ['false', false]],
      'the view ran with Stop enabled, then stopped with it disabled');
    const events = await eventsOf(await response.text());
    const experiment = events.find((e) => e.event === 'experiment').data;
    const cells = events.filter((e) => e.event === 'cell').map((e) => e.data);
    const summaries = events.filter((e) => e.event === 'summary').map((e) => e.data);
    assert.equal(experiment.total, 8);
    assert.equal(cells.length, 8);
    assert.match(await page.textContent('#exp-state'), /^finished 8 of 8 cells in /);
    assert.equal(await page.getAttribute('#exp-progress', 'data-done'), '8');
    assert.equal(await page.getAttribute('#exp-progress', 'data-total'), '8');
    assert.equal(await page.evaluate(() => document.getElementById('exp-progress').value), 8);
    assert.match(await page.textContent('#exp-progress-text'), /^8 \/ 8 cells · /);

    // The summary table: one row per setting, in order, with the service's counts and rates.
    const rows = await page.$$eval('#exp-summary tbody tr', (trs) => trs.map((tr) => [...tr.cells].map((td) => td.textContent)));
    const header = await page.$$eval('#exp-summary thead th', (ths) => ths.map((th) => th.textContent));
    assert.deepEqual(header.slice(0, 5), ['setting', 'step_size', 'attractive_gain', 'cells', 'reached']);
    assert.equal(rows.length, 4);
    assert.deepEqual(rows.map((r) => r.slice(0, 3)),
      [['0', '0.01', 'scalar'], ['1', '0.01', 'increasing'], ['2', '0.03', 'scalar'], ['3', '0.03', 'increasing']]);
    summaries.forEach((s, i) => {
      assert.equal(rows[i][3], '2', `setting ${i} has two cells`);
      assert.equal(rows[i][4], String(s.reached));
      assert.equal(rows[i][4], String(cells.filter((c) => c.setting === i && c.status === 'reached').length));
      assert.equal(rows[i][5], `${(s.reach_rate * 100).toFixed(1)} %`);
    });

    // The plots: reach rate with every setting's interval, the heatmap over the two grid
    // parameters, and one convergence curve per setting.
    assert.equal(await page.locator('#exp-plot-reach canvas').count(), 1);
    const intervals = JSON.parse(await page.getAttribute('#exp-plot-reach .uplot', 'data-intervals'));
    assert.deepEqual(intervals, summaries.map((s) => [s.setting, ...s.reach_interval]));
    assert.equal(await page.inputValue('#exp-heatmap-x'), 'step_size');
    assert.equal(await page.inputValue('#exp-heatmap-y'), 'attractive_gain');
    const heat = await page.$$eval('#exp-heatmap td', (tds) => tds.map((td) => Number(td.dataset.rate)));
    // Rows are the gain shapes, columns α: a cell is the one setting with that pair.
    assert.deepEqual(heat, [summaries[0], summaries[2], summaries[1], summaries[3]].map((s) => s.reached / s.cells));
    assert.equal(await page.locator('#exp-plot-convergence canvas').count(), 1);
    assert.equal(await page.locator('#exp-plot-convergence .u-legend .u-series').count(), 1 + summaries.length);

    // Every cell is a row; clicking one plans exactly that cell again in the plan view.
    assert.equal(await page.locator('#exp-cells tbody tr').count(), 8);
    const chosen = cells.find((c) => c.status === 'reached') ?? cells[5];
    const problem = experiment.problems[chosen.problem];
    const replanned = page.waitForRequest((r) => r.url().endsWith('/v1/plan'));
    const answered = page.waitForResponse((r) => r.url().endsWith('/v1/plan'));
    await page.click(`#exp-cells tr[data-index="${chosen.index}"]`);
    const sent = (await replanned).postDataJSON();
    assert.deepEqual(sent, { map: problem.map, start: problem.start, goal: problem.goal, ...chosen.request });
    const plan = await (await answered).json();
    assert.equal(plan.status, chosen.status, plan.message);
    if (chosen.status !== 'timeout') assert.equal(plan.diagnostics.iterations, chosen.iterations);
    await page.waitForFunction((status) => document.querySelector('#status .status-chip')?.textContent === status.replaceAll('_', ' '), chosen.status);
    assert.match(await page.textContent('#load-state'), new RegExp(`^experiment cell ${chosen.index}: map3-demo, `));
    // The form shows the cell's plan, so Plan sends the same request again.
    assert.equal(await page.inputValue('#map-name'), 'map3');
    assert.equal(await page.inputValue('#planner'), 'apf');
    assert.equal(await page.inputValue('#seed'), String(chosen.seed));
    assert.equal(await page.inputValue('#param-step_size'), String(chosen.request.params.step_size));
    assert.equal(await page.evaluate(() => window.dashboard.view.boxes.children.length > 0), true, 'map3 is drawn');
    // (The form always names a robot profile: the default one when the cell gives none; and
    // with its sample period field empty it asks for 10 ms samples to animate, which do not
    // change the plan.)
    const defaultProfile = await page.$eval('#robot option', (o) => o.value);
    const [again] = await Promise.all([page.waitForRequest((r) => r.url().endsWith('/v1/plan')), page.click('#plan-button')]);
    assert.deepEqual(again.postDataJSON(), { robot: defaultProfile, sample_period: 0.01, ...sent });
    assert.equal((await (await again.response()).json()).status, chosen.status);
    mkdirSync(dirname(SCREENSHOT), { recursive: true });
    await page.locator('#experiments').screenshot({ path: SCREENSHOT });

    // A refused document: the service's problem is shown with the detail that names the field.
    const refusal = async (document, status, detail) => {
      await page.fill('#exp-document', JSON.stringify(document));
      const answer = page.waitForResponse((r) => r.url().endsWith('/v1/experiments'));
      await page.click('#exp-run');
      assert.equal((await answer).status(), status);
      await page.waitForSelector('#exp-problem:not([hidden])');
      assert.match(await page.textContent('#exp-problem .problem-detail'), detail);
      assert.match(await page.textContent('#exp-problem strong'), new RegExp(`^${status} `));
      assert.equal(await page.textContent('#exp-state'), `refused (HTTP ${status})`);
      assert.equal(await page.isHidden('#exp-results'), true, 'a refused document shows no results');
    };
    await refusal({ ...STUDY, grid: { step_size: [0.01, 2] } }, 422, /^grid\.step_size\[1\]: params\.step_size = 2: must be > 0 and <= 1/);
    await refusal({ ...STUDY, grid: { alpha: [0.01] } }, 400, /^grid\.alpha: unknown field `alpha`/);
    await refusal({ ...STUDY, seeds: 100 }, 422, new RegExp(`^cells: .* is more than the limit of ${CELL_LIMIT}`));

    // Stop: a study of 100 random pairs is stopped after its first cells arrive.
    await page.fill('#exp-document', JSON.stringify({ problems: [{ random_pairs: 100, map: 'map2' }],
      grid: { step_size: [0.01] }, seeds: 1, timeout_ms: 2000, planner: 'apf' }));
    await page.click('#exp-run');
    await page.waitForSelector('#exp-cells tbody tr', { timeout: 30_000 });
    await page.click('#exp-stop');
    await page.waitForSelector('#experiments[data-running="false"]', { timeout: 10_000 });
    const shown = await page.locator('#exp-cells tbody tr').count();
    assert.match(await page.textContent('#exp-state'), new RegExp(`^stopped after ${shown} of 100 cells$`));
    assert.ok(shown < 100, `${shown} cells arrived before Stop`);
    assert.equal(await page.isHidden('#exp-problem'), true);
    assert.deepEqual(pageErrors, [], 'no page errors');
  } finally {
    await browser.close();
    await stopService(child);
  }
});
