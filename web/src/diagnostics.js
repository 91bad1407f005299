// The plan's outcome in words and its diagnostics as a table, straight from the response.

/**
 * Fills the status line: the status as a chip and the service's sentence for it, e.g.
 * "stopped: local minimum after 2 random walks", then why there is no trajectory, if so.
 */
export function showStatus(element, plan) {
  element.className = `status ${plan.status}`;
  element.replaceChildren(
    span('status-chip', plan.status.replaceAll('_', ' ')),
    document.createTextNode(' '),
    span('status-message', plan.message),
  );
  if (plan.trajectory_error) {
    element.append(document.createElement('br'), span('hint', plan.trajectory_error));
  }
}

/** Fills the diagnostics table body with one row per fact. */
export function showDiagnostics(tbody, plan) {
  const d = plan.diagnostics;
  const rows = [
    ['status', plan.status],
    ['robot', plan.robot],
    ['planner', d.planner],
    ['stages', d.stages.map((s) => `${s.stage}: ${s.status}, ${s.iterations} iterations, ${ms(s.time_ms)}`).join('; ')],
    ['iterations', d.iterations],
    ['random walks', d.random_walks],
    ['final error ‖q − goal‖', `${d.final_error.toFixed(4)} rad`],
    ['minimum clearance', clearance(d.min_clearance)],
    ['contact', d.contact ? clearance(d.contact) : 'none'],
    ['path length', `${d.path_length.toFixed(3)} rad`],
    ['path rows', `${plan.path_rows.returned} of ${plan.path_rows.total}${plan.path_rows.thinned ? ' (thinned)' : ''}`],
    ['planning time', ms(d.planning_time_ms)],
    ['seed', d.seed],
    ['link model', `${d.link_model}, radius + ${d.link_radius} m`],
    ['floor', d.floor == null ? 'none' : `${d.floor} m`],
  ];
  if (d.final_check) {
    const f = d.final_check;
    const closest = [f.min_clearance, f.min_self_clearance, f.min_floor_clearance].filter(Boolean)
      .map((c) => `${clearance(c)} at ${c.t.toFixed(3)} s`).join('; ');
    rows.push(['final check', `${f.passed ? 'passed' : 'failed'}: ${f.samples} samples in ${ms(f.time_ms)}${closest ? `; closest ${closest}` : ''}`]);
  }
  if (plan.trajectory) {
    const t = plan.trajectory;
    const samples = t.samples ? `, ${t.samples.length} samples every ${t.sample_period} s` : ', no samples';
    rows.push(['trajectory', `${t.duration.toFixed(3)} s, ${t.waypoints.length} waypoints, ${t.segments.length} segments${samples}`]);
    rows.push(['peak velocity (rad/s)', t.peak_velocity.map((v) => v.toFixed(2)).join(', ')]);
  }
  for (const [name, value] of Object.entries(d.params)) {
    rows.push([`param ${name}`, Array.isArray(value) ? value.join(', ') : value]);
  }
  tbody.replaceChildren(...rows.map(([name, value]) => {
    const tr = document.createElement('tr');
    const th = document.createElement('th');
    th.scope = 'row';
    th.textContent = name;
    const td = document.createElement('td');
    td.textContent = String(value);
    tr.append(th, td);
    return tr;
  }));
}

/** A clearance report: to a box, between two links (`self`) or to the floor. */
function clearance(c) {
  if (!c) return 'no boxes';
  const at = c.path_index == null ? '' : ` at path row ${c.path_index}`;
  const what = {
    self: `links ${c.link} and ${c.other_link}`,
    floor: `link ${c.link} above the floor at ${c.floor_height} m`,
  }[c.kind] ?? `link ${c.link}, ${c.id == null ? `box ${c.box}` : `object "${c.id}" (box ${c.box})`}`;
  return `${(c.distance * 1000).toFixed(1)} mm, ${what}${at}`;
}

function ms(value) {
  return `${value.toFixed(2)} ms`;
}

function span(className, text) {
  const s = document.createElement('span');
  s.className = className;
  s.textContent = text;
  return s;
}
