// The Experiments view's run: posts the document, reads the event stream (experiment,
// cell, progress, summary, end, error), and shows the progress bar, every cell as a table
// row, the summary per setting as a table, and the summary plots. A click on a cell row
// hands that cell's exact plan request (its problem's map, start and goal and its
// `request`) to the plan view.
//
// # Behaviour
// Stop aborts the fetch; the service stops the experiment when the connection closes, and
// the view says how many cells had arrived. A refused document (4xx problem) or an `error`
// event is shown with its detail, which names the field.

import { postExperiment, ProblemError } from './api.js';
import { ExperimentPlots } from './experiment_plots.js';
import { describe, describeValue, gridKeys } from './experiment_values.js';

const $ = (id) => document.getElementById(id);

export class ExperimentView {
  /**
   * @param {import('./experiment_form.js').ExperimentForm} form
   * @param {{onCell: (request: object, label: string) => void,
   *          showProblem: (element: HTMLElement, problem: object, status?: number) => void}} events
   */
  constructor(form, events) {
    this.form = form;
    this.events = events;
    this.plots = new ExperimentPlots({
      reach: $('exp-plot-reach'), heatmap: $('exp-heatmap'), heatmapX: $('exp-heatmap-x'),
      heatmapY: $('exp-heatmap-y'), convergence: $('exp-plot-convergence'),
    });
    this.controller = null;
    $('exp-run').addEventListener('click', () => this.run());
    $('exp-stop').addEventListener('click', () => this.controller?.abort());
    $('exp-cells').tBodies[0].addEventListener('click', (event) => {
      const row = event.target.closest('tr[data-index]');
      if (row) this.openCell(Number(row.dataset.index));
    });
  }

  async run() {
    const problem = $('exp-problem');
    problem.hidden = true;
    this.reset();
    this.controller = new AbortController();
    this.setRunning(true);
    this.setState('starting…');
    try {
      for await (const { event, data } of postExperiment(this.form.documentText(), this.controller.signal)) {
        this.handle(event, data);
      }
      if (this.state !== 'ended') this.setState(`the stream closed after ${this.cells.size} cells, before its end`);
    } catch (error) {
      if (error.name === 'AbortError') {
        this.setState(`stopped after ${this.cells.size} of ${this.experiment?.total ?? '?'} cells`);
      } else if (error instanceof ProblemError) {
        this.setState(`refused (HTTP ${error.status})`);
        this.events.showProblem(problem, error.problem, error.status);
      } else {
        this.setState(`failed: ${error.message}`);
        throw error;
      }
    } finally {
      this.controller = null;
      this.setRunning(false);
    }
  }

  reset() {
    this.experiment = null;
    this.cells = new Map();
    this.summaries = [];
    this.state = 'running';
    $('exp-cells').tBodies[0].replaceChildren();
    $('exp-summary').replaceChildren();
    this.plots.clear();
    $('exp-results').hidden = true;
    this.showProgress({ done: 0, total: 0, elapsed_ms: 0, remaining_ms: null });
  }

  handle(event, data) {
    if (event === 'experiment') {
      this.experiment = data;
      $('exp-results').hidden = false;
      this.showProgress({ done: data.from_cell, total: data.total, elapsed_ms: 0, remaining_ms: null });
      this.setState(`running ${data.total} cells: ${data.problems.length} problems × ${data.settings.length} settings × ${data.seeds.length} seeds`);
    } else if (event === 'cell') {
      this.cells.set(data.index, data);
      $('exp-cells').tBodies[0].append(this.cellRow(data));
      // Progress events come at most every 500 ms; the bar counts every cell meanwhile.
      this.showProgress({ ...this.progress, done: data.index + 1 });
    } else if (event === 'progress') {
      this.showProgress(data);
    } else if (event === 'summary') {
      this.summaries.push(data);
    } else if (event === 'end') {
      this.state = 'ended';
      this.showProgress({ ...data, remaining_ms: 0 });
      this.setState(`finished ${data.done} of ${data.total} cells in ${seconds(data.elapsed_ms)}`);
      this.showSummary();
    } else if (event === 'error') {
      this.state = 'ended';
      this.setState(`stopped by the service (${data.status})`);
      this.events.showProblem($('exp-problem'), data, data.status);
    }
  }

