// End-to-end tests of the web UI in real headless Chromium against a real
// `touchline serve` (see helpers.mjs for the fixtures).
import { after, before, describe, test } from 'node:test';
import assert from 'node:assert/strict';
import fs from 'node:fs';
import http from 'node:http';
import { spawnSync } from 'node:child_process';
import path from 'node:path';
import * as h from './helpers.mjs';

const TOKEN = 'e2e-token-0123456789abcdef';
const MS_PER_FRAME = 1000 / h.FPS;

let dir;
let db;
let media;
let server;
let browser;
let matchId;
let noPoseId;
let schema;

before(async () => {
  dir = h.tempDir('e2e');
  db = path.join(dir, 'tags.db');
  media = path.join(dir, 'media');
  fs.mkdirSync(path.join(media, 'clip'), { recursive: true });
  fs.writeFileSync(path.join(dir, 'secret.txt'), 'TOP-SECRET');
  h.makeVideo(path.join(media, 'clip.mp4'));
  h.writeTracks(path.join(media, 'clip', 'tracks.csv'));
  h.writePose(path.join(media, 'clip', 'pose.csv'));
  // The same clip and tracks without pose.csv: the skeleton toggle is off there.
  fs.mkdirSync(path.join(media, 'nopose'), { recursive: true });
  fs.copyFileSync(path.join(media, 'clip.mp4'), path.join(media, 'nopose.mp4'));
  h.writeTracks(path.join(media, 'nopose', 'tracks.csv'));
  server = await h.startServer({ db, media, token: TOKEN });
  const m = await h.api(server, TOKEN, 'POST', '/api/matches', { name: 'E2E match', video_path: 'clip.mp4' });
  assert.equal(m.status, 201, m.text);
  matchId = m.json.id;
  const np = await h.api(server, TOKEN, 'POST', '/api/matches', { name: 'No pose match', video_path: 'nopose.mp4' });
  assert.equal(np.status, 201, np.text);
  noPoseId = np.json.id;
  schema = (await h.api(server, TOKEN, 'GET', '/api/schema')).json;
  browser = await h.launchBrowser();
});

after(async () => {
  if (browser) await browser.close();
  if (server) await server.stop();
});

const codeWithHotkey = (hotkey) => schema.codes.find((c) => c.hotkey === hotkey);

async function tagsOf(analyst) {
  const r = await h.api(server, TOKEN, 'GET', `/api/matches/${matchId}/tags?analyst=${analyst}`);
  assert.equal(r.status, 200, r.text);
  return r.json.tags;
}

async function waitFor(fn, what, timeoutMs = 8000) {
  const start = Date.now();
  for (;;) {
    const v = await fn();
    if (v) return v;
    if (Date.now() - start > timeoutMs) throw new Error(`timed out waiting for ${what}`);
    await new Promise((r) => setTimeout(r, 100));
  }
}

describe('tagging', () => {
  test('hotkeys store tags at the time of the frame on screen', async () => {
    const { context, page } = await h.openUi(browser, server, TOKEN, 'alice', { matchId });
    try {
      const instant = codeWithHotkey('1');
      const duration = schema.codes.find((c) => c.kind === 'duration' && c.hotkey);
      assert.ok(instant && duration, 'the built-in schema has an instant and a duration code with hotkeys');

      await h.seekToFrame(page, 50);
      assert.equal(await page.textContent('#video-time'), '00:02.000');
      await page.keyboard.press('1');
      // Frame stepping keys move exactly one frame.
      await page.keyboard.press('ArrowRight');
      await page.waitForFunction(() => window.touchline.player.frame === 51);
      await page.keyboard.press('ArrowLeft');
      await page.waitForFunction(() => window.touchline.player.frame === 50);
      await page.keyboard.press(',');
      await page.waitForFunction(() => window.touchline.player.frame === 49);

      await h.seekToFrame(page, 75);
      await page.keyboard.press(duration.hotkey);
      await page.waitForSelector(`.code-btn.recording[data-code="${duration.code}"]`);
      await h.seekToFrame(page, 100);
      await page.keyboard.press(duration.hotkey);
      await page.waitForSelector(`.code-btn.recording`, { state: 'detached' });

      const rows = await waitFor(async () => {
        const r = h.sqlite(db, `SELECT t.code, t.start_ms, t.end_ms, a.name, t.window_start_ms, t.window_end_ms FROM tags t JOIN analysts a ON a.id = t.analyst_id WHERE a.name = 'alice' ORDER BY t.start_ms`);
        return r.length === 2 && r[1].end_ms > r[1].start_ms && r[1].window_end_ms > r[1].end_ms ? r : null;
      }, 'two stored tags');
      // Lead/lag applied on press: the stored clip window is the press time
      // minus the code's lead to the (stop) time plus its lag.
      const win = (c, start, end) => [Math.max(0, start - 1000 * c.lead_s), end + 1000 * c.lag_s];
      assert.deepEqual(rows[0], {
        code: instant.code, start_ms: 50 * MS_PER_FRAME, end_ms: 50 * MS_PER_FRAME, name: 'alice',
        window_start_ms: win(instant, 50 * MS_PER_FRAME, 50 * MS_PER_FRAME)[0],
        window_end_ms: win(instant, 50 * MS_PER_FRAME, 50 * MS_PER_FRAME)[1],
      });
      assert.deepEqual(rows[1], {
        code: duration.code, start_ms: 75 * MS_PER_FRAME, end_ms: 100 * MS_PER_FRAME, name: 'alice',
        window_start_ms: win(duration, 75 * MS_PER_FRAME, 100 * MS_PER_FRAME)[0],
        window_end_ms: win(duration, 75 * MS_PER_FRAME, 100 * MS_PER_FRAME)[1],
      });
      assert.ok(instant.lead_s > 0 && duration.lag_s > 0, 'the schema gives these codes a lead and a lag');
      // The lane shows both.
      assert.equal(await page.locator('[data-testid="lane-alice"] [data-testid="tag"]').count(), 2);
    } finally {
      await context.close();
    }
  });

  test('qualifiers, pitch location, edit and delete keep the history', async () => {
    const { context, page } = await h.openUi(browser, server, TOKEN, 'alice', { matchId });
    try {
      await h.seekToFrame(page, 150);
      await page.keyboard.press('3');
      await page.waitForSelector('#editor:not([hidden])');
      const id = await page.evaluate(() => window.touchline.selectedId);
      const qualifierSelect = page.locator('#qualifiers select').first();
      const qualifierName = await qualifierSelect.getAttribute('data-qualifier');
      const value = await qualifierSelect.locator('option').nth(1).getAttribute('value');
      await qualifierSelect.selectOption(value);
      // Click the centre spot of the mini pitch: (52.5, 34) m.
      const box = await page.locator('#mini-pitch svg').boundingBox();
      const margin = 3;
      await page.mouse.click(box.x + ((52.5 + margin) / 111) * box.width, box.y + ((34 + margin) / 74) * box.height);
      const stored = await waitFor(async () => {
        const t = (await h.api(server, TOKEN, 'GET', `/api/tags/${id}`)).json;
        return t.qualifiers[qualifierName] === value && t.x_m !== null ? t : null;
      }, 'qualifier and location saved');
      assert.ok(Math.abs(stored.x_m - 52.5) < 0.6, `x_m ${stored.x_m}`);
      assert.ok(Math.abs(stored.y_m - 34) < 0.6, `y_m ${stored.y_m}`);

      await page.fill('#edit-notes', 'checked on replay');
      await page.click('#edit-save');
      await waitFor(async () => (await h.api(server, TOKEN, 'GET', `/api/tags/${id}`)).json.notes === 'checked on replay', 'notes saved');
      await page.click('#edit-delete');
      await waitFor(async () => (await h.api(server, TOKEN, 'GET', `/api/tags/${id}`)).status === 404, 'tag deleted');
      const history = (await h.api(server, TOKEN, 'GET', `/api/tags/${id}/history`)).json.history;
      assert.deepEqual(history.map((e) => e.kind), ['create', 'update', 'update', 'update', 'delete']);
    } finally {
      await context.close();
    }
  });

  test('two analysts see each other\'s lanes refresh', async () => {
    const a = await h.openUi(browser, server, TOKEN, 'alice', { matchId });
    const b = await h.openUi(browser, server, TOKEN, 'bob', { matchId });
    try {
      const before = await a.page.locator('[data-testid="lane-bob"] [data-testid="tag"]').count();
      await h.seekToFrame(b.page, 52);
      await b.page.keyboard.press('1');
      await a.page.waitForFunction((n) => document.querySelectorAll('[data-testid="lane-bob"] [data-testid="tag"]').length === n + 1,
        before, { timeout: 5000 });
      const aliceBefore = await b.page.locator('[data-testid="lane-alice"] [data-testid="tag"]').count();
      await h.seekToFrame(a.page, 120);
      await a.page.keyboard.press('2');
      await b.page.waitForFunction((n) => document.querySelectorAll('[data-testid="lane-alice"] [data-testid="tag"]').length === n + 1,
        aliceBefore, { timeout: 5000 });
      const bobTags = await tagsOf('bob');
      assert.ok(bobTags.some((t) => t.start_ms === 52 * MS_PER_FRAME));
    } finally {
      await a.context.close();
      await b.context.close();
    }
  });

  test('a reload and a server restart lose nothing', async () => {
    const { context, page } = await h.openUi(browser, server, TOKEN, 'carol', { matchId });
    try {
      for (const frame of [10, 20, 30]) {
        await h.seekToFrame(page, frame);
        await page.keyboard.press('4');
      }
      await page.waitForFunction(() => document.querySelectorAll('[data-testid="lane-carol"] [data-testid="tag"]').length === 3);
      const total = (await h.api(server, TOKEN, 'GET', `/api/matches/${matchId}/tags`)).json.tags.length;
      await page.reload();
      // Wait for the page's own "rendered" mark, not just for some buttons.
      await page.waitForFunction((id) => document.body.dataset.matchReady === String(id), matchId);
      await page.waitForFunction((n) => window.touchline.tags.size === n, total);
      await page.waitForFunction(() => document.querySelectorAll('[data-testid="lane-carol"] [data-testid="tag"]').length === 3);
      assert.equal(await page.textContent('#who'), 'signed in as carol');

      await server.stop();
      server = await h.startServer({ db, media, token: TOKEN });
      const again = (await h.api(server, TOKEN, 'GET', `/api/matches/${matchId}/tags`)).json.tags;
      assert.equal(again.length, total);
      assert.deepEqual(again.filter((t) => t.analyst === 'carol').map((t) => t.start_ms),
        [10, 20, 30].map((f) => f * MS_PER_FRAME));
    } finally {
      await context.close();
    }
  });
});

