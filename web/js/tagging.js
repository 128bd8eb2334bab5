// Tagging panel: code buttons and hotkeys generated from the match's schema,
// start/stop for duration codes, qualifier pickers and pitch location for the
// selected tag, and the tag editor (edit, delete, history). Every tag is sent
// to the server the moment it is made, so a reload or a server restart loses
// nothing; duration codes are stored at start and completed at stop.
import { api } from './api.js';
import { createPitch } from './pitch.js';
import { formatTime, parseTime } from './player.js';

const TAG_FIELDS = ['code', 'start_ms', 'end_ms', 'qualifiers', 'players', 'team', 'x_m', 'y_m', 'notes',
  'window_start_ms', 'window_end_ms'];

// "outcome: – → fail; notes: '' → 'checked'": what an edit changed.
export function describeChange(before, after) {
  if (!before || !after) return '';
  const show = (v) => (v === null || v === undefined || v === '' ? '–' : Array.isArray(v) ? v.join(', ') || '–' : String(v));
  const out = [];
  const time = (k, v) => (v === null || v === undefined ? '–' : k.endsWith('_ms') ? formatTime(v) : show(v));
  for (const k of TAG_FIELDS) {
    if (k === 'qualifiers') {
      const a = before.qualifiers || {};
      const b = after.qualifiers || {};
      for (const q of [...new Set([...Object.keys(a), ...Object.keys(b)])].sort()) {
        if (a[q] !== b[q]) out.push(`${q}: ${show(a[q])} → ${show(b[q])}`);
      }
    } else if (JSON.stringify(before[k] ?? null) !== JSON.stringify(after[k] ?? null)) {
      out.push(`${k}: ${time(k, before[k])} → ${time(k, after[k])}`);
    }
  }
  return out.join('; ');
}

// "shift+s", "ctrl+1", "5": the normalised hotkey of a key event.
export function hotkeyOf(event) {
  let key = event.key.toLowerCase();
  if (/^Digit\d$/.test(event.code)) key = event.code.slice(5);
  else if (/^Key[A-Z]$/.test(event.code)) key = event.code.slice(3).toLowerCase();
  const mods = [];
  if (event.ctrlKey) mods.push('ctrl');
  if (event.altKey) mods.push('alt');
  if (event.shiftKey && key.length === 1) mods.push('shift');
  return [...mods, key].join('+');
}

export function normaliseHotkey(text) {
  const parts = text.toLowerCase().split('+').map((p) => p.trim()).filter(Boolean);
  const key = parts.pop() || '';
  const order = ['ctrl', 'alt', 'shift'];
  return [...order.filter((m) => parts.includes(m)), key].join('+');
}

export class TaggingPanel {
  constructor(app) {
    this.app = app;
    this.recording = new Map();  // code -> stored tag whose stop is pending.
    this.pendingLocation = null;
    this.hotkeys = new Map();
    this.buttons = new Map();
    this.pitch = createPitch(document.getElementById('mini-pitch'));
    this.pitch.svg.addEventListener('click', (e) => this.onPitchClick(e));
    document.getElementById('edit-save').addEventListener('click', () => this.saveEditor());
    document.getElementById('edit-delete').addEventListener('click', () => this.deleteSelected());
    document.getElementById('edit-history').addEventListener('click', () => this.showHistory());
    document.getElementById('edit-close').addEventListener('click', () => app.select(null));
  }

