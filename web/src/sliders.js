// Seven joint sliders bounded by the robot's joint limits; moving one reports the whole
// configuration, so the arm can follow live.

export class JointSliders {
  /**
   * @param {HTMLElement} container
   * @param {{lower: number[], upper: number[]}} limits
   * @param {(q: number[]) => void} onInput
   */
  constructor(container, limits, onInput) {
    this.inputs = limits.lower.map((lower, j) => {
      const label = document.createElement('label');
      label.className = 'slider';
      const name = document.createElement('span');
      name.textContent = `q${j + 1}`;
      const input = document.createElement('input');
      input.type = 'range';
      input.min = String(lower);
      input.max = String(limits.upper[j]);
      input.step = 'any';
      input.id = `slider-q${j + 1}`;
      input.setAttribute('aria-label', `joint ${j + 1} (rad)`);
      const value = document.createElement('output');
      input.addEventListener('input', () => {
        value.textContent = Number(input.value).toFixed(3);
        onInput(this.values());
      });
      label.append(name, input, value);
      container.append(label);
      return { input, value };
    });
  }

  /** Bounds the sliders by other limits (another robot profile's). */
  setLimits(limits) {
    this.inputs.forEach(({ input }, j) => {
      input.min = String(limits.lower[j]);
      input.max = String(limits.upper[j]);
    });
  }

  values() {
    return this.inputs.map(({ input }) => Number(input.value));
  }

  /** Shows `q` on the sliders (a value outside the limits shows at the nearest end). */
  set(q) {
    this.inputs.forEach(({ input, value }, j) => {
      input.value = String(q[j]);
      value.textContent = Number(q[j]).toFixed(3);
    });
  }
}