describe('overlay', () => {
  test('boxes are drawn on the frame they belong to', async () => {
    const { context, page } = await h.openUi(browser, server, TOKEN, 'alice', { matchId });
    try {
      await page.waitForFunction(() => window.touchline.overlay.analysis !== null);
      for (const n of [120, 37]) {
        await h.seekToFrame(page, n);
        await page.waitForFunction((f) => document.getElementById('overlay').dataset.frame === String(f), n);
        const here = h.boxOfFrame(n);
        const earlier = h.boxOfFrame(n - 4);
        const later = h.boxOfFrame(n + 4);
        const midY = here.y + here.h / 2;
        const pts = [];
        for (const b of [here, earlier, later]) pts.push(await h.videoToPage(page, b.x, midY));
        const [onEdge, offBefore, offAfter] = await h.pixelsAt(page, pts);
        const isTeamA = ([r, g, b]) => r > 180 && g < 110 && b < 120;  // #e63946
        assert.ok(isTeamA(onEdge), `frame ${n}: expected team A red at the box edge, got ${onEdge}`);
        assert.ok(!isTeamA(offBefore), `frame ${n}: box of frame ${n - 4} drawn (${offBefore})`);
        assert.ok(!isTeamA(offAfter), `frame ${n}: box of frame ${n + 4} drawn (${offAfter})`);
      }
      // The radar shows both tracks of the frame.
      assert.equal(await page.locator('#radar [data-testid="radar-7"]').count(), 1);
      assert.equal(await page.locator('#radar [data-testid="radar-9"]').count(), 1);
      // Layer toggle: boxes off, no red at the edge.
      await page.uncheck('#layers input[data-layer="boxes"]');
      await page.uncheck('#layers input[data-layer="ids"]');
      const b = h.boxOfFrame(37);
      const [px] = await h.pixelsAt(page, [await h.videoToPage(page, b.x, b.y + b.h / 2)]);
      assert.ok(!(px[0] > 180 && px[1] < 110), `boxes hidden, got ${px}`);
    } finally {
      await context.close();
    }
  });
});

