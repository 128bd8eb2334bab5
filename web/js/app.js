// Touchline web UI: sign-in, match selection, and the wiring between the
// player, tagging panel, timeline, overlays, agreement and query views.
// Other analysts' tags arrive by polling the changes feed every second.
import { api, ApiError, mediaUrl, session, takeTokenFromUrl } from './api.js';
import { FrameClock, Player, formatTime, parseTime } from './player.js';
import { TaggingPanel } from './tagging.js';
import { Timeline } from './timeline.js';
import { Overlay } from './overlay.js';
import { AgreementView } from './agreement.js';
import { QueryView } from './query.js';

const POLL_MS = 1000;
// New matches (`touchline tags match add`) show up in the menu within this.
const MATCH_LIST_MS = 3000;
const UNDO_DEPTH = 50;

// Whether keys typed into `el` are text (so hotkeys must leave them alone).
function isTextField(el) {
  if (!el || !el.tagName) return false;
  if (el.isContentEditable || el.tagName === 'TEXTAREA') return true;
  if (el.tagName !== 'INPUT') return false;
  return !['checkbox', 'radio', 'button', 'submit', 'reset', 'range', 'color', 'file'].includes(el.type);
}

function fieldName(el) {
  const label = el.closest('label');
  return (el.dataset.qualifier || (label && label.firstChild && label.firstChild.textContent) || el.id || el.tagName).trim();
}

class App {
  constructor() {
    this.analyst = '';
    this.match = null;
    this.tags = new Map();
    this.revision = 0;
    this.selectedId = null;
    this.undoStack = [];
    this.view = 'tag';
    this.clock = new FrameClock();
    this.player = new Player(document.getElementById('video'), this.clock);
    this.tagging = new TaggingPanel(this);
    this.timeline = new Timeline(this, document.getElementById('timeline'));
    this.overlay = new Overlay(this);
    this.agreement = new AgreementView(this);
    this.query = new QueryView(this);
    this.player.onFrame((ms) => this.onFrame(ms));
    this.bindControls();
  }

  bindControls() {
    const p = this.player;
    document.getElementById('play').addEventListener('click', () => p.togglePlay());
    document.getElementById('frame-back').addEventListener('click', () => p.step(-1));
    document.getElementById('frame-forward').addEventListener('click', () => p.step(1));
    document.getElementById('speed').addEventListener('change', (e) => { p.video.playbackRate = Number(e.target.value); });
    p.video.addEventListener('play', () => { document.getElementById('play').innerHTML = '&#10074;&#10074;'; });
    p.video.addEventListener('pause', () => { document.getElementById('play').innerHTML = '&#9654;'; });
    p.video.addEventListener('loadedmetadata', () => {
      const stage = document.getElementById('stage');
      if (p.video.videoWidth) stage.style.aspectRatio = `${p.video.videoWidth} / ${p.video.videoHeight}`;
      this.overlay.resize();
      this.timeline.render();
    });
    document.addEventListener('keydown', (e) => this.onKey(e));
    // A menu gives the keys back as soon as a value is chosen.
    document.addEventListener('change', (e) => {
      if (e.target && e.target.tagName === 'SELECT') e.target.blur();
    }, true);
    document.addEventListener('focusin', () => this.renderKeyStatus());
    document.addEventListener('focusout', () => setTimeout(() => this.renderKeyStatus(), 0));
    document.getElementById('edit-undo').addEventListener('click', () => this.undo());
    document.getElementById('goto').addEventListener('keydown', (e) => {
      if (e.key === 'Enter') { e.preventDefault(); this.goTo(e.target.value); e.target.blur(); }
    });
    for (const tab of document.querySelectorAll('.tab')) {
      tab.addEventListener('click', () => this.showView(tab.dataset.view));
    }
    document.getElementById('match-select').addEventListener('change', (e) => this.openMatch(Number(e.target.value)));
    document.getElementById('sign-out').addEventListener('click', () => { session.clear(); window.location.reload(); });
    document.getElementById('sign-in-form').addEventListener('submit', (e) => { e.preventDefault(); this.signIn(); });
  }

