// The experiment summary's plots: the reach rate of each setting with its 95 % Wilson
// interval as a whisker, a heatmap of the reach rate over two grid parameters chosen by
// the reader, and every setting's median convergence curve ‖q − q_goal‖ overlaid.
//
// # Behaviour
// The heatmap pools the settings that share a pair of values (reached cells over cells, so
// the other parameters and the seeds are averaged in proportion to their cells); a grid with
// one parameter has no heatmap and says so. The reach plot lists the intervals it drew in
// its `data-intervals` attribute and the heatmap its rates in `data-rate`, for the page test.

import uPlot from 'uplot';
import { describe, describeValue, gridKeys } from './experiment_values.js';

const HEIGHT = 230;
const SETTING_COLORS = ['#1f77b4', '#ff7f0e', '#2ca02c', '#d62728', '#9467bd', '#8c564b', '#e377c2',
  '#7f7f7f', '#bcbd22', '#17becf'];

export class ExperimentPlots {
  /** @param containers {reach, heatmap, heatmapX, heatmapY, convergence} */
  constructor(containers) {
    this.containers = containers;
    this.charts = [];
    this.shown = null;
    for (const select of [containers.heatmapX, containers.heatmapY]) {
      select.addEventListener('change', () => this.shown && this.heatmap(...this.shown));
    }
  }

  clear() {
    for (const c of this.charts) c.destroy();
    this.charts = [];
    this.shown = null;
    this.containers.reach.replaceChildren();
    this.containers.convergence.replaceChildren();
    this.containers.heatmap.replaceChildren();
  }

  show(experiment, summaries) {
    this.clear();
    if (!summaries.length) {
      note(this.containers.reach, 'no summaries: this stream ran no cells');
      return;
    }
    this.shown = [experiment, summaries];
    this.reach(summaries);
    this.chooseHeatmapAxes(experiment);
    this.heatmap(experiment, summaries);
    this.convergence(summaries);
  }

  reach(summaries) {
    const container = this.containers.reach;
    const xs = summaries.map((s) => s.setting);
    const rates = summaries.map((s) => s.reach_rate);
    const options = {
      width: Math.max(container.clientWidth, 280),
      height: HEIGHT,
      scales: { x: { time: false, range: [Math.min(...xs) - 0.5, Math.max(...xs) + 0.5] }, y: { range: [0, 1] } },
      series: [
        { label: 'setting', value: (u, v) => v == null ? '–' : `#${v}` },
        { label: 'reach rate', stroke: '#2e8b57', width: 0, points: { show: true, size: 8, fill: '#2e8b57' },
          paths: () => null, value: (u, v) => v == null ? '–' : `${(v * 100).toFixed(1)} %` },
      ],
      axes: [{ label: 'setting', values: (u, splits) => splits.map((v) => Number.isInteger(v) ? `#${v}` : '') },
        { label: 'reach rate' }],
      plugins: [whiskers(summaries)],
      legend: { live: true },
    };
    this.charts.push(new uPlot(options, [xs, rates], container));
  }

  /** Offers the grid's keys as the heatmap's axes, the first two varying ones chosen. */
  chooseHeatmapAxes(experiment) {
    const keys = gridKeys(experiment.settings[0] ?? {});
    const varying = keys.filter((k) => new Set(experiment.settings.map((s) => describeValue(s[k]))).size > 1);
    const order = [...varying, ...keys.filter((k) => !varying.includes(k))];
    const { heatmapX: x, heatmapY: y } = this.containers;
    for (const select of [x, y]) select.replaceChildren(...keys.map((k) => option(k)));
    if (order.length >= 2) {
      x.value = order[0];
      y.value = order[1];
    }
  }

