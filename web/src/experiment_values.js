// How the Experiments view names a setting's grid values: its keys in the contract's
// setting order (not the stream's JSON order), written as `key value` pairs, an object
// value (a gain shape with a scale, a floor) as its JSON.

/** The grid keys of the contract (docs/src/experiments.md), in its setting order. */
export const GRID_KEYS = ['step_size', 'attractive_gain', 'repulsive_gain', 'influence_distance',
  'conic_threshold', 'tolerance', 'max_iterations', 'minimum_progress', 'walk_size',
  'max_random_walks', 'planner', 'link_model', 'link_radius', 'robot', 'floor',
  'max_velocity_scaling_factor', 'max_acceleration_scaling_factor', 'sample_period'];

/** A setting's keys in the contract's order (a key it does not know goes last). */
export function gridKeys(values) {
  const rank = (key) => (GRID_KEYS.includes(key) ? GRID_KEYS.indexOf(key) : GRID_KEYS.length);
  return Object.keys(values).sort((a, b) => rank(a) - rank(b));
}

/** A setting's grid values in words: `step_size 0.01, attractive_gain scalar`. */
export function describe(values) {
  return gridKeys(values).map((k) => `${k} ${describeValue(values[k])}`).join(', ');
}

/** One grid value in words. */
export function describeValue(value) {
  return typeof value === 'object' && value !== null ? JSON.stringify(value) : String(value);
}
