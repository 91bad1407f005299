// The dashboard's entry point: loads the catalogue (maps, course pairs, robot limits) and
// the arm, wires the form to the scene, posts plans and shows their results: the status,
// the diagnostics, the plots, the end-effector traces and the arm moving in real time.
// The Experiments view's cells come back here: a clicked cell is planned and shown the same way.

import { getCoursePairs, getMaps, getRobot, postPlan, ProblemError, storedToken, storeToken } from './api.js';
import { showDiagnostics, showStatus } from './diagnostics.js';
import { ExperimentForm } from './experiment_form.js';
import { ExperimentView } from './experiment_view.js';
import { FormError, PlanForm } from './form.js';
import { jointLimits, profileNames } from './limits.js';
import { Playback } from './playback.js';
import { Plots } from './plots.js';
import { loadPanda } from './robot.js';
import { PATH_COLOR, SceneView, TRAJECTORY_COLOR } from './scene.js';

/** The pair shown first: the course's map3 demo. */
const FIRST_PAIR = 'map3-demo';
/** The pace at which a plan without a timed trajectory steps through its path rows. */
const ROW_SECONDS = 0.01;
/** At most this many trajectory samples go into the end-effector trace. */
const TRACE_POINTS = 1500;

const $ = (id) => document.getElementById(id);

async function start() {
  const view = new SceneView($('view'));
  const packageUrl = document.querySelector('meta[name="robot-package"]').content;
  const [maps, pairs, robotDocument, panda] = await Promise.all([
    getMaps(), getCoursePairs(), getRobot(), loadPanda(packageUrl),
  ]);
  view.add(panda.robot);
  const limitsOf = (profile) => jointLimits(robotDocument, profile);
  const plots = new Plots({
    positions: $('plot-positions'), velocities: $('plot-velocities'),
    distance: $('plot-distance'), clearance: $('plot-clearance'),
  });
  const player = new Player(panda, view, plots);

  const pose = (q) => {
    player.stop();
    panda.setConfiguration(q);
    view.render();
    showPose(panda, q);
  };
  const catalogue = { maps: maps.maps, pairs: pairs.pairs, profiles: profileNames(robotDocument), limitsOf };
  const form = new PlanForm($('plan-form'), catalogue, {
    onObstacles: (obstacles) => view.setObstacles(obstacles),
    onPose: pose,
    onSubmit: () => plan(form, player, limitsOf),
  });
  await form.choosePair(pairs.pairs.some((p) => p.name === FIRST_PAIR) ? FIRST_PAIR : pairs.pairs[0].name);
  const experimentForm = new ExperimentForm($('experiments'), { pairs: pairs.pairs, maps: maps.maps });
  experimentForm.choosePairs([form.field('course-pair').value]);
  const experiments = new ExperimentView(experimentForm, {
    showProblem,
    onCell: (request, label) => {
      form.load(request);
      $('view-panel').scrollIntoView({ behavior: 'smooth' });
      send(request, player, limitsOf, label);
    },
  });
  planButtons(true);
  $('exp-run').disabled = false;
  $('load-state').textContent = `ready: ${robotDocument.name}, ${maps.maps.length} maps, ${pairs.pairs.length} course pairs`;
  // For the browser console and the page test.
  window.dashboard = { panda, view, player, experiments };
}

async function plan(form, player, limitsOf) {
  let request;
  try {
    request = form.request();
  } catch (error) {
    if (!(error instanceof FormError)) throw error;
    showProblem($('problem'), { title: 'Not sent', detail: error.message });
    return;
  }
  await send(request, player, limitsOf, 'planned');
}

/** Posts `request` as it is and shows its result; `label` says what was planned. */
async function send(request, player, limitsOf, label) {
  const problem = $('problem');
  problem.hidden = true;
  planButtons(false);
  $('load-state').textContent = 'planning…';
  try {
    const result = await postPlan(request);
    $('load-state').textContent = `${label} in ${result.diagnostics.planning_time_ms.toFixed(1)} ms`;
    showResult(result, player, limitsOf(result.robot));
  } catch (error) {
    if (!(error instanceof ProblemError)) throw error;
    $('load-state').textContent = `refused (HTTP ${error.status})`;
    showProblem(problem, error.problem, error.status);
  } finally {
    planButtons(true);
  }
}

/** Enables or disables everything that sends a plan: the Plan button and the lab examples'. */
function planButtons(enabled) {
  for (const button of document.querySelectorAll('#plan-button, #lab-examples button')) button.disabled = !enabled;
}

function showProblem(element, problem, status) {
  const title = document.createElement('strong');
  title.textContent = status ? `${status} ${problem.title}` : problem.title;
  const detail = document.createElement('span');
  detail.className = 'problem-detail';
  detail.textContent = problem.detail;
  element.replaceChildren(title, document.createTextNode(': '), detail);
  element.hidden = false;
}