  setSchema(schema) {
    this.schema = schema;
    this.codes = new Map(schema.codes.map((c) => [c.code, c]));
    this.qualifierDefs = new Map(schema.qualifiers.map((q) => [q.name, q]));
    document.getElementById('qualifiers').dataset.shape = '';  // Menus of the new schema.
    this.hotkeys.clear();
    this.buttons.clear();
    const box = document.getElementById('code-buttons');
    box.replaceChildren();
    const groups = new Map();
    for (const c of schema.codes) {
      const leaf = !c.children || c.children.length === 0;
      if (!leaf && !c.hotkey) continue;
      const parent = c.parent || '';
      if (!groups.has(parent)) groups.set(parent, []);
      groups.get(parent).push(c);
    }
    for (const [parent, codes] of groups) {
      const group = document.createElement('div');
      group.className = 'code-group';
      const label = document.createElement('span');
      label.className = 'group-label';
      label.textContent = parent ? (this.codes.get(parent)?.label || parent) : 'Codes';
      group.appendChild(label);
      for (const c of codes) {
        const b = document.createElement('button');
        b.className = `code-btn ${c.kind}`;
        b.dataset.code = c.code;
        b.title = `${c.code}${c.definition ? ` — ${c.definition}` : ''} (lead ${c.lead_s} s, lag ${c.lag_s} s)`;
        b.append(c.label || c.code);
        if (c.hotkey) {
          const k = document.createElement('kbd');
          k.textContent = c.hotkey;
          b.appendChild(k);
          this.hotkeys.set(normaliseHotkey(c.hotkey), c.code);
        }
        b.addEventListener('click', () => this.press(c.code));
        this.buttons.set(c.code, b);
        group.appendChild(b);
      }
      box.appendChild(group);
    }
    const select = document.getElementById('edit-code');
    select.replaceChildren(...schema.codes.map((c) => new Option(c.code, c.code)));
    this.renderQualifiers();
  }

  // Returns true when the key event was a code hotkey.
  handleKey(event) {
    const code = this.hotkeys.get(hotkeyOf(event));
    if (!code) return false;
    event.preventDefault();
    if (!event.repeat) this.press(code);
    return true;
  }

  async press(code) {
    const def = this.codes.get(code);
    const app = this.app;
    if (!app.match) return;
    if (!app.player.hasSource) {
      app.toast('this match has no video: tags need a video time (touchline tags match set-video)', true);
      return;
    }
    const t = Math.round(app.player.mediaTimeMs * 1000) / 1000;
    const button = this.buttons.get(code);
    if (button) {
      button.classList.add('flash');
      setTimeout(() => button.classList.remove('flash'), 150);
    }
    try {
      if (def && def.kind === 'duration' && this.recording.has(code)) {
        const started = this.recording.get(code);
        this.recording.delete(code);
        const end = Math.max(t, started.start_ms);
        const latest = app.tags.get(started.id) || started;
        const stored = await this.save(started, { end_ms: end, ...this.windowFor(latest, latest.start_ms, end) });
        if (stored) app.select(stored.id);
      } else {
        const tag = {
          analyst: app.analyst, code, start_ms: t, end_ms: t, qualifiers: {}, players: [], team: '', notes: '',
          // Lead/lag applied on press: the clip window is fixed now, with
          // the code's lead/lag as the schema gives them at this moment.
          window_start_ms: Math.max(0, t - 1000 * (def?.lead_s ?? 0)),
          window_end_ms: t + 1000 * (def?.lag_s ?? 0),
        };
        if (this.pendingLocation) {
          tag.x_m = this.pendingLocation.x_m;
          tag.y_m = this.pendingLocation.y_m;
          this.pendingLocation = null;
        }
        const stored = await api.addTag(app.match.id, tag);
        app.upsertTag(stored);
        app.pushUndo({ kind: 'create', tagId: stored.id, revision: stored.revision });
        if (def && def.kind === 'duration') this.recording.set(code, stored);
        app.select(stored.id);
        app.toast(`${code} at ${formatTime(t)}`);
      }
    } catch (e) {
      app.toast(`could not store the tag: ${e.message}`, true);
    }
    this.renderRecording();
  }

  renderRecording() {
    for (const [code, b] of this.buttons) b.classList.toggle('recording', this.recording.has(code));
    const list = [...this.recording.values()].map((t) => `${t.code} since ${formatTime(t.start_ms)}`);
    document.getElementById('recording').textContent = list.length ? `recording: ${list.join(', ')}` : '';
  }

