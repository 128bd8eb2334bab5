// Video player with frame-accurate stepping. The frame clock comes from the
// analyze outputs when they exist (the presentation timestamp of every frame,
// so variable frame rates step correctly), else from a frame rate (the
// match's fps hint, the analysis, or measured from presented frames).
// requestVideoFrameCallback reports the exact media time of the frame on
// screen; tags are stamped with that time, not with a rounded currentTime.

export class FrameClock {
  constructor() {
    this.fps = null;
    this.source = 'none';
    this.frameTimesMs = null;  // Sorted PTS of each frame, when known.
  }

  setFrameTimes(timesMs) { this.frameTimesMs = timesMs && timesMs.length > 1 ? timesMs : null; }
  setFps(fps, source) { if (fps > 0) { this.fps = fps; this.source = source; } }
  get frameMs() { return 1000 / (this.fps || 25); }

  // Index of the frame shown at media time tMs.
  frameAt(tMs) {
    const times = this.frameTimesMs;
    if (times) {
      // Last frame whose PTS is <= t (half a millisecond of slack for float rounding).
      let lo = 0;
      let hi = times.length - 1;
      if (tMs < times[0]) return 0;
      while (lo < hi) {
        const mid = (lo + hi + 1) >> 1;
        if (times[mid] <= tMs + 0.5) lo = mid; else hi = mid - 1;
      }
      return lo;
    }
    return Math.floor(tMs / this.frameMs + 1e-6);
  }

  // PTS of frame n (ms).
  timeOf(n) {
    const times = this.frameTimesMs;
    if (times) {
      if (n <= 0) return times[0];
      if (n < times.length) return times[n];
      return times[times.length - 1] + (n - times.length + 1) * this.frameMs;
    }
    return Math.max(0, n) * this.frameMs;
  }

  // Where to put currentTime to show frame n: a quarter frame after its PTS,
  // safely inside the frame whatever the container's rounding.
  seekTimeOf(n) {
    const next = this.timeOf(n + 1);
    const t = this.timeOf(n);
    return (t + Math.max(0.5, (next - t) / 4)) / 1000;
  }
}

// Parses what an analyst types for a time: "mm:ss.mmm", "h:mm:ss", "ss.s"
// (seconds). Returns ms, or null when it is not a time.
export function parseTime(text) {
  const t = String(text).trim();
  if (!/^\d+(:\d{1,2}){0,2}(\.\d+)?$/.test(t)) return null;
  const parts = t.split(':');
  let seconds = 0;
  for (const p of parts) seconds = seconds * 60 + Number(p);
  return Number.isFinite(seconds) ? Math.round(seconds * 1e6) / 1e3 : null;
}

export function formatTime(ms) {
  const sign = ms < 0 ? '-' : '';
  const total = Math.abs(ms);
  const m = Math.floor(total / 60000);
  const s = Math.floor((total % 60000) / 1000);
  const rest = Math.round(total % 1000);
  const pad = (v, w) => String(v).padStart(w, '0');
  return `${sign}${pad(m, 2)}:${pad(s, 2)}.${pad(rest === 1000 ? 999 : rest, 3)}`;
}

