// The plan form: a built-in map (a course map or a lab example), course map text (pasted or
// uploaded) or boxes as JSON; start and goal from a course pair, typed, or set with the joint
// sliders (bounded by the chosen robot profile's limits); the robot, floor and planner
// options; and one button per lab example that picks its pair and plans it. It builds the
// POST /v1/plan body and reports the obstacles and the pose to draw.
// Values go to the service as typed: the service validates, and its problem is shown.

import { getMap } from './api.js';
import { boxObstacle, boxesFromCourseText, objectObstacle, obstaclesFromJson } from './map_preview.js';
import { JointSliders } from './sliders.js';

const APF_PARAMS = [
  ['step_size', 'step size α (rad)'],
  ['attractive_gain', 'attractive gain ζ (1 or 10 values)'],
  ['repulsive_gain', 'repulsive gain η (1 or 10 values)'],
  ['influence_distance', 'influence distance ρ0 (m)'],
  ['conic_threshold', 'conic threshold d (m)'],
  ['tolerance', 'tolerance (rad)'],
  ['max_iterations', 'max iterations'],
  ['minimum_progress', 'minimum progress ε (rad)'],
  ['walk_size', 'random walk size (rad)'],
  ['max_random_walks', 'max random walks'],
];
const GAINS = new Set(['attractive_gain', 'repulsive_gain']);
const OPTIONS = ['link_radius', 'seed', 'timeout_ms', 'sample_period',
  'max_velocity_scaling_factor', 'max_acceleration_scaling_factor'];

/**
 * The sample period the page asks for when none is typed. A plan answers its trajectory as
 * waypoints and segment profiles by default; the page has no evaluator of its own, so it has
 * the service evaluate the motion (with the same core code the final check and panda-stream
 * use) into samples it can animate.
 */
export const ANIMATION_SAMPLE_PERIOD = 0.01;

/** A form value the page itself refuses (the request is not sent). */
export class FormError extends Error {}

export class PlanForm {
  /**
   * @param {HTMLFormElement} form
   * @param {{maps: object[], pairs: object[], profiles: string[], limitsOf: (profile: string) => object}} catalogue
   * @param {{onObstacles: (obstacles: object[]) => void, onPose: (q: number[]) => void,
   *          onSubmit: () => void}} events
   */
  constructor(form, { maps, pairs, profiles, limitsOf }, events) {
    this.form = form;
    this.events = events;
    this.pairs = pairs;
    this.field = (id) => form.querySelector(`#${id}`);
    this.mapDescriptions = new Map(maps.map((m) => [m.name, m.description]));

    const mapName = this.field('map-name');
    const course = maps.filter((m) => m.kind === 'course');
    const lab = maps.filter((m) => m.kind !== 'course');
    mapName.replaceChildren(group('course maps', course), group('lab examples', lab));
    const labMaps = new Set(lab.map((m) => m.name));
    this.field('lab-examples').append(...pairs.filter((p) => labMaps.has(p.map)).map((p) => {
      const button = document.createElement('button');
      button.type = 'button';
      button.className = 'secondary';
      button.disabled = true;
      button.dataset.pair = p.name;
      button.textContent = p.map;
      button.title = `plan ${p.name}: ${this.mapDescriptions.get(p.map)}`;
      button.addEventListener('click', async () => {
        await this.choosePair(p.name);
        this.events.onSubmit();
      });
      return button;
    }));
    this.limitsOf = limitsOf;
    this.field('robot').replaceChildren(...profiles.map((name, i) => option(name, i === 0 ? `${name} (default)` : name)));
    const pair = this.field('course-pair');
    pair.append(...pairs.map((p) => option(p.name, `${p.name} — ${p.map}`)));

    const params = this.field('apf-params');
    params.replaceChildren(...APF_PARAMS.map(([name, text]) => {
      const label = document.createElement('label');
      const input = document.createElement('input');
      input.id = `param-${name}`;
      input.type = GAINS.has(name) ? 'text' : 'number';
      input.step = 'any';
      label.append(`${text} `, input);
      return label;
    }));

    this.sliders = new JointSliders(this.field('sliders'), limitsOf(profiles[0]), (q) => {
      this.field(this.sliderTarget()).value = formatJoints(q);
      this.events.onPose(q);
    });

    form.addEventListener('change', (event) => this.changed(event.target));
    form.addEventListener('input', (event) => this.typed(event.target));
    form.addEventListener('submit', (event) => {
      event.preventDefault();
      this.events.onSubmit();
    });
    this.field('map-file').addEventListener('change', () => this.readUpload());
  }

  /** Chooses a course pair: its map, start and goal. */
  async choosePair(name) {
    const pair = this.pairs.find((p) => p.name === name);
    if (!pair) return;
    this.field('course-pair').value = name;
    this.form.querySelector('input[name="map-source"][value="builtin"]').checked = true;
    this.field('map-name').value = pair.map;
    this.field('start').value = formatJoints(pair.start);
    this.field('goal').value = formatJoints(pair.goal);
    this.showMapSource();
    await this.previewMap();
    this.syncSliders();
  }

  mapSource() {
    return this.form.querySelector('input[name="map-source"]:checked').value;
  }

  sliderTarget() {
    return this.form.querySelector('input[name="slider-target"]:checked').value;
  }

  changed(target) {
    if (target.name === 'map-source') {
      this.showMapSource();
      this.previewMap();
    } else if (target.id === 'map-name') {
      this.previewMap();
    } else if (target.id === 'course-pair') {
      this.choosePair(target.value);
    } else if (target.name === 'slider-target') {
      this.syncSliders();
    } else if (target.id === 'robot') {
      this.sliders.setLimits(this.limitsOf(target.value));
      this.syncSliders();
    }
  }