describe('skeletons', () => {
  // RGBA of the overlay canvas at video pixels (the canvas has the video's
  // size). Read from the canvas itself: exact positions, no screenshot (the
  // boxes test checks the composite on screen).
  const pixels = (page, points) => page.evaluate((pts) => {
    const ctx = document.getElementById('overlay').getContext('2d');
    return pts.map(([x, y]) => Array.from(ctx.getImageData(Math.floor(x), Math.floor(y), 1, 1).data));
  }, points);
  const isTeamA = ([r, g, b, a]) => a > 200 && r > 180 && g < 110 && b < 120;  // #e63946
  // Midpoint of track 7's left shin (left_knee-left_ankle), and of its left
  // forearm (elbow-wrist: the wrist's score is below 0.3, so not drawn).
  const shin = (n) => { const p = h.poseOfFrame(n); return [p[13][0], (p[13][1] + p[15][1]) / 2]; };
  const forearm = (n) => { const p = h.poseOfFrame(n); return [(p[7][0] + p[9][0]) / 2, (p[7][1] + p[9][1]) / 2]; };
  const waitForPoses = (page, frame) => page.waitForFunction((f) => {
    const d = document.getElementById('overlay').dataset;
    return d.frame === String(f) && d.poseFrame === String(f);
  }, frame);

  test('skeletons are drawn on their frame in the track\'s colour, and the toggle hides them', async () => {
    const { context, page } = await h.openUi(browser, server, TOKEN, 'alice', { matchId });
    const poseRequests = [];
    page.on('request', (r) => { if (r.url().includes('/pose')) poseRequests.push(new URL(r.url())); });
    try {
      await page.waitForFunction(() => window.touchline.overlay.analysis !== null);
      const toggle = page.locator('#layers input[data-layer="skeletons"]');
      assert.ok(await toggle.isVisible(), 'the skeletons toggle is shown when pose.csv exists');
      assert.ok(await toggle.isEnabled());
      assert.equal(await toggle.isChecked(), false, 'skeletons start off');
      await toggle.check();
      // Track 9 (team B blue, box fixed) is unreliable: its shoulder line is
      // dashed, so along it some pixels are blue and some are not.
      const along = [];
      for (let x = 314; x <= 336; ++x) along.push([x, 264], [x, 265]);  // The line spans rows 264-265.
      for (const n of [120, 37]) {
        await h.seekToFrame(page, n);
        await waitForPoses(page, n);
        assert.equal(await page.evaluate(() => document.getElementById('overlay').dataset.poses), '2');
        const [here, earlier, later, arm, ...line] = await pixels(page, [shin(n), shin(n - 4), shin(n + 4), forearm(n), ...along]);
        assert.ok(isTeamA(here), `frame ${n}: expected team A red on the shin, got ${here}`);
        assert.ok(!isTeamA(earlier), `frame ${n}: skeleton of frame ${n - 4} drawn (${earlier})`);
        assert.ok(!isTeamA(later), `frame ${n}: skeleton of frame ${n + 4} drawn (${later})`);
        assert.ok(!isTeamA(arm), `frame ${n}: limb to a keypoint below 0.3 drawn (${arm})`);
        const blueness = [];
        for (let i = 0; i < line.length; i += 2) blueness.push(Math.max(...line.slice(i, i + 2).map(([r, g, b, a]) => (a > 100 ? b - Math.max(r, g) : 0))));
        assert.ok(blueness.some((v) => v > 30), `frame ${n}: no team B blue on the dashed line: ${blueness}`);
        assert.ok(blueness.some((v) => v < 10), `frame ${n}: the unreliable pose's line is not dashed: ${blueness}`);
      }

      // Toggle off: no skeleton, boxes still drawn.
      await toggle.uncheck();
      await page.waitForFunction(() => document.getElementById('overlay').dataset.poseFrame === '');
      const box = h.boxOfFrame(37);
      const [off, edge] = await pixels(page, [shin(37), [box.x, box.y + box.h / 2]]);
      assert.ok(!isTeamA(off), `skeletons off, got ${off}`);
      assert.ok(isTeamA(edge), `skeletons off: the box should still be drawn, got ${edge}`);
      // Fetched in windows, never the whole file.
      assert.ok(poseRequests.length > 0);
      for (const u of poseRequests) {
        const span = Number(u.searchParams.get('to_ms')) - Number(u.searchParams.get('from_ms'));
        assert.ok(u.searchParams.has('from_ms') && span > 0 && span <= 10000, `pose request ${u.search}`);
      }

      // A match without pose.csv: the toggle is hidden and disabled, and
      // nothing of the previous match's skeletons is drawn there.
      await toggle.check();
      await page.selectOption('#match-select', String(noPoseId));
      await page.waitForFunction(() => window.touchline.player.video.src.includes('nopose.mp4'));
      await h.waitForVideo(page);
      await h.seekToFrame(page, 120);
      await page.waitForFunction(() => document.getElementById('overlay').dataset.frame === '120');
      assert.equal(await toggle.isVisible(), false);
      assert.equal(await toggle.isDisabled(), true);
      assert.equal(await page.evaluate(() => document.getElementById('overlay').dataset.poseFrame), '');
      const [none] = await pixels(page, [shin(120)]);
      assert.ok(!isTeamA(none), `no pose.csv, yet a skeleton at the shin: ${none}`);
      assert.ok(!poseRequests.some((u) => u.pathname.includes(`/matches/${noPoseId}/`)), 'pose asked for a match without pose.csv');
    } finally {
      await context.close();
    }
  });
});

describe('review', () => {
  let reviewId;
  const REVIEW = 'Review match';
  // alice and bob on the same 8 s clip: two agreeing passes, one pass length
  // they disagree on, a shot only alice saw.
  const plan = [
    ['alice', 'attacking.pass.short', 1000], ['bob', 'attacking.pass.short', 1160],
    ['alice', 'attacking.pass.long', 3000], ['bob', 'attacking.pass.medium', 3080],
    ['alice', 'attacking.shot.open_play', 5000],
    ['alice', 'attacking.pass.short', 6400], ['bob', 'attacking.pass.short', 6360],
  ];

  before(async () => {
    const m = await h.api(server, TOKEN, 'POST', '/api/matches', { name: REVIEW, video_path: 'clip.mp4' });
    assert.equal(m.status, 201, m.text);
    reviewId = m.json.id;
    for (const [analyst, code, start] of plan) {
      const r = await h.api(server, TOKEN, 'POST', `/api/matches/${reviewId}/tags`, { analyst, code, start_ms: start, end_ms: start });
      assert.equal(r.status, 201, r.text);
    }
  });

  test('the agreement view shows what `touchline tags agreement` computes', async () => {
    const cli = spawnSync(h.touchlineBinary(), ['tags', 'agreement', '--db', db, '--match', REVIEW,
      '--raters', 'alice,bob', '--tolerance-s', '1.0', '--json'], { encoding: 'utf8' });
    assert.equal(cli.status, 0, cli.stderr);
    const expected = JSON.parse(cli.stdout);
    const { context, page } = await h.openUi(browser, server, TOKEN, 'alice', { matchId: reviewId });
    try {
      await page.click('.tab[data-view="agreement"]');
      await page.fill('#agreement-tolerance', '1.0');
      await page.click('#agreement-run');
      await page.waitForSelector('[data-testid="agreement-levels"]');
      const shown = (key) => page.textContent(`[data-key="${key}"]`);
      const f3 = (v) => (v === null ? '–' : v.toFixed(3));
      assert.ok(expected.levels.length >= 3);
      for (const level of expected.levels) {
        assert.equal(await shown(`level-${level.level}-kappa`), f3(level.kappa.value), `kappa level ${level.level}`);
        assert.equal(await shown(`level-${level.level}-alpha`), f3(level.alpha.value), `alpha level ${level.level}`);
      }
      for (const code of expected.codes) {
        assert.equal(await shown(`code-${code.code}-kappa`), f3(code.kappa), `kappa ${code.code}`);
      }
      assert.equal(await page.textContent('[data-testid="agreement-sigma_t_s"]'), f3(expected.sigma_t_s));
      assert.equal(await page.textContent('[data-testid="agreement-events"]'), String(expected.events));
      assert.equal(expected.events, 4);
      // Disagreements: the pass length at ~3 s and alice's lone shot at 5 s.
      const items = page.locator('[data-testid="disagreement"]');
      assert.equal(await items.count(), 2);
      await items.nth(1).click();
      await page.waitForFunction(() => window.touchline.player.frame === 125);  // 5000 ms at 25 fps.
      assert.equal(await page.textContent('#video-time'), '00:05.000');
    } finally {
      await context.close();
    }
  });

  test('a query lists its hits and plays each clip with its lead/lag', async () => {
    const { context, page } = await h.openUi(browser, server, TOKEN, 'alice', { matchId: reviewId });
    try {
      await page.click('.tab[data-view="query"]');
      await page.fill('#query-text', "code ^= attacking.pass and analyst = bob");
      await page.click('#query-run');
      await page.waitForFunction(() => document.querySelectorAll('[data-testid="query-hit"]').length > 0);
      const api = await h.api(server, TOKEN, 'GET', `/api/matches/${reviewId}/query?where=${encodeURIComponent('code ^= attacking.pass and analyst = bob')}`);
      const hits = api.json.hits;
      assert.deepEqual(hits.map((x) => x.tag.start_ms), [1160, 3080, 6360]);
      // Passes: lead 3 s, lag 3 s (built-in schema), clipped at 0.
      const passLead = schema.codes.find((c) => c.code === 'attacking.pass').lead_s * 1000;
      const passLag = schema.codes.find((c) => c.code === 'attacking.pass').lag_s * 1000;
      assert.deepEqual(hits.map((x) => [x.clip_start_ms, x.clip_end_ms]),
        hits.map((x) => [Math.max(0, x.tag.start_ms - passLead), x.tag.end_ms + passLag]));
      assert.equal(await page.locator('[data-testid="query-hit"]').count(), 3);

      // Play the first two clips at 4x: each starts at its clip start, the
      // list moves on at its clip end.
      await page.selectOption('#speed', '4');
      await page.evaluate(() => {
        window.clipLog = [];
        const q = window.touchline.query;
        const orig = q.playFrom.bind(q);
        // The player's time when the list moves on: the frame that ended the
        // clip before (setMediaTime sets it, then ends the clip).
        q.playFrom = (i, single) => { window.clipLog.push([i, performance.now(), window.touchline.player.mediaTimeMs]); orig(i, single); };
        window.touchline.player.onFrame((ms) => {
          const i = q.playing;
          if (i >= 0) (window.framesSeen ||= []).push([i, ms]);
        });
      });
      await page.click('#query-play');
      await page.waitForFunction(() => document.getElementById('query-status').textContent.startsWith('playing clip 2'), null, { timeout: 15000 });
      await page.waitForFunction(() => document.getElementById('query-status').textContent.startsWith('playing clip 3'), null, { timeout: 15000 });
      await page.click('#query-stop');
      const seen = await page.evaluate(() => window.framesSeen);
      const log = await page.evaluate(() => window.clipLog);
      for (const i of [0, 1]) {
        const times = seen.filter(([k]) => k === i).map(([, ms]) => ms);
        assert.ok(times.length > 3, `clip ${i + 1} played (${times.length} frames)`);
        const [start, end] = [hits[i].clip_start_ms, hits[i].clip_end_ms];
        // Frames of the clip lie inside its window (the first frame may still be
        // the previous position for one callback while the seek lands).
        const inside = times.filter((ms) => ms >= start - 1 && ms <= end + 80);
        assert.ok(inside.length >= times.length - 2, `clip ${i + 1}: ${times.slice(0, 5)}… outside [${start}, ${end}]`);
        // At 4x a frame callback advances ~70 ms of video; a busy machine can
        // deliver the first callback after the seek later still, so allow 1.5 s.
        assert.ok(Math.min(...inside) < start + 1500, `clip ${i + 1} starts near ${start}: ${Math.min(...inside)}`);
        // It ends on the first frame shown at or after its end (frame
        // callbacks at 4x on a loaded machine may be far apart, so how close
        // the last frame before it came is not checked).
        const next = log.find(([k]) => k === i + 1);
        assert.ok(next, `clip ${i + 2} started`);
        assert.ok(next[2] >= end - 1 && next[2] < end + 1500, `clip ${i + 1} ends at ${end}: the list moved on at ${next[2]}`);
      }
    } finally {
      await context.close();
    }
  });

  test('export downloads CSV and Sportscode XML of the query', async () => {
    const { context, page } = await h.openUi(browser, server, TOKEN, 'alice', { matchId: reviewId });
    try {
      await page.click('.tab[data-view="query"]');
      await page.fill('#query-text', 'code ^= attacking.shot');
      for (const [button, ext] of [['#export-csv', 'csv'], ['#export-xml', 'xml']]) {
        const [download] = await Promise.all([page.waitForEvent('download'), page.click(button)]);
        assert.equal(download.suggestedFilename(), `Review_match.${ext}`);
        const text = fs.readFileSync(await download.path(), 'utf8');
        assert.ok(text.includes('attacking.shot.open_play'), text);
        assert.ok(!text.includes('attacking.pass'), text);
      }
    } finally {
      await context.close();
    }
  });
});