export class Player {
  constructor(video, clock) {
    this.video = video;
    this.clock = clock;
    this.mediaTimeMs = 0;  // PTS of the frame on screen.
    this.listeners = new Set();
    this.measured = [];
    this.clipEndMs = null;
    this.onClipEnd = null;
    this.targetFrame = null;  // Frame a step is heading to until it is on screen.
    // Without a video (a match with tags but no file) the player keeps a
    // virtual time so the timeline can still be browsed and tags edited.
    this.hasSource = false;
    // With a seek proxy (`tags match add --proxy`): the PTS of every frame in
    // the proxy and in the original, so proxy frame i shows as, and stamps
    // tags with, the original's time of frame i.
    this.map = null;
    this.reversing = false;  // J shuttle: stepping backwards on a timer.
    this.reverseRate = 1;
    // A clip window that runs past the end of the video ends with the video.
    video.addEventListener('ended', () => this.finishClip());
    this.hasFrameCallback = 'requestVideoFrameCallback' in HTMLVideoElement.prototype;
    if (this.hasFrameCallback) {
      const tick = (now, meta) => {
        this.measure(meta);
        this.setMediaTime(meta.mediaTime * 1000);
        video.requestVideoFrameCallback(tick);
      };
      video.requestVideoFrameCallback(tick);
    }
    video.addEventListener('play', () => { this.targetFrame = null; });
    // Fallbacks (and paused seeks on browsers without frame callbacks).
    video.addEventListener('seeked', () => {
      if (!this.hasFrameCallback) { this.setMediaTime(video.currentTime * 1000); return; }
      // A paused seek whose frame callback has not come two frames after the
      // seek completed (the callback belongs to the compositor, which may
      // skip it) still shows its frame: the seek's own position says which.
      // A later callback reports the presented frame's exact time.
      const target = this.targetFrame;
      if (target === null) return;
      requestAnimationFrame(() => requestAnimationFrame(() => {
        if (this.targetFrame === target && video.paused && !video.seeking) this.setMediaTime(video.currentTime * 1000);
      }));
    });
    video.addEventListener('timeupdate', () => { if (!this.hasFrameCallback) this.setMediaTime(video.currentTime * 1000); });
  }

  // Measures the frame rate from presented frames when nothing better is known.
  measure(meta) {
    if (this.clock.source !== 'none' && this.clock.source !== 'measured') return;
    if (meta.presentedFrames === undefined) return;
    this.measured.push([meta.presentedFrames, meta.mediaTime]);
    if (this.measured.length > 30) this.measured.shift();
    if (this.measured.length >= 10) {
      const [f0, t0] = this.measured[0];
      const [f1, t1] = this.measured[this.measured.length - 1];
      if (f1 > f0 && t1 > t0) this.clock.setFps((f1 - f0) / (t1 - t0), 'measured');
    }
  }

  // Index of the last entry of the sorted `times` at or before t (+0.5 ms).
  static indexAt(times, t) {
    let lo = 0;
    let hi = times.length - 1;
    if (t < times[0]) return 0;
    while (lo < hi) {
      const mid = (lo + hi + 1) >> 1;
      if (times[mid] <= t + 0.5) lo = mid; else hi = mid - 1;
    }
    return lo;
  }

  setMediaTime(rawMs) {
    const ms = this.map && this.hasSource ? this.map.source[Player.indexAt(this.map.proxy, rawMs)] : rawMs;
    this.mediaTimeMs = ms;
    if (this.targetFrame !== null && this.clock.frameAt(ms) === this.targetFrame) this.targetFrame = null;
    if (this.clipEndMs !== null && ms >= this.clipEndMs - 1) this.finishClip();
    for (const fn of this.listeners) fn(ms);
  }

  finishClip() {
    if (this.clipEndMs === null) return;
    const done = this.onClipEnd;
    this.clipEndMs = null;
    this.onClipEnd = null;
    if (done) done();
  }

  onFrame(fn) { this.listeners.add(fn); }
  get frame() { return this.clock.frameAt(this.mediaTimeMs); }
  get durationMs() { return Number.isFinite(this.video.duration) ? this.video.duration * 1000 : 0; }

  setSource(url, map = null) {
    this.map = url && map && map.proxy.length === map.source.length && map.proxy.length > 1 ? map : null;
    this.stopReverse();
    this.clipEndMs = null;
    this.onClipEnd = null;
    this.targetFrame = null;
    this.measured = [];
    this.hasSource = Boolean(url);
    if (url) {
      this.video.src = url;
    } else {
      // removeAttribute alone keeps the old media loaded (and playable):
      // load() with no source empties the element.
      this.video.pause();
      this.video.removeAttribute('src');
      this.video.load();
      this.setMediaTime(0);
    }
  }

  togglePlay() {
    this.stopReverse();
    if (!this.hasSource) return;
    if (this.video.paused) this.video.play(); else this.video.pause();
  }

