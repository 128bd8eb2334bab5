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
    this.windowS = 60;
    document.getElementById('timeline-window').addEventListener('change', (e) => {
      this.windowS = Number(e.target.value);
      this.render();
    });
  }

  range() {
    const duration = this.app.player.durationMs;
    // The range always holds the playhead: movePlayhead re-renders when it
    // leaves the range, and after a match switch the old video's time can lie
    // beyond the new one's duration (or its duration is not known yet).
    if (this.windowS === 0 || duration === 0) return [0, Math.max(duration, this.app.player.mediaTimeMs, 1000)];
    const w = this.windowS * 1000;
    const start = Math.floor(this.app.player.mediaTimeMs / w) * w;
    return [start, start + w];
  }

  lanes() {
    const names = new Set([this.app.analyst]);
    for (const t of this.app.tags.values()) names.add(t.analyst);
    return [...names].filter(Boolean).sort((a, b) => (a === this.app.analyst ? -1 : b === this.app.analyst ? 1 : a.localeCompare(b)));
  }

  render() {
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
        const d = document.createElement('div');
        const instant = t.end_ms <= t.start_ms;
        d.className = `tag${instant ? ' instant' : ''}${t.id === this.app.selectedId ? ' selected' : ''}`;
        d.dataset.tagId = t.id;
        d.setAttribute('data-testid', 'tag');
        d.style.left = pct(Math.max(t.start_ms, from));
        if (!instant) d.style.width = `${((Math.min(t.end_ms, to) - Math.max(t.start_ms, from)) / span) * 100}%`;
        d.style.background = colourForCode(t.code);
        d.title = `${t.code} ${formatTime(t.start_ms)}${instant ? '' : `–${formatTime(t.end_ms)}`} (${t.analyst})`;
        if (!instant) d.textContent = t.code.split('.').pop();
        d.addEventListener('click', (e) => {
          e.stopPropagation();
          this.app.select(t.id);
          this.app.player.video.pause();
          this.app.player.seekMs(t.start_ms + 0.5);
        });
        lane.appendChild(d);
      }
      lane.addEventListener('click', (e) => {
        const r = lane.getBoundingClientRect();
        this.app.player.seekMs(from + ((e.clientX - r.left) / r.width) * span);
      });
      frag.appendChild(lane);
    }
    this.playhead = document.createElement('div');
    this.playhead.className = 'playhead';
    frag.appendChild(this.playhead);
    this.container.replaceChildren(frag);
    this.movePlayhead();
  }

  movePlayhead() {
    if (!this.playhead || !this.rangeShown) return;
    const [from, to] = this.rangeShown;
    const t = this.app.player.mediaTimeMs;
    if (t < from || t > to) { this.render(); return; }
    const lane = this.container.querySelector('.lane');
    const offset = lane ? lane.offsetLeft : 90;
    const width = lane ? lane.clientWidth : this.container.clientWidth - 90;
    this.playhead.style.left = `${offset + ((t - from) / (to - from)) * width}px`;
  }
}