  typed(target) {
    if (target.id === 'map-text' || target.id === 'map-boxes') this.previewMap();
    if (target.id === this.sliderTarget()) this.syncSliders();
  }

  showMapSource() {
    const source = this.mapSource();
    for (const div of this.form.querySelectorAll('[data-map-source]')) {
      div.hidden = div.dataset.mapSource !== source;
    }
  }

  async readUpload() {
    const file = this.field('map-file').files[0];
    if (!file) return;
    this.field('map-text').value = await file.text();
    this.previewMap();
  }

  /** Draws the obstacles of the chosen map: a course map's boxes, a lab example's objects. */
  async previewMap() {
    const source = this.mapSource();
    if (source === 'builtin') {
      const name = this.field('map-name').value;
      this.field('map-description').textContent = this.mapDescriptions.get(name) || '';
      const map = await getMap(name);
      const obstacles = map.boxes ? map.boxes.map(boxObstacle) : map.objects.map(objectObstacle).filter(Boolean);
      if (this.mapSource() === 'builtin' && this.field('map-name').value === name) this.events.onObstacles(obstacles);
    } else if (source === 'text') {
      this.events.onObstacles(boxesFromCourseText(this.field('map-text').value).map(boxObstacle));
    } else {
      this.events.onObstacles(obstaclesFromJson(this.field('map-boxes').value));
    }
  }

  /** Puts the sliders (and the arm) at the configuration they edit, when it parses. */
  syncSliders() {
    const q = parseJoints(this.field(this.sliderTarget()).value);
    if (q.length === 7 && q.every(Number.isFinite)) {
      this.sliders.set(q);
      this.events.onPose(q);
    }
  }

  /** The POST /v1/plan body, or a FormError for what the page cannot send at all. */
  request() {
    const body = {
      map: this.mapSpec(),
      start: parseJoints(this.field('start').value),
      goal: parseJoints(this.field('goal').value),
    };
    for (const name of ['robot', 'planner', 'link_model']) {
      const value = this.field(name).value;
      if (value) body[name] = value;
    }
    for (const name of OPTIONS) {
      const value = this.field(name).value;
      if (value !== '') body[name] = Number(value);
    }
    if (body.sample_period === undefined) body.sample_period = ANIMATION_SAMPLE_PERIOD;
    const floor = this.field('floor_height').value;
    if (floor !== '') body.floor = { height: Number(floor) };
    const params = {};
    for (const [name] of APF_PARAMS) {
      const value = this.field(`param-${name}`).value.trim();
      if (value === '') continue;
      params[name] = GAINS.has(name) && /[\s,]/.test(value) ? parseJoints(value) : Number(value);
    }
    if (Object.keys(params).length) body.params = params;
    return body;
  }

  /**
   * Shows a plan request in the form (an experiment cell's): its map, start and goal (at
   * full precision, so planning the form again sends the same numbers) and its options and
   * parameters; fields it does not give are cleared to their defaults.
   */
  load(request) {
    const { map } = request;
    const source = typeof map === 'string' ? 'builtin' : typeof map.text === 'string' ? 'text' : 'boxes';
    this.form.querySelector(`input[name="map-source"][value="${source}"]`).checked = true;
    if (source === 'builtin') this.field('map-name').value = map;
    else if (source === 'text') this.field('map-text').value = map.text;
    else this.field('map-boxes').value = JSON.stringify(Object.keys(map).length === 1 && map.boxes ? map.boxes : map);
    this.field('course-pair').value = '';
    this.field('start').value = request.start.join(', ');
    this.field('goal').value = request.goal.join(', ');
    for (const name of ['robot', 'planner', 'link_model']) this.field(name).value = request[name] ?? '';
    if (!request.robot) this.field('robot').selectedIndex = 0;
    for (const name of OPTIONS) this.field(name).value = request[name] ?? '';
    this.field('floor_height').value = request.floor?.height ?? '';
    for (const [name] of APF_PARAMS) {
      const value = request.params?.[name];
      this.field(`param-${name}`).value = Array.isArray(value) ? value.join(', ') : value ?? '';
    }
    this.sliders.setLimits(this.limitsOf(this.field('robot').value));
    this.showMapSource();
    this.previewMap();
    this.syncSliders();
  }

  mapSpec() {
    const source = this.mapSource();
    if (source === 'builtin') return this.field('map-name').value;
    if (source === 'text') return { text: this.field('map-text').value };
    const text = this.field('map-boxes').value;
    let value;
    try {
      value = JSON.parse(text);
    } catch (error) {
      throw new FormError(`map: not JSON (${error.message})`);
    }
    // A bare array is the boxes; an object is sent as it is (boxes, objects or
    // collision_objects), for the service to check.
    return Array.isArray(value) ? { boxes: value } : value;
  }
}

/**
 * Joint values as typed: numbers separated by commas or spaces (brackets allowed). A word
 * that is not a number is kept as text, so the service's answer names it.
 */
export function parseJoints(text) {
  return text.split(/[\s,[\]]+/).filter(Boolean).map((word) => {
    const value = Number(word);
    return Number.isNaN(value) ? word : value;
  });
}

export function formatJoints(q) {
  return q.map((v) => String(Math.round(v * 1e5) / 1e5)).join(', ');
}

/** An option group of maps, each labelled with its obstacle count. */
function group(label, maps) {
  const element = document.createElement('optgroup');
  element.label = label;
  const noun = (m) => (m.kind === 'course' ? 'boxes' : 'objects');
  element.append(...maps.map((m) => option(m.name, `${m.name} (${m.object_count} ${noun(m)})`)));
  return element;
}

function option(value, text) {
  const o = document.createElement('option');
  o.value = value;
  o.textContent = text;
  return o;
}