  // The keyboard model: player keys (Space, arrows, J/K/L, ...) act in every
  // view, code hotkeys, Delete and undo in the Tag view only; nothing acts
  // while the analyst types in a text field (Escape leaves it). A focused
  // menu (qualifier, speed, window) does not swallow them: its own keys are
  // stopped, and it gives up the focus once a value is chosen.
  onKey(e) {
    const t = e.target;
    if (document.getElementById('sign-in').open) return;
    if (isTextField(t)) {
      if (e.key === 'Escape') { t.blur(); this.renderKeyStatus(); }
      return;
    }
    const key = e.key.length === 1 ? e.key.toLowerCase() : e.key;
    const p = this.player;
    const act = (fn) => { e.preventDefault(); fn(); };
    if (key === ' ') return act(() => p.togglePlay());
    if (key === 'ArrowLeft' || key === 'ArrowRight') {
      const sign = key === 'ArrowLeft' ? -1 : 1;
      if (e.ctrlKey || e.metaKey) return act(() => p.seekBy(sign * 5000));
      if (e.shiftKey) return act(() => p.seekBy(sign * 1000));
      return act(() => p.step(sign));
    }
    if (key === ',' || key === '.') return act(() => p.step(key === ',' ? -1 : 1));
    if (!e.ctrlKey && !e.altKey && !e.metaKey && (key === 'j' || key === 'k' || key === 'l')) return act(() => p.shuttle(key));
    if (key === 'Escape') { if (t && t.blur && t !== document.body) t.blur(); this.select(null); return; }
    if (this.view !== 'tag') {
      if (t && t.tagName === 'SELECT' && key.length === 1) e.preventDefault();
      return;
    }
    if ((e.ctrlKey || e.metaKey) && key === 'z') return act(() => this.undo());
    if ((key === 'Delete' || key === 'Backspace') && this.selectedId !== null) {
      return act(() => this.tagging.deleteSelected());
    }
    if (this.tagging.handleKey(e)) return;
    // Type-ahead in a focused menu would change its value behind the analyst's back.
    if (t && t.tagName === 'SELECT' && key.length === 1) e.preventDefault();
  }

  renderKeyStatus() {
    const el = document.getElementById('key-status');
    const a = document.activeElement;
    const codes = this.view === 'tag' ? 'player and codes' : 'player (codes in the Tag view)';
    let text = `keys: ${codes}`;
    if (isTextField(a)) text = `keys: typing in ${fieldName(a)} (Esc to leave)`;
    else if (a && a.tagName === 'SELECT') text = `keys: ${codes} (menu ${fieldName(a)}: ↑/↓ choose a value)`;
    el.textContent = text;
    el.classList.toggle('typing', isTextField(a));
  }

