// The result's four plots, drawn with uPlot: joint positions and velocities over time with
// each joint's limits as dashed lines in its colour, and the distance to the goal and the
// clearance along the path rows. A vertical marker follows the playback clock.

import uPlot from 'uplot';

export const JOINT_COLORS = ['#1f77b4', '#ff7f0e', '#2ca02c', '#d62728', '#9467bd', '#8c564b', '#e377c2'];
const HEIGHT = 210;

/**
 * Dashed horizontal lines at fixed values: `[{value, color}]`. The values last drawn are
 * listed in the chart's `data-guides` attribute, so that a reader of the page (its test)
 * can tell which limits are on the canvas.
 */
function guides(lines) {
  return {
    hooks: {
      draw: [(u) => {
        const { ctx, bbox } = u;
        const drawn = [];
        ctx.save();
        ctx.lineWidth = devicePixelRatio;
        ctx.setLineDash([6 * devicePixelRatio, 4 * devicePixelRatio]);
        for (const { value, color } of lines) {
          const y = u.valToPos(value, 'y', true);
          if (y < bbox.top || y > bbox.top + bbox.height) continue;
          ctx.strokeStyle = color;
          ctx.beginPath();
          ctx.moveTo(bbox.left, y);
          ctx.lineTo(bbox.left + bbox.width, y);
          ctx.stroke();
          drawn.push(value);
        }
        ctx.restore();
        u.root.dataset.guides = JSON.stringify(drawn);
      }],
    },
  };
}

/** A y scale that always shows the guide lines as well as the data. */
function rangeIncluding(values) {
  const lo = Math.min(...values);
  const hi = Math.max(...values);
  return (u, min, max) => {
    const a = Math.min(min ?? lo, lo);
    const b = Math.max(max ?? hi, hi);
    const pad = (b - a) * 0.05 || 0.1;
    return [a - pad, b + pad];
  };
}

function jointSeries(unit) {
  return JOINT_COLORS.map((stroke, j) => ({ label: `q${j + 1}`, stroke, width: 1.5, value: (u, v) => v == null ? '–' : `${v.toFixed(3)} ${unit}` }));
}

function chart(container, { xLabel, time, series, data, lines = [] }) {
  const values = lines.map((l) => l.value);
  const options = {
    width: Math.max(container.clientWidth, 280),
    height: HEIGHT,
    scales: { x: { time: false }, y: values.length ? { range: rangeIncluding(values) } : {} },
    series: [{ label: xLabel, value: (u, v) => v == null ? '–' : v.toFixed(time ? 3 : 0) }, ...series],
    axes: [{ label: xLabel }, {}],
    plugins: [guides(lines)],
    legend: { live: true },
  };
  return new uPlot(options, data, container);
}

export class Plots {
  constructor(containers) {
    this.containers = containers;
    this.charts = [];
    this.markers = [];
    window.addEventListener('resize', () => {
      for (const c of this.charts) c.setSize({ width: Math.max(c.root.parentElement.clientWidth, 280), height: HEIGHT });
    });
  }

  clear() {
    for (const c of this.charts) c.destroy();
    for (const el of Object.values(this.containers)) el.replaceChildren();
    this.charts = [];
    this.markers = [];
  }

  /**
   * @param motion  {times, positions, velocities|null, timed}: per-sample columns
   * @param path    {rows, distance, clearance, tolerance}
   * @param limits  from limits.js
   */
  show(motion, path, limits) {
    this.clear();
    const xLabel = motion.timed ? 't (s)' : 't (s, path rows at a fixed pace)';
    const positionLines = limits.lower.flatMap((lower, j) => [
      { value: lower, color: JOINT_COLORS[j] }, { value: limits.upper[j], color: JOINT_COLORS[j] }]);
    this.timeChart(this.containers.positions, {
      xLabel, time: true, series: jointSeries('rad'),
      data: [motion.times, ...columns(motion.positions)], lines: positionLines,
    });
    if (motion.velocities) {
      const velocityLines = limits.velocity.flatMap((v, j) => [
        { value: v, color: JOINT_COLORS[j] }, { value: -v, color: JOINT_COLORS[j] }]);
      this.timeChart(this.containers.velocities, {
        xLabel, time: true, series: jointSeries('rad/s'),
        data: [motion.times, ...columns(motion.velocities)], lines: velocityLines,
      });
    } else {
      note(this.containers.velocities, 'no timed trajectory, so no velocities: ' + motion.reason);
    }
    const rows = path.rows;
    this.charts.push(chart(this.containers.distance, {
      xLabel: 'path row', time: false,
      series: [{ label: '‖q − goal‖', stroke: '#333', width: 1.5, value: (u, v) => v == null ? '–' : `${v.toFixed(4)} rad` }],
      data: [rows, path.distance], lines: [{ value: path.tolerance, color: '#2ca02c' }],
    }));
    if (path.clearance.some((c) => c != null)) {
      this.charts.push(chart(this.containers.clearance, {
        xLabel: 'path row', time: false,
        series: [{ label: 'clearance', stroke: '#d9534f', width: 1.5, value: (u, v) => v == null ? '–' : `${(v * 1000).toFixed(1)} mm` }],
        data: [rows, path.clearance], lines: [{ value: 0, color: '#000' }],
      }));
    } else {
      note(this.containers.clearance, 'the scene has no boxes: no clearance to plot');
    }
  }

  timeChart(container, spec) {
    const c = chart(container, spec);
    const marker = document.createElement('div');
    marker.className = 'plot-marker';
    c.over.appendChild(marker);
    this.charts.push(c);
    this.markers.push({ chart: c, marker });
  }

  /** Moves the time plots' marker to `t` seconds. */
  setTime(t) {
    for (const { chart: c, marker } of this.markers) {
      marker.style.left = `${c.valToPos(t, 'x')}px`;
    }
  }
}

function columns(rows) {
  return rows[0].map((_, j) => rows.map((row) => row[j]));
}

function note(container, text) {
  const p = document.createElement('p');
  p.className = 'plot-note';
  p.textContent = text;
  container.replaceChildren(p);
}