// Issue 11: coding a full match. Each test covers one finding of the issue.
describe('coding a match', () => {
  let noVideoId;
  const NO_VIDEO_TAGS = [30000, 1200000, 2700000, 4200000, 5340000];  // 0:30 .. 89:00.

  before(async () => {
    const m = await h.api(server, TOKEN, 'POST', '/api/matches', { name: 'No video match' });
    assert.equal(m.status, 201, m.text);
    noVideoId = m.json.id;
    for (const start of NO_VIDEO_TAGS) {
      const r = await h.api(server, TOKEN, 'POST', `/api/matches/${noVideoId}/tags`,
        { analyst: 'metrica', code: 'attacking.pass.short', start_ms: start, end_ms: start + 2000 });
      assert.equal(r.status, 201, r.text);
    }
  });

  // Counts the tag POSTs the page makes (the fetch is issued synchronously in
  // the key handler, so it is counted once keyboard.press has returned).
  const countPosts = (page) => page.evaluate(() => {
    window.tagPosts = 0;
    const orig = window.fetch;
    window.fetch = (url, opts) => {
      if (opts && opts.method === 'POST' && String(url).includes('/tags')) window.tagPosts += 1;
      return orig(url, opts);
    };
  });
  const posts = (page) => page.evaluate(() => window.tagPosts);
  const getTag = async (id) => (await h.api(server, TOKEN, 'GET', `/api/tags/${id}`)).json;
  const makeTag = async (page, frame, key = '3') => {
    await h.seekToFrame(page, frame);
    const before = await page.evaluate(() => window.touchline.selectedId);
    await page.keyboard.press(key);
    await page.waitForFunction((b) => window.touchline.selectedId !== null && window.touchline.selectedId !== b, before);
    return page.evaluate(() => window.touchline.selectedId);
  };

  test('finding 1: qualifiers, player and location each keep the others (PATCH merge)', async () => {
    const { context, page } = await h.openUi(browser, server, TOKEN, 'dora', { matchId });
    try {
      const id = await makeTag(page, 60);
      await page.selectOption('#qualifiers select[data-qualifier="outcome"]', 'success');
      await waitFor(async () => (await getTag(id)).qualifiers.outcome === 'success', 'outcome saved');
      await page.selectOption('#qualifiers select[data-qualifier="body_part"]', 'right_foot');
      await waitFor(async () => (await getTag(id)).qualifiers.body_part === 'right_foot', 'body part saved');
      await page.fill('#qualifiers input[data-qualifier="player"]', 'A7');
      await page.keyboard.press('Enter');
      const box = await page.locator('#mini-pitch svg').boundingBox();
      await page.mouse.click(box.x + ((30 + 3) / 111) * box.width, box.y + ((20 + 3) / 74) * box.height);
      const t = await waitFor(async () => {
        const x = await getTag(id);
        return x.qualifiers.player === 'A7' && x.x_m !== null ? x : null;
      }, 'player and location saved');
      assert.deepEqual(t.qualifiers, { outcome: 'success', body_part: 'right_foot', player: 'A7' });
      // The menus show what is stored.
      assert.equal(await page.inputValue('#qualifiers select[data-qualifier="outcome"]'), 'success');
      assert.equal(await page.inputValue('#qualifiers select[data-qualifier="body_part"]'), 'right_foot');
      // Another analyst's edit of another field in between is kept too.
      const other = await h.api(server, TOKEN, 'PATCH', `/api/tags/${id}`, { analyst: 'erik', notes: 'from erik' });
      assert.equal(other.status, 200, other.text);
      await page.waitForFunction((tid) => window.touchline.tags.get(tid).notes === 'from erik', id);
      await page.selectOption('#qualifiers select[data-qualifier="pitch_zone"]', { index: 1 });
      const final = await waitFor(async () => { const x = await getTag(id); return x.qualifiers.pitch_zone ? x : null; }, 'zone saved');
      assert.equal(final.notes, 'from erik');
      assert.equal(Object.keys(final.qualifiers).length, 4);
      const stale = await h.api(server, TOKEN, 'PATCH', `/api/tags/${id}`, { analyst: 'erik', notes: 'x', revision: t.revision });
      assert.equal(stale.status, 409);
      assert.equal(stale.json.tag.revision, final.revision);
    } finally {
      await context.close();
    }
  });

  test('finding 2: a save or another analyst\'s edit keeps the focused qualifier and what is typed in it', async () => {
    const { context, page } = await h.openUi(browser, server, TOKEN, 'dora', { matchId });
    try {
      const id = await makeTag(page, 96);
      const player = page.locator('#qualifiers input[data-qualifier="player"]');
      await player.focus();
      await page.keyboard.type('A9');
      // Tab (or Shift+Tab where Player is the last control) to a neighbouring
      // qualifier: the blur saves the player, and the save's answer comes back
      // while the analyst is on the next control.
      const last = await page.evaluate(() => {
        const all = [...document.querySelectorAll('#qualifiers [data-qualifier]')];
        return all[all.length - 1].dataset.qualifier === 'player';
      });
      const before = await page.evaluate((tid) => window.touchline.tags.get(tid).revision, id);
      await page.keyboard.press(last ? 'Shift+Tab' : 'Tab');
      const on = await page.evaluate(() => document.activeElement.dataset.qualifier || '');
      assert.ok(on && on !== 'player', `focus moved to a neighbouring qualifier (on '${on}')`);
      await page.waitForFunction(([tid, r]) => window.touchline.tags.get(tid).revision > r &&
        window.touchline.tags.get(tid).qualifiers.player === 'A9', [id, before]);
      await page.evaluate(() => new Promise((r) => requestAnimationFrame(() => r())));
      const still = await page.evaluate(() => {
        const a = document.activeElement;
        return [a.dataset.qualifier || a.tagName, a.isConnected, getComputedStyle(a).outlineStyle];
      });
      assert.deepEqual(still.slice(0, 2), [on, true], 'the save took the focus away');
      assert.notEqual(still[2], 'none', 'the focus ring stays');
      // Typing in Player while another analyst changes the same tag: the poll
      // brings erik's outcome, what dora types stays.
      await player.focus();
      await player.fill('');
      await page.keyboard.type('B1');
      const rev = await page.evaluate((tid) => window.touchline.tags.get(tid).revision, id);
      const other = await h.api(server, TOKEN, 'PATCH', `/api/tags/${id}`, { analyst: 'erik', qualifiers: { outcome: 'failure' } });
      assert.equal(other.status, 200, other.text);
      await page.waitForFunction(([tid, r]) => window.touchline.tags.get(tid).revision > r, [id, rev]);
      await page.waitForFunction(() => document.querySelector('#qualifiers select[data-qualifier="outcome"]').value === 'failure');
      assert.equal(await page.evaluate(() => document.activeElement.dataset.qualifier), 'player');
      assert.equal(await player.inputValue(), 'B1');
      await page.keyboard.press('Enter');
      const t = await waitFor(async () => { const x = await getTag(id); return x.qualifiers.player === 'B1' ? x : null; }, 'typed player saved');
      assert.equal(t.qualifiers.outcome, 'failure');
    } finally {
      await context.close();
    }
  });

  test('finding 10: the Player qualifier names one of the players involved, from the labels in use', async () => {
    const { context, page } = await h.openUi(browser, server, TOKEN, 'dora', { matchId });
    try {
      const first = await makeTag(page, 72);
      const patched = await h.api(server, TOKEN, 'PATCH', `/api/tags/${first}`, { analyst: 'dora', players: ['A10', 'B3'] });
      assert.equal(patched.status, 200, patched.text);
      await page.waitForFunction((tid) => (window.touchline.tags.get(tid).players || []).length === 2, first);
      const id = await makeTag(page, 78);
      await page.fill('#edit-players', 'B3');
      await page.click('#edit-save');
      await waitFor(async () => (await getTag(id)).players.length === 1, 'players saved');
      // The labels already used in the match are offered for the qualifier.
      const input = page.locator('#qualifiers input[data-qualifier="player"]');
      assert.equal(await input.getAttribute('list'), 'roster');
      // The stored save and the page's own handling of its answer are two
      // events: wait for the page to list both labels (it re-renders the list
      // when the saved tag comes back and whenever the field is focused).
      await input.focus();
      await page.waitForFunction(() => {
        const v = [...document.querySelectorAll('#roster option')].map((o) => o.value);
        return v.includes('A10') && v.includes('B3');
      });
      await input.fill('A10');
      await page.keyboard.press('Enter');
      const t = await waitFor(async () => { const x = await getTag(id); return x.qualifiers.player === 'A10' ? x : null; }, 'player saved');
      // The acting player joins the players involved, first; the others stay.
      assert.deepEqual(t.players, ['A10', 'B3']);
      await page.waitForFunction(() => document.getElementById('edit-players').value === 'A10, B3');
      // Naming someone already involved changes only the qualifier.
      await input.fill('B3');
      await page.keyboard.press('Enter');
      const u = await waitFor(async () => { const x = await getTag(id); return x.qualifiers.player === 'B3' ? x : null; }, 'player changed');
      assert.deepEqual(u.players, ['A10', 'B3']);
    } finally {
      await context.close();
    }
  });

  test('finding 1: two analysts editing the same field: the later one is told, nothing is overwritten', async () => {
    const { context, page } = await h.openUi(browser, server, TOKEN, 'dora', { matchId });
    try {
      const id = await makeTag(page, 66);
      // Hold this page's polling so that it still shows the old version.
      await page.evaluate(() => { window.touchline.poll = () => {}; });
      const erik = await h.api(server, TOKEN, 'PATCH', `/api/tags/${id}`, { analyst: 'erik', notes: 'erik saw it first' });
      assert.equal(erik.status, 200, erik.text);
      await page.fill('#edit-notes', 'dora\'s note');
      await page.click('#edit-save');
      await page.waitForFunction(() => /changed meanwhile/.test(document.getElementById('toast').textContent));
      assert.equal((await getTag(id)).notes, 'erik saw it first');
      assert.equal(await page.inputValue('#edit-notes'), 'erik saw it first');
      // A field erik did not touch still goes through on his version.
      await page.selectOption('#qualifiers select[data-qualifier="outcome"]', 'success');
      const t = await waitFor(async () => { const x = await getTag(id); return x.qualifiers.outcome === 'success' ? x : null; }, 'outcome saved');
      assert.equal(t.notes, 'erik saw it first');
    } finally {
      await context.close();
    }
  });

  test('finding 6: history lines say who, when, which code and what changed', async () => {
    const { context, page } = await h.openUi(browser, server, TOKEN, 'dora', { matchId });
    try {
      const id = await makeTag(page, 64);
      await page.selectOption('#qualifiers select[data-qualifier="outcome"]', 'failure');
      await waitFor(async () => (await getTag(id)).qualifiers.outcome === 'failure', 'outcome saved');
      await page.click('#edit-history');
      const line = page.locator('#history li', { hasText: 'update' });
      await line.waitFor({ timeout: 5000 }).catch(async (e) => { throw new Error(`${e.message}: ${await page.textContent('#history')}`); });
      const text = await line.textContent();
      assert.match(text, /by dora/);
      assert.match(text, /attacking\.pass/);
      assert.match(text, /outcome: – → failure/);
    } finally {
      await context.close();
    }
  });

  test('finding 5: a match without video gives an empty player and a timeline over its tags', async () => {
    const { context, page } = await h.openUi(browser, server, TOKEN, 'dora', { matchId });
    try {
      await page.selectOption('#match-select', String(noVideoId));
      await page.waitForFunction((id) => window.touchline.match && window.touchline.match.id === id &&
        document.body.dataset.matchReady === String(id), noVideoId);
      assert.equal(await page.isVisible('#no-video'), true);
      // An empty player: no source, nothing loaded (HAVE_NOTHING, NETWORK_EMPTY), no duration.
      assert.deepEqual(await page.evaluate(() => {
        const v = document.getElementById('video');
        return [v.getAttribute('src'), v.readyState, v.networkState, Number.isNaN(v.duration)];
      }), [null, 0, 0, true]);
      await countPosts(page);
      await page.keyboard.press(' ');
      await page.keyboard.press('1');
      assert.equal(await posts(page), 0, 'a hotkey tagged a match that has no video');
      assert.match(await page.textContent('#toast'), /no video/);
      assert.equal(await page.evaluate(() => document.getElementById('video').paused), true);
      // Every tag can be reached on the timeline (it spans the match's tags).
      assert.equal(await page.inputValue('#timeline-window'), 'fit');
      assert.equal(await page.locator('[data-testid="lane-metrica"] [data-testid="tag"]').count(), NO_VIDEO_TAGS.length);
      await page.locator('[data-testid="lane-metrica"] [data-testid="tag"]').nth(3).click();
      await page.waitForSelector('#editor:not([hidden])');
      assert.equal(await page.inputValue('#edit-start'), '70:00.000');
      // A 1 min window pages to where the analyst clicks (no video time needed).
      await page.selectOption('#timeline-window', '60');
      assert.equal(await page.locator('[data-testid="lane-metrica"] [data-testid="tag"]').count(), 1);
      await page.fill('#edit-notes', 'checked');
      await page.click('#edit-save');
      const id = await page.evaluate(() => window.touchline.selectedId);
      await waitFor(async () => (await getTag(id)).notes === 'checked', 'edit saved');
      assert.equal((await getTag(id)).start_ms, 4200000);
    } finally {
      await context.close();
    }
  });

  test('finding 8: hotkeys tag only in the Tag view; Delete can be undone', async () => {
    const { context, page } = await h.openUi(browser, server, TOKEN, 'dora', { matchId });
    try {
      await h.seekToFrame(page, 70);
      await countPosts(page);
      await page.click('.tab[data-view="query"]');
      await page.keyboard.press('1');
      await page.click('.tab[data-view="agreement"]');
      await page.keyboard.press('1');
      assert.equal(await posts(page), 0, 'a hotkey tagged outside the Tag view');
      await page.click('.tab[data-view="tag"]');
      const id = await makeTag(page, 70, '1');
      const made = await getTag(id);
      await page.keyboard.press('Delete');
      await waitFor(async () => (await h.api(server, TOKEN, 'GET', `/api/tags/${id}`)).status === 404, 'deleted');
      await page.waitForFunction(() => /undo/i.test(document.getElementById('toast').textContent));
      await page.keyboard.press('Control+z');
      const back = await waitFor(async () => {
        const all = (await h.api(server, TOKEN, 'GET', `/api/matches/${matchId}/tags?analyst=dora`)).json.tags;
        return all.find((t) => t.start_ms === made.start_ms && t.code === made.code);
      }, 'the deleted tag restored');
      await page.waitForFunction((tid) => window.touchline.tags.has(tid), back.id);
      // Undo of an edit puts the old value back.
      await page.evaluate((tid) => window.touchline.select(tid), back.id);
      await page.fill('#edit-notes', 'oops');
      await page.click('#edit-save');
      await waitFor(async () => (await getTag(back.id)).notes === 'oops', 'edit saved');
      await page.click('#edit-undo');
      await waitFor(async () => (await getTag(back.id)).notes === '', 'edit undone');
    } finally {
      await context.close();
    }
  });

  test('finding 2: menus give the keys back, text fields keep them, focus is shown', async () => {
    const { context, page } = await h.openUi(browser, server, TOKEN, 'dora', { matchId });
    try {
      await makeTag(page, 80);
      await countPosts(page);
      const zone = page.locator('#qualifiers select[data-qualifier="pitch_zone"]');
      const outcome = page.locator('#qualifiers select[data-qualifier="outcome"]');
      await outcome.focus();
      assert.match(await page.textContent('#key-status'), /menu/);
      await page.keyboard.press('ArrowDown');  // Chooses a value: keys go back to the player.
      await page.waitForFunction(() => document.activeElement === document.body || !document.activeElement.matches('select'));
      const chosen = await outcome.inputValue();
      assert.notEqual(chosen, '');
      await page.keyboard.press('ArrowRight');
      await page.waitForFunction(() => window.touchline.player.frame === 81);
      await page.keyboard.press('m');
      assert.equal(await zone.inputValue(), '');
      assert.equal(await outcome.inputValue(), chosen);
      // Even with a menu still focused, player keys act (and the menu keeps its value).
      await page.locator('#speed').focus();
      await page.keyboard.press('.');
      await page.waitForFunction(() => window.touchline.player.frame === 82);
      await page.keyboard.press('1');
      assert.equal(await posts(page), 1, 'a code hotkey with the speed menu focused');
      assert.equal(await page.inputValue('#speed'), '1');
      await page.keyboard.press(' ');
      await page.waitForFunction(() => !document.getElementById('video').paused);
      await page.keyboard.press(' ');
      await page.waitForFunction(() => document.getElementById('video').paused);
      // Typing in a text field types; Escape gives the keys back.
      await page.waitForFunction(() => window.touchline.selectedId !== null && document.querySelector('#qualifiers input[data-qualifier="player"]'));
      const player = page.locator('#qualifiers input[data-qualifier="player"]');
      await player.focus();
      assert.match(await page.textContent('#key-status'), /typing/);
      await page.keyboard.type('1q');
      assert.equal(await player.inputValue(), '1q');
      assert.equal(await posts(page), 1);
      await page.keyboard.press('Escape');
      assert.match(await page.textContent('#key-status'), /player and codes/);
      // A visible focus ring on keyboard focus.
      await page.keyboard.press('Tab');
      const ring = await page.evaluate(() => {
        const a = document.activeElement;
        const s = getComputedStyle(a);
        return [s.outlineStyle, parseFloat(s.outlineWidth), `${a.tagName}#${a.id}.${a.className}[${a.dataset.qualifier || ''}]`];
      });
      assert.notEqual(ring[0], 'none', `focus on ${ring[2]}`);
      assert.ok(ring[1] >= 2, `outline ${ring}`);
    } finally {
      await context.close();
    }
  });

  test('finding 3: a pitch click shows at once; video, codes, qualifiers and pitch fit 1280x720', async () => {
    const context = await browser.newContext({ viewport: { width: 1280, height: 720 } });
    const page = await context.newPage();
    try {
      const url = new URL(server.url);
      url.searchParams.set('token', TOKEN);
      url.searchParams.set('match', matchId);
      await page.goto(url.href);
      await page.fill('#sign-in-name', 'dora');
      await page.click('#sign-in-submit');
      await page.waitForSelector('#code-buttons .code-btn');
      await h.waitForVideo(page);
      await makeTag(page, 90);
      const box = await page.locator('#mini-pitch svg').boundingBox();
      await page.mouse.click(box.x + ((52.5 + 3) / 111) * box.width, box.y + ((34 + 3) / 74) * box.height);
      await page.waitForSelector('[data-testid="location-dot"]', { timeout: 3000 });
      assert.match(await page.textContent('#location'), /x 52\.\d m, y 3[34]\.\d m/);
      for (const sel of ['#video', '#code-buttons', '#qualifiers', '#mini-pitch svg', '#timeline']) {
        const b = await page.locator(sel).boundingBox();
        assert.ok(b && b.y >= 0 && b.y + Math.min(b.height, 40) <= 720, `${sel} starts below the fold: ${JSON.stringify(b)}`);
      }
      const pitch = await page.locator('#mini-pitch svg').boundingBox();
      assert.ok(pitch.y + pitch.height <= 720, `mini pitch cut off: ${JSON.stringify(pitch)}`);
      await page.setViewportSize({ width: 1440, height: 900 });
      const wide = await page.locator('#mini-pitch svg').boundingBox();
      assert.ok(wide.y >= 0 && wide.y + wide.height <= 900, `mini pitch at 1440x900: ${JSON.stringify(wide)}`);
    } finally {
      await context.close();
    }
  });

  test('finding 4 and 10: a clip window past the end of the video finishes the playlist; "1 hit"', async () => {
    const m = await h.api(server, TOKEN, 'POST', '/api/matches', { name: 'Late clip', video_path: 'clip.mp4' });
    const late = await h.api(server, TOKEN, 'POST', `/api/matches/${m.json.id}/tags`,
      { analyst: 'dora', code: 'attacking.shot.open_play', start_ms: 7600, end_ms: 7600 });
    assert.equal(late.status, 201, late.text);
    const { context, page } = await h.openUi(browser, server, TOKEN, 'dora', { matchId: m.json.id });
    try {
      await page.click('.tab[data-view="query"]');
      await page.fill('#query-text', 'code ^= attacking.shot');
      await page.click('#query-run');
      await page.waitForSelector('[data-testid="query-hit"]');
      assert.equal(await page.textContent('#query-status'), '1 hit');
      const shot = schema.codes.find((c) => c.code === 'attacking.shot.open_play');
      const lead = (shot.lead_s ?? schema.default_lead_s) * 1000;
      // The clip window is clamped to the 8 s video.
      const clock = (ms) => `${String(Math.floor(ms / 60000)).padStart(2, '0')}:${String(Math.floor((ms % 60000) / 1000)).padStart(2, '0')}.${String(ms % 1000).padStart(3, '0')}`;
      const hitText = await page.textContent('[data-testid="query-hit"]');
      assert.ok(hitText.endsWith(`(clip ${clock(Math.max(0, 7600 - lead))}–00:08.000)`), hitText);
      await page.selectOption('#speed', '4');
      await page.click('#query-play');
      await page.waitForFunction(() => document.getElementById('query-status').textContent.startsWith('playing'));
      await page.waitForFunction(() => document.getElementById('query-status').textContent === '1 hit' &&
        document.getElementById('query-stop').disabled, null, { timeout: 15000 });
    } finally {
      await context.close();
    }
  });

  test('finding 9: `tags match add` registers a match the open page lists without a reload', async () => {
    const { context, page } = await h.openUi(browser, server, TOKEN, 'dora', { matchId });
    try {
      const run = (...args) => {
        const r = spawnSync(h.touchlineBinary(), ['tags', 'match', ...args, '--db', db], { encoding: 'utf8' });
        assert.equal(r.status, 0, r.stderr);
        return r.stdout;
      };
      const added = JSON.parse(run('add', '--id', 'CLI match', '--video', 'nopose.mp4', '--fps', '25', '--home', 'Reds', '--away', 'Blues'));
      assert.equal(added.name, 'CLI match');
      await page.waitForSelector('#match-select option:has-text("CLI match")', { state: 'attached', timeout: 8000 });
      const listed = JSON.parse(run('list', '--json')).matches.find((x) => x.name === 'CLI match');
      assert.deepEqual([listed.video_path, listed.fps_hint, listed.home_team, listed.away_team], ['nopose.mp4', 25, 'Reds', 'Blues']);
      run('set-video', '--id', 'CLI match', '--video', 'clip.mp4');
      const api = (await h.api(server, TOKEN, 'GET', `/api/matches/${added.id}`)).json;
      assert.equal(api.video_path, 'clip.mp4');
      const bad = spawnSync(h.touchlineBinary(), ['tags', 'match', 'add', '--db', db, '--id', 'CLI match'], { encoding: 'utf8' });
      assert.notEqual(bad.status, 0);
      assert.match(bad.stderr, /already exists/);
    } finally {
      await context.close();
    }
  });

  test('finding 7: seek bar with tags, go to time/frame, +-1 s/+-5 s, J/K/L, timeline fits the video', async () => {
    const { context, page } = await h.openUi(browser, server, TOKEN, 'dora', { matchId });
    try {
      const n = await page.evaluate(() => window.touchline.tags.size);
      await page.waitForFunction((k) => document.querySelector('[data-testid="seek-bar"]').dataset.marks === String(k), n);
      const frameIs = (f) => page.waitForFunction((x) => window.touchline.player.frame === x &&
        document.getElementById('frame-number').textContent === String(x), f, { timeout: 10000 })
        .catch(async (e) => { throw new Error(`frame ${await page.evaluate(() => window.touchline.player.frame)}, wanted ${f}: ${e.message}`); });
      await page.fill('#goto', '00:05.000');
      await page.keyboard.press('Enter');
      await frameIs(125);
      await page.fill('#goto', 'f50');
      await page.keyboard.press('Enter');
      await frameIs(50);
      await page.keyboard.press('Shift+ArrowRight');
      await frameIs(75);
      await page.keyboard.press('Control+ArrowRight');
      await frameIs(199);  // 75 + 125 is past the last frame: clamped.
      await page.keyboard.press('Shift+ArrowLeft');
      await frameIs(174);
      await page.keyboard.press('Shift+ArrowLeft');
      await frameIs(149);
      await page.keyboard.press('Control+ArrowLeft');
      await frameIs(24);
      // Seek bar click: the middle of the bar is the middle of the video.
      const bar = await page.locator('[data-testid="seek-bar"]').boundingBox();
      await page.mouse.click(bar.x + bar.width / 2, bar.y + bar.height / 2);
      await page.waitForFunction(() => Math.abs(window.touchline.player.mediaTimeMs - 4000) < 100);
      await page.keyboard.press('l');
      await page.waitForFunction(() => !document.getElementById('video').paused);
      await page.keyboard.press('k');
      await page.waitForFunction(() => document.getElementById('video').paused);
      const t0 = await page.evaluate(() => window.touchline.player.mediaTimeMs);
      await page.keyboard.press('j');
      await page.waitForFunction((t) => window.touchline.player.mediaTimeMs < t - 300, t0);
      await page.keyboard.press('k');
      await page.waitForFunction(() => !window.touchline.player.reversing);
      // The default timeline window fits the video.
      assert.equal(await page.inputValue('#timeline-window'), 'fit');
      const [from, to] = await page.evaluate(() => window.touchline.timeline.rangeShown);
      assert.equal(from, 0);
      assert.ok(Math.abs(to - 8000) < 100, `fit range ends at ${to}`);
    } finally {
      await context.close();
    }
  });

  test('finding 7: a seek proxy (tags match add --proxy) steps frames and stamps the original\'s PTS', async () => {
    // The original starts at 0.3 s (as broadcast files often do); the proxy starts at 0.
    const r = spawnSync('ffmpeg', ['-hide_banner', '-loglevel', 'error', '-y', '-i', path.join(media, 'clip.mp4'),
      '-c', 'copy', '-output_ts_offset', '0.3', path.join(media, 'offset.mp4')], { encoding: 'utf8' });
    assert.equal(r.status, 0, r.stderr);
    const add = spawnSync(h.touchlineBinary(), ['tags', 'match', 'add', '--db', db, '--id', 'Proxy match',
      '--video', 'offset.mp4', '--media', media, '--proxy'], { encoding: 'utf8' });
    assert.equal(add.status, 0, add.stderr);
    const index = JSON.parse(fs.readFileSync(path.join(media, 'offset.mp4.proxy.json'), 'utf8'));
    assert.equal(index.frames, h.FRAMES);
    assert.equal(index.source_pts_ms[120], 300 + 120 * MS_PER_FRAME);
    const id = JSON.parse(add.stdout).id;
    const { context, page } = await h.openUi(browser, server, TOKEN, 'dora', { matchId: id });
    try {
      assert.match(await page.evaluate(() => document.getElementById('video').currentSrc), /offset\.mp4\.proxy\.mp4/);
      assert.match(await page.textContent('#fps-info'), /seek proxy/);
      await h.seekToFrame(page, 120);
      assert.equal(await page.evaluate(() => window.touchline.player.mediaTimeMs), index.source_pts_ms[120]);
      await page.keyboard.press('ArrowRight');
      await page.waitForFunction(() => window.touchline.player.frame === 121);
      await page.keyboard.press('1');
      const t = await waitFor(async () => (await h.api(server, TOKEN, 'GET', `/api/matches/${id}/tags`)).json.tags[0], 'tag stored');
      assert.equal(t.start_ms, index.source_pts_ms[121]);
    } finally {
      await context.close();
    }
  });

  test('finding 10: agreement explains undefined kappa and lists only codes below 1', async () => {
    const m = await h.api(server, TOKEN, 'POST', '/api/matches', { name: 'All agree', video_path: 'clip.mp4' });
    for (const [analyst, code, start] of [['alice', 'attacking.pass.short', 1000], ['bob', 'attacking.pass.short', 1100],
      ['alice', 'attacking.pass.long', 4000], ['bob', 'attacking.pass.medium', 4050],
      ['alice', 'attacking.shot.open_play', 6000], ['bob', 'attacking.shot.open_play', 6100]]) {
      assert.equal((await h.api(server, TOKEN, 'POST', `/api/matches/${m.json.id}/tags`, { analyst, code, start_ms: start })).status, 201);
    }
    const { context, page } = await h.openUi(browser, server, TOKEN, 'alice', { matchId: m.json.id });
    try {
      await page.click('.tab[data-view="agreement"]');
      await page.click('#agreement-run');
      await page.waitForSelector('[data-testid="agreement-levels"]');
      // Level 1: every event is "attacking" for both: no variation, kappa undefined.
      assert.equal(await page.textContent('[data-key="level-1-kappa"]'), 'n/a');
      assert.match(await page.textContent('[data-testid="agreement-levels"]'), /all \d+ events agree/);
      const worst = await page.textContent('[data-testid="agreement-worst"]');
      assert.ok(!worst.includes('attacking.shot.open_play'), worst);
      assert.ok(worst.includes('attacking.pass.long') || worst.includes('attacking.pass.medium'), worst);
      // Start and end are edited as times, not raw milliseconds.
      await page.click('.tab[data-view="tag"]');
      await page.locator('[data-testid="lane-alice"] [data-testid="tag"]').first().click();
      assert.equal(await page.inputValue('#edit-start'), '00:01.000');
      const labels = await page.locator('#editor label').allTextContents();
      assert.ok(!labels.some((l) => l.trim() === 'Players'), `${labels}`);
    } finally {
      await context.close();
    }
  });

  test('finding 10: team colours from summary.json that look alike are replaced by a contrasting pair', async () => {
    fs.mkdirSync(path.join(media, 'kits'), { recursive: true });
    fs.copyFileSync(path.join(media, 'clip.mp4'), path.join(media, 'kits.mp4'));
    h.writeTracks(path.join(media, 'kits', 'tracks.csv'));
    fs.writeFileSync(path.join(media, 'kits', 'summary.json'), JSON.stringify({
      teams: { A: { color_bgr: [96, 128, 112] }, B: { color_bgr: [104, 122, 118] } },
    }));
    const m = await h.api(server, TOKEN, 'POST', '/api/matches', { name: 'Grey kits', video_path: 'kits.mp4' });
    const { context, page } = await h.openUi(browser, server, TOKEN, 'alice', { matchId: m.json.id });
    try {
      await page.waitForFunction(() => window.touchline.overlay.analysis !== null);
      const [a, b] = await page.evaluate(() => ['A', 'B'].map((t) => {
        const c = document.createElement('canvas').getContext('2d');
        c.fillStyle = window.touchline.overlay.colours[t];
        c.fillRect(0, 0, 1, 1);
        return Array.from(c.getImageData(0, 0, 1, 1).data.slice(0, 3));
      }));
      const dist = Math.hypot(a[0] - b[0], a[1] - b[1], a[2] - b[2]);
      assert.ok(dist > 150, `team colours ${a} and ${b} look alike`);
      assert.equal(await page.locator('[data-testid="kit-swatch"]').count(), 2);
    } finally {
      await context.close();
    }
  });
});