  // "mm:ss.mmm", "ss.s" or "f120" / "#120" (a frame number).
  goTo(text) {
    const value = String(text).trim();
    const frame = value.match(/^(?:f|#)\s*(\d+)$/i);
    if (frame) { this.player.stopReverse(); this.player.video.pause(); this.player.seekToFrame(Number(frame[1])); return; }
    const ms = parseTime(value);
    if (ms === null) { this.toast(`go to: '${value}' is not a time (mm:ss.mmm) or a frame (f120)`, true); return; }
    this.player.stopReverse();
    this.player.video.pause();
    this.player.seekToFrame(this.clock.frameAt(ms));
  }

  pushUndo(action) {
    this.undoStack.push(action);
    if (this.undoStack.length > UNDO_DEPTH) this.undoStack.shift();
    document.getElementById('edit-undo').disabled = false;
  }

  // Undoes this page's last create, edit or delete, using the store's
  // history for what the tag was before. Another analyst's later edit of the
  // same tag is not overwritten (the undo is sent with the tag's revision).
  async undo() {
    const action = this.undoStack.pop();
    document.getElementById('edit-undo').disabled = this.undoStack.length === 0;
    if (!action) { this.toast('nothing to undo'); return; }
    try {
      if (action.kind === 'create') {
        await api.deleteTag(action.tagId, this.analyst);
        this.removeTag(action.tagId);
        if (this.selectedId === action.tagId) this.select(null);
        this.toast(`undone: tag #${action.tagId} removed`);
        return;
      }
      const { history } = await api.history(action.tagId);
      if (action.kind === 'delete') {
        const edit = [...history].reverse().find((h) => h.kind === 'delete');
        const b = edit.before;
        const restored = await api.addTag(this.match.id, {
          analyst: action.analyst, code: b.code, start_ms: b.start_ms, end_ms: b.end_ms, qualifiers: b.qualifiers,
          players: b.players, team: b.team, x_m: b.x_m, y_m: b.y_m, notes: b.notes,
          window_start_ms: b.window_start_ms, window_end_ms: b.window_end_ms,
        });
        this.upsertTag(restored);
        this.select(restored.id);
        this.toast(`undone: tag ${b.code} @ ${formatTime(b.start_ms)} restored (#${restored.id})`);
        return;
      }
      const edit = history.find((h) => h.revision === action.revision);
      const current = this.tags.get(action.tagId);
      if (!edit || !current) { this.toast('cannot undo: the tag is gone', true); return; }
      const b = edit.before;
      const patch = {};
      for (const k of ['code', 'start_ms', 'end_ms', 'players', 'team', 'x_m', 'y_m', 'notes', 'window_start_ms', 'window_end_ms']) {
        if (JSON.stringify(b[k] ?? null) !== JSON.stringify(edit.after[k] ?? null)) patch[k] = b[k] ?? null;
      }
      const qa = edit.after.qualifiers || {};
      const qb = b.qualifiers || {};
      const q = {};
      for (const name of new Set([...Object.keys(qa), ...Object.keys(qb)])) if (qa[name] !== qb[name]) q[name] = qb[name] ?? null;
      if (Object.keys(q).length) patch.qualifiers = q;
      const stored = await this.tagging.save(current, patch, { undoable: false });
      if (stored) this.toast(`undone: edit of tag #${stored.id}`);
    } catch (e) {
      this.toast(`could not undo: ${e.message}`, true);
    }
  }

  showView(name) {
    this.view = name;
    this.renderKeyStatus();
    for (const tab of document.querySelectorAll('.tab')) tab.classList.toggle('active', tab.dataset.view === name);
    for (const v of document.querySelectorAll('.view')) v.hidden = v.dataset.view !== name;
    if (name === 'agreement') this.agreement.renderRaters();
  }

  onFrame(ms) {
    document.getElementById('frame-number').textContent = String(this.player.frame);
    document.getElementById('video-time').textContent = formatTime(ms);
    this.overlay.draw(ms);
    this.timeline.movePlayhead();
  }

  toast(text, bad = false) {
    const el = document.getElementById('toast');
    el.textContent = text;
    el.className = `toast show${bad ? ' bad' : ''}`;
    clearTimeout(this.toastTimer);
    this.toastTimer = setTimeout(() => { el.className = 'toast'; }, 2500);
  }

  async start() {
    takeTokenFromUrl();
    const name = document.getElementById('sign-in-name');
    const token = document.getElementById('sign-in-token');
    token.value = session.token;
    name.value = session.analyst;
    if (session.token && session.analyst) {
      try {
        await this.enter(session.analyst);
        return;
      } catch (e) {
        document.getElementById('sign-in-error').textContent = e.message;
      }
    }
    document.getElementById('sign-in').showModal();
  }

  async signIn() {
    const name = document.getElementById('sign-in-name').value.trim();
    const token = document.getElementById('sign-in-token').value.trim();
    const error = document.getElementById('sign-in-error');
    if (!name || !token) { error.textContent = 'Name and token are both needed.'; return; }
    session.token = token;
    try {
      await this.enter(name);
      document.getElementById('sign-in').close();
    } catch (e) {
      error.textContent = e instanceof ApiError && e.status === 401 ? 'The server refused this token.' : e.message;
    }
  }

  async enter(name) {
    const analyst = await api.signIn(name);
    this.analyst = analyst.name;
    session.analyst = analyst.name;
    document.getElementById('who').textContent = `signed in as ${analyst.name}`;
    const { matches } = await api.matches();
    const select = document.getElementById('match-select');
    this.setMatchOptions(matches);
    if (matches.length === 0) { this.toast('No matches yet: add one with `touchline tags` or POST /api/matches'); return; }
    const wanted = Number(new URL(window.location.href).searchParams.get('match'));
    const first = matches.find((m) => m.id === wanted) || matches[0];
    select.value = first.id;
    await this.openMatch(first.id);
    if (!this.polling) this.poll();
  }

  setMatchOptions(matches) {
    const select = document.getElementById('match-select');
    const current = select.value;
    const same = select.options.length === matches.length &&
      matches.every((m, i) => select.options[i].value === String(m.id) && select.options[i].text === m.name);
    if (same) return;
    select.replaceChildren(...matches.map((m) => new Option(m.name, m.id)));
    if (current) select.value = current;
  }

  async openMatch(id) {
    delete document.body.dataset.matchReady;
    const { matches } = await api.matches();
    this.setMatchOptions(matches);
    this.match = matches.find((m) => m.id === id) || null;
    if (!this.match) return;
    const url = new URL(window.location.href);
    url.searchParams.set('match', id);
    window.history.replaceState(null, '', url.pathname + url.search);
    const [schema, tagList, analysis] = await Promise.all([api.schema(id), api.tags(id), api.analysis(id)]);
    this.schema = schema;
    this.tagging.setSchema(schema);
    this.tags = new Map(tagList.tags.map((t) => [t.id, t]));
    this.revision = tagList.revision;
    this.clock.frameTimesMs = null;
    this.clock.source = 'none';
    this.clock.fps = null;
    if (analysis.frame_times_ms.length > 1) this.clock.setFrameTimes(analysis.frame_times_ms);
    if (analysis.fps) this.clock.setFps(analysis.fps, analysis.fps_source);
    document.getElementById('fps-info').textContent = this.clock.fps
      ? `(${this.clock.fps.toFixed(3)} fps, ${this.clock.source})` : '(fps measured while playing)';
    this.overlay.setAnalysis(id, analysis);
    const noVideo = document.getElementById('no-video');
    noVideo.hidden = Boolean(this.match.video_url);
    let map = null;
    if (this.match.video_url && this.match.proxy_url && this.match.proxy_index_url) {
      try {
        const res = await fetch(mediaUrl(this.match.proxy_index_url));
        if (!res.ok) throw new Error(`HTTP ${res.status}`);
        const index = await res.json();
        map = { proxy: index.proxy_pts_ms, source: index.source_pts_ms };
        // The original's exact PTS of every frame, unless tracks.csv gave them already.
        if (!this.clock.frameTimesMs) this.clock.setFrameTimes(index.source_pts_ms);
      } catch (e) {
        this.toast(`seek proxy not used: ${e.message}`, true);
      }
    }
    if (this.match.id !== id) return;  // Another match was chosen meanwhile.
    this.player.setSource(this.match.video_url ? mediaUrl(map ? this.match.proxy_url : this.match.video_url) : null, map);
    document.getElementById('fps-info').textContent = `${this.clock.fps ? `(${this.clock.fps.toFixed(3)} fps, ${this.clock.source})` : '(fps measured while playing)'}${map ? ' · seek proxy' : ''}`;
    this.undoStack = [];
    document.getElementById('edit-undo').disabled = true;
    this.tagging.recording.clear();
    this.tagging.renderRecording();
    this.select(null);
    this.timeline.renderNow();
    this.agreement.renderRaters();
    // Tests and scripts wait on this: the match's tags, schema and timeline are on screen.
    document.body.dataset.matchReady = String(id);
  }

  async poll() {
    this.polling = true;
    if (this.match) {
      try {
        const matchId = this.match.id;
        const changes = await api.changes(matchId, this.revision);
        if (this.match && this.match.id === matchId) this.applyChanges(changes);
      } catch (e) {
        if (e instanceof ApiError && e.status === 401) { session.clear(); window.location.reload(); return; }
      }
    }
    if (Date.now() - (this.matchesCheckedAt || 0) >= MATCH_LIST_MS) {
      this.matchesCheckedAt = Date.now();
      try { this.setMatchOptions((await api.matches()).matches); } catch { /* next time */ }
    }
    setTimeout(() => this.poll(), POLL_MS);
  }

  applyChanges(changes) {
    let dirty = false;
    for (const t of changes.changed) {
      const old = this.tags.get(t.id);
      if (!old || old.revision !== t.revision) { this.tags.set(t.id, t); dirty = true; }
    }
    for (const id of changes.deleted) {
      if (this.tags.delete(id)) dirty = true;
      if (this.selectedId === id) this.select(null);
    }
    this.revision = Math.max(this.revision, changes.revision);
    if (dirty) {
      this.timeline.render();
      this.agreement.renderRaters();
      if (this.selectedId !== null) { this.tagging.renderEditor({ keepFocused: true }); this.tagging.renderQualifiers(); }
    }
  }

  upsertTag(tag) {
    this.tags.set(tag.id, tag);
    this.timeline.updateTag(tag.id);
  }

  removeTag(id) {
    this.tags.delete(id);
    this.timeline.updateTag(id);
  }

  selectedTag() { return this.selectedId === null ? null : this.tags.get(this.selectedId) || null; }

  select(id) {
    this.selectedId = id;
    this.tagging.renderEditor();
    this.tagging.renderQualifiers();
    this.timeline.markSelected();
  }
}

const app = new App();
window.touchline = app;  // For the browser tests and the console.
app.start();