  // The clip window of `tag` moved to new start/end times, keeping the lead
  // and lag stamped when it was made (a tag without a window keeps none).
  windowFor(tag, start, end) {
    if (tag.window_start_ms == null || tag.window_end_ms == null) return {};
    const lead = Math.max(0, tag.start_ms - tag.window_start_ms);
    const lag = Math.max(0, tag.window_end_ms - tag.end_ms);
    return { window_start_ms: Math.max(0, start - lead), window_end_ms: end + lag };
  }

  // Every edit is a merge patch of only the fields it changes (PATCH,
  // RFC 7396), sent with the revision it was made on. Edits go out one at a
  // time. A 409 means someone else changed the tag first: when they touched
  // none of the fields of this edit it is sent again on their version;
  // otherwise theirs stays, the panel shows it, and the analyst is told.
  save(tag, patch, { undoable = true } = {}) {
    const run = async () => {
      const app = this.app;
      let base = app.tags.get(tag.id) || tag;
      for (let attempt = 0; attempt < 3; ++attempt) {
        try {
          const stored = await api.patchTag(tag.id, { ...patch, analyst: app.analyst, revision: base.revision });
          app.upsertTag(stored);
          if (undoable) app.pushUndo({ kind: 'update', tagId: stored.id, revision: stored.revision });
          this.refreshSelected(stored.id);
          return stored;
        } catch (e) {
          if (e.status === 409 && e.body && e.body.tag) {
            const current = e.body.tag;
            app.upsertTag(current);
            const clash = Object.keys(patch).some((k) => (k === 'qualifiers'
              ? Object.keys(patch.qualifiers || {}).some((q) => (base.qualifiers || {})[q] !== (current.qualifiers || {})[q])
              : JSON.stringify(base[k] ?? null) !== JSON.stringify(current[k] ?? null)));
            if (!clash) { base = current; continue; }
            this.refreshSelected(current.id);
            app.toast(`tag #${tag.id} was changed meanwhile (now revision ${current.revision}); check and edit again`, true);
            return null;
          }
          app.toast(`could not save: ${e.message}`, true);
          this.refreshSelected(tag.id);
          return null;
        }
      }
      return null;
    };
    this.saveChain = (this.saveChain || Promise.resolve()).then(run, run);
    return this.saveChain;
  }

  // Re-renders the panels of the selected tag after its stored version changed.
  refreshSelected(id) {
    if (this.app.selectedId !== id) return;
    this.renderQualifiers();
    this.renderEditor({ keepFocused: true });
  }

  onPitchClick(event) {
    const p = this.pitch.toPitch(event);
    if (!p) return;
    p.x_m = Math.round(p.x_m * 10) / 10;
    p.y_m = Math.round(p.y_m * 10) / 10;
    const tag = this.app.selectedTag();
    if (tag) {
      this.shownLocation = { id: tag.id, ...p };  // Shown at once; the stored tag follows.
      this.save(tag, p);
    } else {
      this.pendingLocation = p;
    }
    this.renderLocation();
  }

  renderLocation() {
    const tag = this.app.selectedTag();
    const shown = this.shownLocation && tag && this.shownLocation.id === tag.id ? this.shownLocation : null;
    if (shown && tag.x_m === shown.x_m && tag.y_m === shown.y_m) this.shownLocation = null;
    const loc = shown || (tag && tag.x_m !== null && tag.x_m !== undefined ? tag : (tag ? null : this.pendingLocation));
    this.pitch.clear();
    const text = document.getElementById('location');
    if (loc && loc.x_m !== null && loc.x_m !== undefined) {
      this.pitch.dot(loc.x_m, loc.y_m, { r: 1.2, fill: '#ffd60a', testid: 'location-dot' });
      text.textContent = `location: x ${loc.x_m.toFixed(1)} m, y ${loc.y_m.toFixed(1)} m${tag ? '' : ' (next tag)'}`;
    } else {
      text.textContent = 'location: none (click the pitch)';
    }
  }

