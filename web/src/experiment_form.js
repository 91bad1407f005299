// The Experiments view's form: course pairs and random pairs as problems, a grid of
// parameters (each a list of values), the seeds, a per-plan deadline and a fixed planner.
// It writes the experiment document (docs/src/experiments.md) into the document box, where
// it can be edited or replaced by a pasted document; the box is what Run sends.
//
// # Behaviour
// Values go as typed: a grid value that reads as a number is sent as one, any other word
// (a gain shape, a planner name) as text, so the service's refusal names the field. The
// form rewrites the box on every change of the form; editing the box leaves the form alone.

import { GRID_KEYS } from './experiment_values.js';

/** The study the form starts with: the report's α against the three gain shapes. */
const FIRST_GRID = [['step_size', '0.01, 0.03'], ['attractive_gain', 'scalar, increasing, gaussian']];

export class ExperimentForm {
  /**
   * @param {HTMLElement} root  the Experiments section
   * @param {{pairs: object[], maps: object[]}} catalogue
   */
  constructor(root, { pairs, maps }) {
    this.field = (id) => root.querySelector(`#${id}`);
    this.field('exp-pairs').replaceChildren(...pairs.map((p) => option(p.name, `${p.name} — ${p.map}`)));
    this.field('exp-random-map').replaceChildren(...maps.map((m) => option(m.name, m.name)));
    for (const [key, values] of FIRST_GRID) this.addGridRow(key, values);
    this.field('exp-add-parameter').addEventListener('click', () => {
      const used = new Set(this.gridRows().map((row) => row.key.value));
      this.addGridRow(GRID_KEYS.find((key) => !used.has(key)) ?? GRID_KEYS[0], '');
      this.writeDocument();
    });
    this.field('exp-builder').addEventListener('input', () => this.writeDocument());
    this.field('exp-builder').addEventListener('change', () => this.writeDocument());
  }

  /** Picks the course pairs the experiment plans. */
  choosePairs(names) {
    for (const o of this.field('exp-pairs').options) o.selected = names.includes(o.value);
    this.writeDocument();
  }

  addGridRow(key, values) {
    const row = document.createElement('div');
    row.className = 'grid-row';
    const select = document.createElement('select');
    select.className = 'grid-key';
    select.setAttribute('aria-label', 'parameter');
    select.replaceChildren(...GRID_KEYS.map((k) => option(k, k)));
    select.value = key;
    const input = document.createElement('input');
    input.type = 'text';
    input.className = 'grid-values';
    input.spellcheck = false;
    input.setAttribute('aria-label', 'values');
    input.value = values;
    const remove = document.createElement('button');
    remove.type = 'button';
    remove.className = 'remove';
    remove.textContent = '×';
    remove.title = 'remove this parameter';
    remove.addEventListener('click', () => {
      row.remove();
      this.writeDocument();
    });
    row.append(select, input, remove);
    this.field('exp-grid').append(row);
  }

  gridRows() {
    return [...this.field('exp-grid').querySelectorAll('.grid-row')].map((row) => ({
      key: row.querySelector('.grid-key'), values: row.querySelector('.grid-values'),
    }));
  }

  /** The experiment document the form says. */
  document() {
    const problems = [...this.field('exp-pairs').selectedOptions].map((o) => ({ course_pair: o.value }));
    const randomPairs = this.field('exp-random-pairs').value;
    if (randomPairs !== '') {
      problems.push({ random_pairs: Number(randomPairs), map: this.field('exp-random-map').value });
    }
    const grid = {};
    for (const { key, values } of this.gridRows()) grid[key.value] = parseValues(values.value);
    const body = { problems, grid };
    const seeds = this.field('exp-seeds').value;
    if (seeds !== '') body.seeds = Number(seeds);
    const timeout = this.field('exp-timeout').value;
    if (timeout !== '') body.timeout_ms = Number(timeout);
    const planner = this.field('exp-planner').value;
    if (planner && !('planner' in grid)) body.planner = planner;
    return body;
  }

  writeDocument() {
    this.field('exp-document').value = JSON.stringify(this.document(), null, 2);
  }

  /** The text Run sends. */
  documentText() {
    return this.field('exp-document').value;
  }
}

/** A list typed as words separated by commas or spaces: numbers where they read as one. */
export function parseValues(text) {
  return text.split(/[\s,[\]]+/).filter(Boolean).map((word) => {
    const value = Number(word);
    return Number.isNaN(value) ? word : value;
  });
}

function option(value, text) {
  const o = document.createElement('option');
  o.value = value;
  o.textContent = text;
  return o;
}