  showProgress(progress) {
    this.progress = progress;
    const { done, total, elapsed_ms: elapsed, remaining_ms: remaining } = progress;
    const bar = $('exp-progress');
    bar.max = Math.max(total, 1);
    bar.value = done;
    bar.dataset.done = String(done);
    bar.dataset.total = String(total);
    const eta = total > 0 && done >= total ? 'all done' : remaining == null ? 'estimating…' : `about ${seconds(remaining)} left`;
    $('exp-progress-text').textContent = `${done} / ${total} cells · ${seconds(elapsed)} elapsed · ${eta}`;
  }

  setState(text) {
    $('exp-state').textContent = text;
  }

  setRunning(running) {
    $('exp-run').disabled = running;
    $('exp-stop').disabled = !running;
    $('experiments').dataset.running = String(running);
  }

  cellRow(cell) {
    const problem = this.experiment.problems[cell.problem];
    const tr = document.createElement('tr');
    tr.dataset.index = String(cell.index);
    tr.className = `cell ${cell.status}`;
    tr.tabIndex = 0;
    tr.title = 'load this plan into the scene';
    tr.append(...[cell.index, problem.name, describe(cell.values), cell.seed, cell.status.replaceAll('_', ' '),
      cell.iterations, cell.path_length.toFixed(3), cell.final_error.toFixed(4), cell.planning_time_ms.toFixed(1)]
      .map((value) => td(value)));
    tr.addEventListener('keydown', (event) => { if (event.key === 'Enter') this.openCell(cell.index); });
    return tr;
  }

  /** The plan request that plans cell `index` again: its problem's map, start and goal and its `request`. */
  cellRequest(index) {
    const cell = this.cells.get(index);
    const { map, start, goal } = this.experiment.problems[cell.problem];
    return { map, start, goal, ...cell.request };
  }

  openCell(index) {
    const cell = this.cells.get(index);
    const problem = this.experiment.problems[cell.problem];
    this.events.onCell(this.cellRequest(index),
      `experiment cell ${index}: ${problem.name}, ${describe(cell.values)}, seed ${cell.seed}`);
  }

  showSummary() {
    const keys = gridKeys(this.experiment.settings[0] ?? {});
    const header = ['setting', ...keys, 'cells', 'reached', 'reach rate', '95 % interval', 'median time (ms)',
      'p95 time (ms)', 'median path length (rad)', 'median iterations', 'statuses'];
    const thead = document.createElement('thead');
    thead.append(tr(header.map((h) => th(h))));
    const tbody = document.createElement('tbody');
    for (const s of this.summaries) {
      const row = tr([s.setting, ...keys.map((k) => describeValue(s.values[k])), s.cells, s.reached,
        percent(s.reach_rate), s.reach_interval ? `${percent(s.reach_interval[0])} – ${percent(s.reach_interval[1])}` : '–',
        fixed(s.median_time_ms, 1), fixed(s.p95_time_ms, 1), fixed(s.median_path_length, 3), fixed(s.median_iterations, 0),
        Object.entries(s.status_counts).map(([k, n]) => `${k.replaceAll('_', ' ')} ${n}`).join(', ')].map((v) => td(v)));
      row.dataset.setting = String(s.setting);
      tbody.append(row);
    }
    $('exp-summary').replaceChildren(thead, tbody);
    this.plots.show(this.experiment, this.summaries);
  }
}

function seconds(ms) {
  return ms < 10_000 ? `${(ms / 1000).toFixed(1)} s` : `${Math.round(ms / 1000)} s`;
}

function percent(rate) {
  return rate == null ? '–' : `${(rate * 100).toFixed(1)} %`;
}

function fixed(value, digits) {
  return value == null ? '–' : value.toFixed(digits);
}

function td(value) {
  const cell = document.createElement('td');
  cell.textContent = String(value);
  return cell;
}

function th(value) {
  const cell = document.createElement('th');
  cell.textContent = value;
  return cell;
}

function tr(cells) {
  const row = document.createElement('tr');
  row.append(...cells);
  return row;
}