  // Qualifier pickers for the selected tag's code (its own and inherited).
  // The same tag with the same qualifiers (its save came back, a poll brought
  // another analyst's edit) updates the controls in place: rebuilding them
  // would take the focus from the control the analyst is on (Tab from one
  // qualifier to the next, then the save's answer) and drop what they are
  // typing. The focused control keeps its value; it saves on change.
  renderQualifiers() {
    const box = document.getElementById('qualifiers');
    const tag = this.app.selectedTag();
    const def = tag && this.schema ? this.codes.get(tag.code) : null;
    const names = !tag || !this.schema ? [] : def ? def.qualifiers : Object.keys(tag.qualifiers || {});
    const shape = tag && this.schema ? JSON.stringify([tag.id, tag.code, names]) : null;
    if (shape !== null && box.dataset.shape === shape) {
      for (const input of box.querySelectorAll('[data-qualifier]')) {
        if (input === document.activeElement) continue;
        const value = (tag.qualifiers || {})[input.dataset.qualifier] || '';
        if (input.value !== value) input.value = value;
      }
      if (box.querySelector('input[list="roster"]')) this.renderRoster();
      this.renderLocation();
      return;
    }
    box.replaceChildren();
    box.dataset.shape = shape ?? '';
    if (!tag || !this.schema) {
      box.textContent = 'Select or make a tag to set its qualifiers.';
      box.className = 'qualifiers hint';
      this.renderLocation();
      return;
    }
    box.className = 'qualifiers';
    for (const name of names) {
      const q = this.qualifierDefs.get(name) || { name, label: name, type: 'text', values: [] };
      const label = document.createElement('label');
      label.textContent = q.label || name;
      let input;
      if (q.type === 'categorical') {
        input = document.createElement('select');
        input.appendChild(new Option('—', ''));
        for (const v of q.values) input.appendChild(new Option(v.value, v.value));
      } else {
        input = document.createElement('input');
        if (q.type === 'player') {
          input.placeholder = 'player label';
          input.setAttribute('list', 'roster');
          this.renderRoster();
          // Labels other analysts added since are offered too.
          input.addEventListener('focus', () => this.renderRoster());
        }
      }
      input.dataset.qualifier = name;
      input.value = (tag.qualifiers || {})[name] || '';
      input.addEventListener('change', () => {
        // One qualifier only: the merge patch keeps every other one.
        const value = input.value.trim();
        const patch = { qualifiers: { [name]: value || null } };
        // The acting player is one of the players involved: naming them here
        // adds them to the tag's players (first), in the same edit.
        const current = this.app.tags.get(tag.id) || tag;
        const players = current.players || [];
        if (q.type === 'player' && value && !players.includes(value)) patch.players = [value, ...players];
        this.save(tag, patch);
      });
      if (input.tagName === 'INPUT') {
        input.addEventListener('keydown', (e) => { if (e.key === 'Enter') { e.preventDefault(); input.blur(); } });
      }
      label.appendChild(input);
      box.appendChild(label);
    }
    if (names.length === 0) box.textContent = `${tag.code} has no qualifiers.`;
    this.renderLocation();
  }

  // Player labels already used in this match (players involved and player
  // qualifiers of every tag), offered as suggestions for the Player qualifier.
  renderRoster() {
    const list = document.getElementById('roster');
    if (!list) return;
    const labels = new Set();
    const playerQualifiers = [...this.qualifierDefs.values()].filter((q) => q.type === 'player').map((q) => q.name);
    for (const t of this.app.tags.values()) {
      for (const p of t.players || []) labels.add(p);
      for (const q of playerQualifiers) if (t.qualifiers && t.qualifiers[q]) labels.add(t.qualifiers[q]);
    }
    const sorted = [...labels].sort((a, b) => a.localeCompare(b, undefined, { numeric: true }));
    list.replaceChildren(...sorted.map((l) => new Option(l, l)));
  }

