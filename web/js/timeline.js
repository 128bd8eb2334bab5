// Timeline: one lane per analyst with their tags on video time; a click on a
// tag selects it and seeks there, a click on a lane seeks. The window pages
// with the playhead so that the view stays steady while the video plays.
import { formatTime } from './player.js';

const PALETTE = ['#5fb3f9', '#f7b267', '#8bd17c', '#f25f5c', '#c792ea', '#ffd166', '#4ecdc4', '#ef8fd0'];

export function colourForCode(code) {
  const root = code.split('.').slice(0, 2).join('.');
  let h = 0;
  for (const ch of root) h = (h * 31 + ch.charCodeAt(0)) >>> 0;
  return PALETTE[h % PALETTE.length];
}

export class Timeline {
  constructor(app, container) {
    this.app = app;
    this.container = container;
    this.windowS = 0;  // 0: fit the whole video (or, without one, all of the match's tags).
    document.getElementById('timeline-window').addEventListener('change', (e) => {
      this.windowS = e.target.value === 'fit' ? 0 : Number(e.target.value);
      this.render();
    });
    // One listener for every tag and lane (a full match has thousands of tags).
    container.addEventListener('click', (e) => {
      const tagEl = e.target.closest('.tag');
      if (tagEl) {
        const t = this.app.tags.get(Number(tagEl.dataset.tagId));
        if (!t) return;
        this.app.select(t.id);
        this.app.player.video.pause();
        this.app.player.seekMs(t.start_ms + 0.5);
        return;
      }
      const lane = e.target.closest('.lane');
      if (!lane || !this.rangeShown) return;
      const [from, to] = this.rangeShown;
      const r = lane.getBoundingClientRect();
      this.app.player.seekMs(from + ((e.clientX - r.left) / r.width) * (to - from));
    });
    this.seekBar = document.getElementById('seek');
    this.seekCanvas = document.createElement('canvas');
    this.seekCanvas.className = 'seek-marks';
    this.seekFill = document.createElement('div');
    this.seekFill.className = 'seek-fill';
    this.seekBar.replaceChildren(this.seekFill, this.seekCanvas);
    this.seekBar.addEventListener('click', (e) => {
      const r = this.seekBar.getBoundingClientRect();
      const ms = ((e.clientX - r.left) / r.width) * this.extentMs();
      const p = this.app.player;
      p.stopReverse();
      p.video.pause();
      p.seekToFrame(this.app.clock.frameAt(Math.max(0, ms)));
    });
  }

  // What "fit" shows: the video, or without one the span of the match's tags.
  extentMs() {
    const duration = this.app.player.durationMs;
    if (duration > 0 && this.app.player.hasSource) return duration;
    let end = 0;
    for (const t of this.app.tags.values()) end = Math.max(end, t.end_ms);
    return Math.max(1000, end * 1.01 + 1000);
  }

  range() {
    // The range always holds the playhead: movePlayhead re-renders when it
    // leaves the range, and after a match switch the old video's time can lie
    // beyond the new one's duration (or its duration is not known yet).
    if (this.windowS === 0) return [0, Math.max(this.extentMs(), this.app.player.mediaTimeMs)];
    const w = this.windowS * 1000;
    const start = Math.floor(this.app.player.mediaTimeMs / w) * w;
    return [start, start + w];
  }

  lanes() {
    const names = new Set([this.app.analyst]);
    for (const t of this.app.tags.values()) names.add(t.analyst);
    return [...names].filter(Boolean).sort((a, b) => (a === this.app.analyst ? -1 : b === this.app.analyst ? 1 : a.localeCompare(b)));
  }

  // Renders once after the current task's changes (a new tag, its
  // selection and a poll in one go cost one render, not three).
  render() {
    if (this.renderQueued) return;
    this.renderQueued = true;
    queueMicrotask(() => { this.renderQueued = false; this.renderNow(); });
  }

  tagElement(t, from, to) {
    const span = to - from;
    const pct = (ms) => `${((ms - from) / span) * 100}%`;
    const d = document.createElement('div');
    const instant = t.end_ms <= t.start_ms;
    d.className = `tag${instant ? ' instant' : ''}${t.id === this.app.selectedId ? ' selected' : ''}`;
    d.dataset.tagId = t.id;
    d.setAttribute('data-testid', 'tag');
    d.style.left = pct(Math.max(t.start_ms, from));
    if (!instant) d.style.width = `${((Math.min(t.end_ms, to) - Math.max(t.start_ms, from)) / span) * 100}%`;
    d.style.background = colourForCode(t.code);
    d.title = `${t.code} ${formatTime(t.start_ms)}${instant ? '' : `–${formatTime(t.end_ms)}`} (${t.analyst})`;
    // A label only where it has room (2 % of the window, about 24 px): see
    // .tag.labelled in app.css.
    if (!instant && (Math.min(t.end_ms, to) - Math.max(t.start_ms, from)) / span >= 0.02) {
      d.textContent = t.code.split('.').pop();
      d.classList.add('labelled');
    }
    return d;
  }