  seekToFrame(n) {
    const last = this.durationMs > 0 ? this.clock.frameAt(this.durationMs - 1) : Infinity;
    const target = Math.max(0, Math.min(n, last));
    if (!this.hasSource) { this.setMediaTime(this.clock.timeOf(target)); return; }
    this.targetFrame = target;
    this.video.currentTime = this.map ? this.proxySeekTimeOf(target) : this.clock.seekTimeOf(target);
  }

  // currentTime for frame n of the proxy: a quarter frame after its PTS.
  proxySeekTimeOf(n) {
    const p = this.map.proxy;
    const i = Math.max(0, Math.min(n, p.length - 1));
    const next = i + 1 < p.length ? p[i + 1] : p[i] + 40;
    return (p[i] + Math.max(0.5, (next - p[i]) / 4)) / 1000;
  }

  // Moves by deltaMs of video time (paused), landing on a frame; repeats add
  // up like frame steps do.
  seekBy(deltaMs) {
    this.stopReverse();
    this.video.pause();
    const base = this.targetFrame !== null ? this.clock.timeOf(this.targetFrame) : this.mediaTimeMs;
    this.seekToFrame(this.clock.frameAt(Math.max(0, base + deltaMs)));
  }

  // J/K/L shuttle (as in editing tools): L plays forward, faster on each
  // press (1x, 2x, 4x); K stops; J runs backwards, faster on each press.
  // Chromium cannot play backwards, so J seeks back on a timer.
  shuttle(key) {
    if (!this.hasSource) return;
    if (key === 'k') { this.stopReverse(); this.video.pause(); return; }
    if (key === 'l') {
      const wasReversing = this.reversing;
      this.stopReverse();
      if (this.video.paused || wasReversing) this.video.playbackRate = 1;
      else this.video.playbackRate = Math.min(4, this.video.playbackRate * 2);
      this.video.play();
      return;
    }
    if (key === 'j') {
      this.video.pause();
      this.reverseRate = this.reversing ? Math.min(4, this.reverseRate * 2) : 1;
      if (this.reversing) return;
      this.reversing = true;
      const tickMs = 120;
      const tick = () => {
        if (!this.reversing) return;
        const next = this.mediaTimeMs - tickMs * this.reverseRate;
        if (next <= 0) { this.stopReverse(); this.seekMs(0); return; }
        this.seekMs(next);
        this.reverseTimer = setTimeout(tick, tickMs);
      };
      tick();
    }
  }

  stopReverse() {
    this.reversing = false;
    clearTimeout(this.reverseTimer);
  }

  // Steps from the frame a seek in flight is heading to (until that frame is
  // presented), so that quick key repeats add up instead of all stepping from
  // the same shown frame.
  step(delta) {
    this.stopReverse();
    this.video.pause();
    const base = this.targetFrame !== null ? this.targetFrame : this.frame;
    this.seekToFrame(base + delta);
  }

  seekMs(ms) {
    this.targetFrame = null;
    if (!this.hasSource) { this.setMediaTime(Math.max(0, ms)); return; }
    if (this.map) {
      // The original's time -> its frame -> that frame in the proxy.
      this.video.currentTime = this.proxySeekTimeOf(Player.indexAt(this.map.source, Math.max(0, ms)));
      return;
    }
    this.video.currentTime = Math.max(0, ms) / 1000;
  }

  // Plays [startMs, endMs] and calls done() at the end. The window is
  // clamped to the video, so a clip whose lag runs past the last frame ends
  // there (and one that starts after the end is done at once).
  playClip(startMs, endMs, done) {
    this.stopReverse();
    const duration = this.durationMs;
    if (!this.hasSource || (duration > 0 && startMs >= duration)) { if (done) setTimeout(done, 0); return; }
    this.clipEndMs = duration > 0 ? Math.min(endMs, duration) : endMs;
    this.onClipEnd = () => { this.video.pause(); if (done) done(); };
    // Play once the seek has landed, so the clip's first frame is shown
    // instead of whatever was decoding when play() was called.
    this.video.pause();
    this.video.addEventListener('seeked', () => this.video.play(), { once: true });
    this.seekMs(startMs);
  }

  stopClip() { this.clipEndMs = null; this.onClipEnd = null; this.video.pause(); }
}
