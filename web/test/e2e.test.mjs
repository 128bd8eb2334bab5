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
      await page.waitForSelector('#code-buttons .code-btn');
      await page.waitForFunction((n) => window.touchline.tags.size === n, total);
      assert.equal(await page.locator('[data-testid="lane-carol"] [data-testid="tag"]').count(), 3);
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
        q.playFrom = (i, single) => { window.clipLog.push([i, performance.now()]); orig(i, single); };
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
        assert.ok(Math.max(...inside) > end - 500, `clip ${i + 1} runs to ${end}: ${Math.max(...inside)}`);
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