  // One tag added, changed or removed: when the shown range and lanes stay
  // the same only its element changes (a full match re-rendered on every
  // press would cost a few hundred ms per tag).
  updateTag(id) {
    if (this.renderQueued || !this.rangeShown) { this.render(); return; }
    const [from, to] = this.range();
    if (from !== this.rangeShown[0] || to !== this.rangeShown[1]) { this.render(); return; }
    const old = this.container.querySelector(`.tag[data-tag-id="${id}"]`);
    const t = this.app.tags.get(id);
    if (old) old.remove();
    if (t && !(t.end_ms < from || t.start_ms > to)) {
      const lane = [...this.container.querySelectorAll('.lane')].find((l) => l.dataset.analyst === t.analyst);
      if (!lane) { this.render(); return; }
      lane.appendChild(this.tagElement(t, from, to));
    }
    this.renderSeekBar();
  }

  // The selection changed: only the two tags' classes change.
  markSelected() {
    for (const el of this.container.querySelectorAll('.tag.selected')) el.classList.remove('selected');
    const id = this.app.selectedId;
    if (id === null) return;
    const el = this.container.querySelector(`.tag[data-tag-id="${id}"]`);
    if (el) el.classList.add('selected');
  }

  renderNow() {
    const [from, to] = this.range();
    this.rangeShown = [from, to];
    const span = to - from;
    const pct = (ms) => `${((ms - from) / span) * 100}%`;
    const frag = document.createDocumentFragment();
    const axis = document.createElement('div');
    axis.className = 'axis';
    const stepMs = [1000, 5000, 10000, 30000, 60000, 300000, 600000, 1800000].find((s) => span / s <= 8) || 3600000;
    for (let t = Math.ceil(from / stepMs) * stepMs; t <= to; t += stepMs) {
      const s = document.createElement('span');
      s.style.left = pct(t);
      s.textContent = formatTime(t).replace(/\.\d+$/, '');
      axis.appendChild(s);
    }
    frag.appendChild(axis);
    const byAnalyst = new Map();
    for (const t of this.app.tags.values()) {
      if (!byAnalyst.has(t.analyst)) byAnalyst.set(t.analyst, []);
      byAnalyst.get(t.analyst).push(t);
    }
    for (const name of this.lanes()) {
      const lane = document.createElement('div');
      lane.className = `lane${name === this.app.analyst ? ' mine' : ''}`;
      lane.dataset.analyst = name;
      lane.dataset.testid = `lane-${name}`;
      lane.setAttribute('data-testid', `lane-${name}`);
      const label = document.createElement('span');
      label.className = 'lane-name';
      label.textContent = name;
      lane.appendChild(label);
      for (const t of byAnalyst.get(name) || []) {
        if (t.end_ms < from || t.start_ms > to) continue;
        lane.appendChild(this.tagElement(t, from, to));
      }
      frag.appendChild(lane);
    }
    this.playhead = document.createElement('div');
    this.playhead.className = 'playhead';
    frag.appendChild(this.playhead);
    this.container.replaceChildren(frag);
    this.renderSeekBar();
    this.movePlayhead();
  }

  // The scrub bar over the whole video with a mark for every tag of the
  // match (drawn on a canvas: thousands of marks cost a millisecond).
  renderSeekBar() {
    const extent = this.extentMs();
    this.seekExtent = extent;
    const c = this.seekCanvas;
    const w = Math.max(1, Math.round(this.seekBar.clientWidth * (window.devicePixelRatio || 1)));
    const h = Math.max(1, Math.round(this.seekBar.clientHeight * (window.devicePixelRatio || 1)));
    if (c.width !== w) c.width = w;
    if (c.height !== h) c.height = h;
    const ctx = c.getContext('2d');
    ctx.clearRect(0, 0, w, h);
    let n = 0;
    for (const t of this.app.tags.values()) {
      const x = Math.round((t.start_ms / extent) * w);
      const mine = t.analyst === this.app.analyst;
      ctx.fillStyle = colourForCode(t.code);
      ctx.fillRect(x, mine ? 0 : Math.round(h * 0.2), Math.max(1, Math.round(w / 600)), mine ? h : Math.round(h * 0.6));
      n += 1;
    }
    this.seekBar.dataset.marks = String(n);
  }

  movePlayhead() {
    if (!this.playhead || !this.rangeShown) return;
    const [from, to] = this.rangeShown;
    const t = this.app.player.mediaTimeMs;
    // Both move by transform on layers of their own: a step repaints neither
    // the lanes (thousands of tags in a full match's "fit" view) nor the bar.
    if (this.seekFill && this.seekExtent) this.seekFill.style.transform = `scaleX(${Math.min(1, t / this.seekExtent)})`;
    if (t < from || t > to) { this.render(); return; }
    const lane = this.container.querySelector('.lane');
    const offset = lane ? lane.offsetLeft : 90;
    const width = lane ? lane.clientWidth : this.container.clientWidth - 90;
    this.playhead.style.transform = `translateX(${offset + ((t - from) / (to - from)) * width}px)`;
  }
}
