// Agreement view: pick two or more analysts and a time tolerance; the server
// matches their tags in time (the same function as `touchline tags
// agreement`) and returns kappa/alpha per hierarchy level and per code, the
// start-time spread sigma_t and the disagreements; clicking one seeks there.
import { api } from './api.js';
import { formatTime } from './player.js';

const fmt = (v, digits = 3) => (v === null || v === undefined || Number.isNaN(v) ? '–' : Number(v).toFixed(digits));

export class AgreementView {
  constructor(app) {
    this.app = app;
    this.chosen = new Set();
    document.getElementById('agreement-run').addEventListener('click', () => this.run());
  }

  renderRaters() {
    const box = document.getElementById('agreement-raters');
    const names = [...new Set([...this.app.tags.values()].map((t) => t.analyst))].sort();
    if (this.chosen.size === 0) for (const n of names) this.chosen.add(n);
    box.replaceChildren();
    if (names.length === 0) { box.textContent = 'No tags in this match yet.'; return; }
    for (const n of names) {
      const label = document.createElement('label');
      const cb = document.createElement('input');
      cb.type = 'checkbox';
      cb.value = n;
      cb.checked = this.chosen.has(n);
      cb.addEventListener('change', () => { if (cb.checked) this.chosen.add(n); else this.chosen.delete(n); });
      label.append(cb, ` ${n}`);
      box.appendChild(label);
    }
  }

  async run() {
    const error = document.getElementById('agreement-error');
    const out = document.getElementById('agreement-result');
    error.textContent = '';
    const raters = [...this.chosen].filter((n) => [...this.app.tags.values()].some((t) => t.analyst === n));
    if (raters.length < 2) { error.textContent = 'Pick at least two analysts.'; return; }
    try {
      const report = await api.agreement(this.app.match.id, {
        raters: raters.join(','),
        tolerance_s: document.getElementById('agreement-tolerance').value,
        level: document.getElementById('agreement-level').value || 0,
      });
      this.render(report, out);
    } catch (e) {
      out.replaceChildren();
      error.textContent = e.message;
    }
  }

  table(head, rows, testid) {
    const t = document.createElement('table');
    t.className = 'agreement';
    t.setAttribute('data-testid', testid);
    const tr = t.createTHead().insertRow();
    for (const h of head) { const th = document.createElement('th'); th.textContent = h; tr.appendChild(th); }
    const body = t.createTBody();
    for (const r of rows) {
      const row = body.insertRow();
      for (const [key, v] of r) {
        const td = row.insertCell();
        td.textContent = v;
        if (key) td.dataset.key = key;
      }
    }
    return t;
  }

  render(report, out) {
    out.replaceChildren();
    const kpi = document.createElement('div');
    kpi.className = 'kpi';
    const met = report.sigma_t_meets_target;
    for (const [label, value, key] of [
      ['events', String(report.events), 'events'],
      ['tagged by all', String(report.events_all_raters), 'events_all_raters'],
      [`σt (s), target < ${report.sigma_t_target_s}${met === null ? '' : met ? ': met' : ': NOT met'}`, fmt(report.sigma_t_s), 'sigma_t_s'],
    ]) {
      const d = document.createElement('div');
      const b = document.createElement('b');
      b.textContent = value;
      b.setAttribute('data-testid', `agreement-${key}`);
      d.append(b, label);
      kpi.appendChild(d);
    }
    out.appendChild(kpi);
    const ci = (k) => (k && k.ci95 ? `[${fmt(k.ci95[0])}, ${fmt(k.ci95[1])}]` : '–');
    // Kappa is undefined when every event got the same code from everyone
    // (expected agreement 1: no variation to agree beyond chance on); the
    // figure would read 0 "slight" although the analysts agree completely.
    const noVariation = (k) => k && k.observed === 1 && (k.expected === 1 || k.expected === null);
    out.appendChild(this.table(['level', 'method', 'kappa', '95% CI', 'alpha', 'label'],
      report.levels.map((l) => (noVariation(l.kappa)
        ? [[null, l.level === 0 ? 'full' : String(l.level)], [null, l.method], [`level-${l.level}-kappa`, 'n/a'], [null, '–'],
          [`level-${l.level}-alpha`, fmt(l.alpha && l.alpha.value)],
          [null, `all ${l.kappa.n} events agree (one code only: kappa undefined)`]]
        : [[null, l.level === 0 ? 'full' : String(l.level)], [null, l.method],
          [`level-${l.level}-kappa`, fmt(l.kappa && l.kappa.value)], [null, ci(l.kappa)],
          [`level-${l.level}-alpha`, fmt(l.alpha && l.alpha.value)], [null, l.label || '']])), 'agreement-levels'));
    const levelName = report.code_level === 0 ? 'full codes' : `level ${report.code_level}`;
    const caption = document.createElement('div');
    caption.className = 'hint';
    // Only codes the analysts do not fully agree on are "worst".
    const kappaOf = new Map(report.codes.map((c) => [c.code, c.kappa]));
    const worst = report.worst_codes.filter((c) => !(kappaOf.get(c) >= 1));
    caption.append(`per code (${levelName}), one against the rest; worst: `);
    const w = document.createElement('span');
    w.setAttribute('data-testid', 'agreement-worst');
    w.textContent = worst.join(', ') || 'none (every code agrees)';
    caption.appendChild(w);
    out.appendChild(caption);
    out.appendChild(this.table(['code', 'kappa', 'label', 'events', 'all agree', 'σt (s)'],
      report.codes.map((c) => [[null, c.code], [`code-${c.code}-kappa`, fmt(c.kappa)], [null, c.label],
        [null, String(c.events)], [null, String(c.all_agree)], [null, fmt(c.sigma_t_s)]]), 'agreement-codes'));
    const h = document.createElement('h3');
    h.textContent = `Disagreements (${report.disagreements.length})`;
    out.appendChild(h);
    const list = document.createElement('ol');
    list.className = 'results';
    list.setAttribute('data-testid', 'disagreements');
    for (const d of report.disagreements) {
      const li = document.createElement('li');
      li.setAttribute('data-testid', 'disagreement');
      const says = Object.entries(d.codes).map(([a, c]) => `${a}: ${c || 'no event'}`).join(' · ');
      li.textContent = `${formatTime(d.time_ms)} — ${says}`;
      li.dataset.timeMs = d.time_ms;
      li.addEventListener('click', () => {
        this.app.player.video.pause();
        this.app.player.seekMs(d.time_ms + 0.5);
      });
      list.appendChild(li);
    }
    out.appendChild(list);
  }
}
