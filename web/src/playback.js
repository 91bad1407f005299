// Plays a timed motion in real time: play, pause and scrub over samples {t, position}.
// Between samples the joints are interpolated linearly (samples are 1–10 ms apart, far
// finer than a frame). The clock is the browser's; nothing here knows about three.js.

export class Playback {
  /**
   * @param {{t: number, position: number[]}[]} samples  times ascending from 0
   * @param {(q: number[], t: number) => void} onFrame  called with each shown configuration
   * @param {(playing: boolean) => void} onStateChange
   */
  constructor(samples, onFrame, onStateChange) {
    this.samples = samples;
    this.duration = samples[samples.length - 1].t;
    this.onFrame = onFrame;
    this.onStateChange = onStateChange;
    this.time = 0;
    this.playing = false;
    this.frame = null;
  }

  play() {
    if (this.playing) return;
    if (this.time >= this.duration) this.time = 0;
    this.playing = true;
    const startedAt = performance.now() - this.time * 1000;
    const step = (now) => {
      if (!this.playing) return;
      this.show(Math.min((now - startedAt) / 1000, this.duration));
      if (this.time >= this.duration) this.pause();
      else this.frame = requestAnimationFrame(step);
    };
    this.frame = requestAnimationFrame(step);
    this.onStateChange(true);
  }

  pause() {
    if (!this.playing) return;
    this.playing = false;
    cancelAnimationFrame(this.frame);
    this.onStateChange(false);
  }

  /** Shows the motion at time `t` (seconds, clamped to the motion). */
  seek(t) {
    const wasPlaying = this.playing;
    this.pause();
    this.show(Math.max(0, Math.min(t, this.duration)));
    if (wasPlaying) this.play();
  }

  show(t) {
    this.time = t;
    this.onFrame(configurationAt(this.samples, t), t);
  }
}

/** The configuration at time `t`, interpolated between the two samples around it. */
export function configurationAt(samples, t) {
  let lo = 0;
  let hi = samples.length - 1;
  if (t <= samples[lo].t) return samples[lo].position;
  if (t >= samples[hi].t) return samples[hi].position;
  while (hi - lo > 1) {
    const mid = (lo + hi) >> 1;
    if (samples[mid].t <= t) lo = mid; else hi = mid;
  }
  const a = samples[lo];
  const b = samples[hi];
  const s = (t - a.t) / (b.t - a.t);
  return a.position.map((qa, j) => qa + s * (b.position[j] - qa));
}