  renderEditor({ keepFocused = false } = {}) {
    const tag = this.app.selectedTag();
    const editor = document.getElementById('editor');
    editor.hidden = !tag;
    if (!keepFocused) document.getElementById('history').replaceChildren();
    if (!tag) return;
    // A field the analyst is typing in keeps what they typed.
    const set = (id, value) => {
      const el = document.getElementById(id);
      if (!(keepFocused && document.activeElement === el)) el.value = value;
    };
    document.getElementById('editor-id').textContent = `#${tag.id} by ${tag.analyst}`;
    const select = document.getElementById('edit-code');
    if (![...select.options].some((o) => o.value === tag.code)) select.appendChild(new Option(tag.code, tag.code));
    set('edit-code', tag.code);
    set('edit-start', formatTime(tag.start_ms));
    set('edit-end', formatTime(tag.end_ms));
    set('edit-team', tag.team || '');
    set('edit-players', (tag.players || []).join(', '));
    set('edit-notes', tag.notes || '');
  }

  async saveEditor() {
    const tag = this.app.selectedTag();
    if (!tag) return;
    const players = document.getElementById('edit-players').value.split(',').map((p) => p.trim()).filter(Boolean);
    const start = parseTime(document.getElementById('edit-start').value);
    const end = parseTime(document.getElementById('edit-end').value);
    if (start === null || end === null) {
      this.app.toast('start and end are times: mm:ss.mmm (or seconds)', true);
      return;
    }
    // Only what differs from the tag as shown goes out, so a field someone
    // else changed meanwhile is not overwritten by the old value.
    const fields = {
      code: document.getElementById('edit-code').value,
      team: document.getElementById('edit-team').value.trim(),
      players,
      notes: document.getElementById('edit-notes').value,
    };
    const patch = {};
    for (const [k, v] of Object.entries(fields)) {
      if (JSON.stringify(v) !== JSON.stringify(k === 'players' ? (tag.players || []) : (tag[k] ?? ''))) patch[k] = v;
    }
    // The form shows times to the ms: an unchanged field keeps the exact stored time.
    const startMs = formatTime(start) === formatTime(tag.start_ms) ? tag.start_ms : start;
    const endMs = formatTime(end) === formatTime(tag.end_ms) ? tag.end_ms : end;
    if (startMs !== tag.start_ms || endMs !== tag.end_ms) {
      Object.assign(patch, { start_ms: startMs, end_ms: endMs }, this.windowFor(tag, startMs, endMs));
    }
    if (Object.keys(patch).length === 0) { this.app.toast('nothing changed'); return; }
    const stored = await this.save(tag, patch);
    if (stored) this.app.toast(`tag #${stored.id} saved`);
  }

  async deleteSelected() {
    const tag = this.app.selectedTag();
    if (!tag) return;
    try {
      await api.deleteTag(tag.id, this.app.analyst);
      for (const [code, t] of this.recording) if (t.id === tag.id) this.recording.delete(code);
      this.renderRecording();
      this.app.removeTag(tag.id);
      this.app.select(null);
      this.app.pushUndo({ kind: 'delete', tagId: tag.id, analyst: tag.analyst });
      this.app.toast(`tag #${tag.id} ${tag.code} deleted — Ctrl+Z (or Undo) brings it back`);
    } catch (e) {
      this.app.toast(`could not delete: ${e.message}`, true);
    }
  }

  async showHistory() {
    const tag = this.app.selectedTag();
    if (!tag) return;
    const list = document.getElementById('history');
    list.replaceChildren();
    try {
      const { history } = await api.history(tag.id);
      for (const h of history) {
        const li = document.createElement('li');
        const shown = h.after || h.before;
        const change = h.kind === 'update' ? describeChange(h.before, h.after) : '';
        li.textContent = `${h.at.replace('T', ' ').replace(/\.\d+Z$/, 'Z')} ${h.kind} by ${h.editor || 'unknown'}` +
          `${shown ? `: ${shown.code} @ ${formatTime(shown.start_ms)}` : ''}${change ? ` — ${change}` : ''}`;
        list.appendChild(li);
      }
    } catch (e) {
      this.app.toast(`history: ${e.message}`, true);
    }
  }
}