function rawGet(pathname, headers = {}) {
  const url = new URL(server.url);
  return new Promise((resolve, reject) => {
    const req = http.request({ host: url.hostname, port: url.port, path: pathname, method: 'GET', headers }, (res) => {
      let body = '';
      res.on('data', (d) => { body += d; });
      res.on('end', () => resolve({ status: res.statusCode, body }));
    });
    req.on('error', reject);
    req.end();
  });
}

describe('security', () => {
  test('requests without the token are refused', async () => {
    for (const p of ['/api/matches', `/api/matches/${matchId}/tags`, '/media/clip.mp4', `/api/matches/${matchId}/tracks`]) {
      const r = await rawGet(p);
      assert.equal(r.status, 401, p);
      assert.match(JSON.parse(r.body).error, /token/);
    }
    const wrong = await rawGet('/api/matches', { Authorization: 'Bearer not-the-token-000000' });
    assert.equal(wrong.status, 401);
    // And from a page that has no token.
    const context = await browser.newContext();
    const page = await context.newPage();
    await page.goto(server.url);
    const status = await page.evaluate(async () => (await fetch('/api/matches')).status);
    assert.equal(status, 401);
    // The sign-in form says so for a wrong token.
    await page.fill('#sign-in-name', 'mallory');
    await page.fill('#sign-in-token', 'wrong-token-0123456789');
    await page.click('#sign-in-submit');
    await page.waitForSelector('#sign-in-error:has-text("refused")');
    await context.close();
    assert.equal((await tagsOf('alice')).length > 0, true);
    assert.equal(h.sqlite(db, "SELECT count(*) AS n FROM analysts WHERE name = 'mallory'")[0].n, 0);
  });

  test('path traversal is refused', async () => {
    const auth = { Authorization: `Bearer ${TOKEN}` };
    for (const p of ['/media/../secret.txt', '/media/%2e%2e/secret.txt', '/media/%2E%2E%2Fsecret.txt',
      '/media/clip%2f..%2f..%2fsecret.txt', `/media/${encodeURIComponent(path.join(dir, 'secret.txt'))}`,
      '/media//etc/passwd', '/../secret.txt', '/%2e%2e/%2e%2e/etc/passwd']) {
      const r = await rawGet(p, auth);
      assert.ok(r.status === 403 || r.status === 400, `${p} -> ${r.status}`);
      assert.ok(!r.body.includes('TOP-SECRET') && !r.body.includes('root:'), p);
      assert.ok(JSON.parse(r.body).error, p);
    }
  });

  test('video is served with byte ranges', async () => {
    const size = fs.statSync(path.join(media, 'clip.mp4')).size;
    const auth = { Authorization: `Bearer ${TOKEN}` };
    const part = await rawGet('/media/clip.mp4', { ...auth, Range: 'bytes=100-199' });
    assert.equal(part.status, 206);
    const bad = await rawGet('/media/clip.mp4', { ...auth, Range: `bytes=${size}-` });
    assert.equal(bad.status, 416);
  });
});
