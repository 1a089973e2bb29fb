// Play, pause, speed and scrub over a run's animation frames; calls onTime(t) on every change.
export class Player {
  constructor(container, t, onTime) {
    this.t = t;
    this.onTime = onTime;
    this.k = 0;
    this.speed = 1;
    this.playing = false;
    container.innerHTML = `
      <button class="play" type="button">Play</button>
      <label>speed <select class="speed">
        ${[0.05, 0.1, 0.25, 0.5, 1, 2, 5].map((s) => `<option value="${s}"${s === 1 ? " selected" : ""}>${s}×</option>`).join("")}
      </select></label>
      <input class="scrub" type="range" min="0" max="${t.length - 1}" value="0" step="1" aria-label="time">
      <span class="time"></span>`;
    this.button = container.querySelector(".play");
    this.scrub = container.querySelector(".scrub");
    this.label = container.querySelector(".time");
    this.button.addEventListener("click", () => (this.playing ? this.pause() : this.play()));
    container.querySelector(".speed").addEventListener("change", (e) => { this.speed = +e.target.value; });
    this.scrub.addEventListener("input", () => { this.pause(); this.seek(+this.scrub.value); });
  }

  setTimes(t) {
    this.t = t;
    this.scrub.max = t.length - 1;
    this.seek(Math.min(this.k, t.length - 1));
  }

  // Frame k (index into t).
  seek(k) {
    this.k = k;
    this.scrub.value = k;
    this.tNow = this.t[k];
    this.label.textContent = `t = ${this.t[k].toFixed(3)} s`;
    this.onTime(k, this.t[k]);
  }

  // The frame at (or just before) time t.
  seekTime(t) {
    let lo = 0, hi = this.t.length - 1;
    while (lo < hi) { const m = (lo + hi + 1) >> 1; if (this.t[m] <= t) lo = m; else hi = m - 1; }
    this.seek(lo);
  }

  play() {
    if (this.playing) return;
    if (this.k >= this.t.length - 1) this.seek(0);
    this.playing = true;
    this.button.textContent = "Pause";
    let last = performance.now();
    let tSim = this.t[this.k];
    const step = (now) => {
      if (!this.playing) return;
      tSim += (now - last) / 1000 * this.speed;
      last = now;
      if (tSim >= this.t[this.t.length - 1]) { this.seek(this.t.length - 1); this.pause(); return; }
      this.seekTime(tSim);
      requestAnimationFrame(step);
    };
    requestAnimationFrame(step);
  }

  pause() {
    this.playing = false;
    this.button.textContent = "Play";
  }
}