function showResult(result, player, limits) {
  $('result').hidden = false;
  showStatus($('status'), result);
  showDiagnostics($('diagnostics').tBodies[0], result);
  const motion = motionOf(result);
  const path = {
    rows: fullPathRows(result.path_rows),
    distance: result.path_distance_to_goal,
    clearance: result.path_clearance,
    tolerance: result.diagnostics.params.tolerance,
  };
  player.load(result, motion, path, limits);
  player.playback.play();
}

/**
 * The planner's row number of each returned path row, so the plots' rows are the ones
 * `diagnostics.min_clearance.path_index` names: a thinned path keeps row k·(total − 1)/(n − 1)
 * (integer division) of the total for k = 0…n − 1 (`thin_path` in src/api/plan.rs).
 */
function fullPathRows({ total, returned }) {
  if (returned === total) return Array.from({ length: returned }, (_, k) => k);
  return Array.from({ length: returned }, (_, k) => Math.floor((k * (total - 1)) / (returned - 1)));
}

/**
 * What plays: the timed trajectory's samples (the form always asks for them), or the path
 * rows at a fixed pace when there is no trajectory.
 */
function motionOf(result) {
  if (result.trajectory && result.trajectory.samples) {
    const samples = result.trajectory.samples;
    return {
      timed: true,
      samples,
      times: samples.map((s) => s.t),
      positions: samples.map((s) => s.position),
      velocities: samples.map((s) => s.velocity),
    };
  }
  const samples = result.path.map((position, i) => ({ t: i * ROW_SECONDS, position }));
  return {
    timed: false,
    samples,
    times: samples.map((s) => s.t),
    positions: result.path,
    velocities: null,
    reason: result.trajectory_error,
  };
}

/** The playback controls, the arm, the traces and the plots' marker, kept in step. */
class Player {
  constructor(panda, view, plots) {
    this.panda = panda;
    this.view = view;
    this.plots = plots;
    this.playback = null;
    this.button = $('play');
    this.scrub = $('scrub');
    this.button.addEventListener('click', () => {
      if (!this.playback) return;
      if (this.playback.playing) this.playback.pause(); else this.playback.play();
    });
    this.scrub.addEventListener('input', () => this.playback?.seek(Number(this.scrub.value)));
  }

  load(result, motion, path, limits) {
    this.stop();
    const start = result.path[0];
    const pathTrace = this.panda.trace(result.path, start);
    const every = Math.max(1, Math.ceil(motion.samples.length / TRACE_POINTS));
    const traced = motion.timed
      ? this.panda.trace(motion.samples.filter((_, i) => i % every === 0 || i === motion.samples.length - 1)
        .map((s) => s.position), start)
      : [];
    this.view.setTraces([
      { points: pathTrace, color: PATH_COLOR },
      { points: traced, color: TRAJECTORY_COLOR },
    ]);
    this.plots.show(motion, path, limits);
    this.playback = new Playback(motion.samples, (q, t) => this.frame(q, t), (playing) => this.state(playing));
    this.scrub.max = String(this.playback.duration);
    this.scrub.step = String(motion.timed ? result.trajectory.sample_period : ROW_SECONDS);
    this.scrub.disabled = false;
    this.button.disabled = false;
    this.frame(start, 0);
  }

  stop() {
    this.playback?.pause();
  }

  frame(q, t) {
    this.panda.setConfiguration(q);
    this.view.render();
    this.plots.setTime(t);
    this.scrub.value = String(t);
    $('clock').textContent = `${t.toFixed(2)} / ${this.playback.duration.toFixed(2)} s`;
    showPose(this.panda, q);
  }

  state(playing) {
    this.button.textContent = playing ? 'Pause' : 'Play';
    $('playback').dataset.playing = String(playing);
  }
}

function showPose(panda, q) {
  const [x, y, z] = panda.endEffectorAt(q);
  $('pose').textContent = `q = [${q.map((v) => v.toFixed(3)).join(', ')}] rad · end effector `
    + `(${x.toFixed(3)}, ${y.toFixed(3)}, ${z.toFixed(3)}) m`;
}

/** The access-token form: a new token is kept for this tab and the page reloads with it. */
function watchTokenForm() {
  $('token').value = storedToken();
  $('token-form').addEventListener('submit', (event) => {
    event.preventDefault();
    storeToken($('token').value.trim());
    window.location.reload();
  });
}

watchTokenForm();
start().catch((error) => {
  const needsToken = error instanceof ProblemError && (error.status === 401 || error.status === 403);
  $('load-state').textContent = `could not start: ${error.message}`
    + (needsToken ? ' (give an access token with the read and plan scopes above)' : '');
  throw error;
});