  heatmap(experiment, summaries) {
    const { heatmap: container, heatmapX, heatmapY } = this.containers;
    const [xKey, yKey] = [heatmapX.value, heatmapY.value];
    if (!xKey || !yKey || xKey === yKey) {
      note(container, 'the heatmap needs two grid parameters: choose two different ones');
      return;
    }
    const xValues = distinct(experiment.settings.map((s) => describeValue(s[xKey])));
    const yValues = distinct(experiment.settings.map((s) => describeValue(s[yKey])));
    const pooled = new Map();
    for (const s of summaries) {
      const key = `${describeValue(s.values[xKey])}\u0000${describeValue(s.values[yKey])}`;
      const sum = pooled.get(key) ?? { reached: 0, cells: 0 };
      sum.reached += s.reached;
      sum.cells += s.cells;
      pooled.set(key, sum);
    }
    const table = document.createElement('table');
    table.className = 'heatmap';
    const head = document.createElement('tr');
    head.append(cell('th', `${yKey} \\ ${xKey}`), ...xValues.map((v) => cell('th', v)));
    table.append(head);
    for (const yv of yValues) {
      const row = document.createElement('tr');
      row.append(cell('th', yv));
      for (const xv of xValues) {
        const sum = pooled.get(`${xv}\u0000${yv}`);
        const rate = sum && sum.cells ? sum.reached / sum.cells : null;
        const td = cell('td', rate == null ? '–' : `${(rate * 100).toFixed(0)} %`);
        if (rate != null) {
          td.style.background = `hsl(${Math.round(rate * 120)}, 60%, 72%)`;
          td.dataset.rate = String(rate);
          td.title = `${sum.reached} of ${sum.cells} cells reached`;
        }
        row.append(td);
      }
      table.append(row);
    }
    container.replaceChildren(table);
  }

  convergence(summaries) {
    const container = this.containers.convergence;
    const curves = summaries.filter((s) => s.convergence.rows.length);
    if (!curves.length) {
      note(container, 'no convergence curves: no cell of this stream has a path');
      return;
    }
    const data = uPlot.join(curves.map((s) => [s.convergence.rows, s.convergence.median]));
    const options = {
      width: Math.max(container.clientWidth, 280),
      height: HEIGHT,
      scales: { x: { time: false } },
      series: [{ label: 'path row', value: (u, v) => v == null ? '–' : v.toFixed(0) },
        ...curves.map((s, i) => ({
          label: `#${s.setting} ${describe(s.values)}`, stroke: SETTING_COLORS[i % SETTING_COLORS.length], width: 1.5,
          spanGaps: true, value: (u, v) => v == null ? '–' : `${v.toFixed(4)} rad`,
        }))],
      axes: [{ label: 'path row' }, { label: 'median ‖q − q_goal‖ (rad)' }],
      legend: { live: true },
    };
    this.charts.push(new uPlot(options, data, container));
  }
}

/** Vertical whiskers at each setting from the interval's low to its high end. */
function whiskers(summaries) {
  return {
    hooks: {
      draw: [(u) => {
        const { ctx } = u;
        const drawn = [];
        ctx.save();
        ctx.strokeStyle = '#2e8b57';
        ctx.lineWidth = 1.5 * devicePixelRatio;
        for (const s of summaries) {
          if (!s.reach_interval) continue;
          const x = u.valToPos(s.setting, 'x', true);
          const [lo, hi] = s.reach_interval.map((v) => u.valToPos(v, 'y', true));
          const cap = 5 * devicePixelRatio;
          ctx.beginPath();
          ctx.moveTo(x, lo); ctx.lineTo(x, hi);
          ctx.moveTo(x - cap, lo); ctx.lineTo(x + cap, lo);
          ctx.moveTo(x - cap, hi); ctx.lineTo(x + cap, hi);
          ctx.stroke();
          drawn.push([s.setting, ...s.reach_interval]);
        }
        ctx.restore();
        u.root.dataset.intervals = JSON.stringify(drawn);
      }],
    },
  };
}

function distinct(values) {
  return [...new Set(values)];
}

function option(value) {
  const o = document.createElement('option');
  o.value = value;
  o.textContent = value;
  return o;
}

function cell(tag, text) {
  const element = document.createElement(tag);
  element.textContent = text;
  return element;
}

function note(container, text) {
  const p = document.createElement('p');
  p.className = 'plot-note';
  p.textContent = text;
  container.replaceChildren(p);
}
