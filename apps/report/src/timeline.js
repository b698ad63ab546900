// The replay clock shared by the 3D view, the scrub bar and the plots' time cursor.
export class Timeline {
  constructor(t0, t1) {
    this.t0 = t0;
    this.t1 = t1 > t0 ? t1 : t0 + 1e-9;
    this.t = t0;
    this.speed = 1;
    this.playing = false;
    this.listeners = [];
    this.last = null;
    this.frame = this.frame.bind(this);
  }
  on(fn) { this.listeners.push(fn); }
  emit() { for (const fn of this.listeners) fn(this.t, this); }
  set(t) {
    this.t = Math.min(this.t1, Math.max(this.t0, t));
    this.emit();
  }
  play() {
    if (this.playing) return;
    if (this.t >= this.t1) this.t = this.t0;
    this.playing = true;
    this.last = null;
    requestAnimationFrame(this.frame);
    this.emit();
  }
  pause() {
    this.playing = false;
    this.emit();
  }
  toggle() { if (this.playing) this.pause(); else this.play(); }
  frame(now) {
    if (!this.playing) return;
    if (this.last !== null) {
      const dt = Math.min(0.1, (now - this.last) / 1000);
      this.t += dt * this.speed;
      if (this.t >= this.t1) {
        this.t = this.t1;
        this.playing = false;
      }
      this.emit();
    }
    this.last = now;
    if (this.playing) requestAnimationFrame(this.frame);
  }
}

// Index k with t[k] <= x < t[k + 1] (clamped) and the fraction between them.
export function locate(t, x) {
  const n = t.length;
  if (n === 0) return [0, 0];
  if (x <= t[0]) return [0, 0];
  if (x >= t[n - 1]) return [n - 1, 0];
  let lo = 0, hi = n - 1;
  while (hi - lo > 1) {
    const mid = (lo + hi) >> 1;
    if (t[mid] <= x) lo = mid; else hi = mid;
  }
  const span = t[hi] - t[lo];
  return [lo, span > 0 ? (x - t[lo]) / span : 0];
}
