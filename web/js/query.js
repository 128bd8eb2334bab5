// Query view: the tag query language (doc/formats.md, "Tag queries") in a
// box; hits as a list and as a playlist that plays each clip with its code's
// lead/lag; export of the hits as CSV or Sportscode XML.
import { api } from './api.js';
import { formatTime } from './player.js';

export class QueryView {
  constructor(app) {
    this.app = app;
    this.hits = [];
    this.playing = -1;
    document.getElementById('query-run').addEventListener('click', () => this.run());
    document.getElementById('query-play').addEventListener('click', () => this.playFrom(0));
    document.getElementById('query-stop').addEventListener('click', () => this.stop());
    document.getElementById('export-csv').addEventListener('click', () => this.exportAs('csv'));
    document.getElementById('export-xml').addEventListener('click', () => this.exportAs('sportscode'));
    document.getElementById('query-text').addEventListener('keydown', (e) => {
      if (e.key === 'Enter' && (e.ctrlKey || e.metaKey)) { e.preventDefault(); this.run(); }
    });
  }

  get where() { return document.getElementById('query-text').value.trim(); }

  async run() {
    const error = document.getElementById('query-error');
    error.textContent = '';
    this.stop();
    if (!this.app.match) return;
    document.getElementById('query-status').textContent = 'running…';
    try {
      const result = await api.query(this.app.match.id, this.where);
      this.hits = result.hits;
      this.render();
    } catch (e) {
      this.hits = [];
      this.render();
      error.textContent = e.message;
    }
  }

  render() {
    const list = document.getElementById('query-results');
    list.replaceChildren();
    this.hits.forEach((h, i) => {
      const li = document.createElement('li');
      li.dataset.index = i;
      li.setAttribute('data-testid', 'query-hit');
      li.classList.toggle('playing', i === this.playing);
      // The window as it plays: clamped to the video.
      const duration = this.app.player.durationMs;
      const end = duration > 0 ? Math.min(h.clip_end_ms, duration) : h.clip_end_ms;
      li.textContent = `${h.tag.code} · ${h.tag.analyst} · ${formatTime(h.tag.start_ms)}` +
        ` (clip ${formatTime(h.clip_start_ms)}–${formatTime(end)})`;
      li.addEventListener('click', () => this.playFrom(i, true));
      list.appendChild(li);
    });
    document.getElementById('query-status').textContent =
      this.playing >= 0 ? `playing clip ${this.playing + 1} of ${this.hits.length}`
        : `${this.hits.length} ${this.hits.length === 1 ? 'hit' : 'hits'}`;
    document.getElementById('query-play').disabled = this.hits.length === 0;
    document.getElementById('query-stop').disabled = this.playing < 0;
  }

  // Plays clip i, then the next ones (unless only this one was asked for).
  playFrom(i, single = false) {
    if (i >= this.hits.length) { this.stop(); return; }
    this.playing = i;
    this.render();
    const h = this.hits[i];
    this.app.select(h.tag.id);
    this.app.player.playClip(h.clip_start_ms, h.clip_end_ms, () => {
      if (single) this.stop(); else this.playFrom(i + 1);
    });
  }

  stop() {
    if (this.playing >= 0) this.app.player.stopClip();
    this.playing = -1;
    this.render();
  }

  async exportAs(format) {
    const error = document.getElementById('query-error');
    error.textContent = '';
    try {
      const res = await api.exportFile(this.app.match.id, format, this.where);
      const blob = await res.blob();
      const disposition = res.headers.get('Content-Disposition') || '';
      const name = (disposition.match(/filename="([^"]+)"/) || [])[1] || `tags.${format === 'csv' ? 'csv' : 'xml'}`;
      const a = document.createElement('a');
      a.href = URL.createObjectURL(blob);
      a.download = name;
      document.body.appendChild(a);
      a.click();
      a.remove();
      setTimeout(() => URL.revokeObjectURL(a.href), 10000);
      this.app.toast(`exported ${name}`);
    } catch (e) {
      error.textContent = e.message;
    }
  }
}
