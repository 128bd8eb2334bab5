// Full-match check of the web UI (issue 11): a generated 90-minute
// low-resolution video with the 3,620 events of Metrica Sample Game 3
// imported, served by `touchline serve`; measures API latency (p50/p99) and
// page interaction times in headless Chromium. A bench script, not a test:
//   TOUCHLINE_BIN=build/src/touchline/exe/touchline node bench/full_match_ui.mjs [WORK_DIR]
// WORK_DIR (default build/bench-full-match) caches the 90 min video between runs.
import { spawnSync } from 'node:child_process';
import fs from 'node:fs';
import path from 'node:path';
import * as h from '../web/test/helpers.mjs';

const TOKEN = 'bench-token-0123456789abcdef';
const MINUTES = 90;
const FPS = 25;
const work = path.resolve(process.argv[2] || 'build/bench-full-match');
const events = path.resolve('../shared/data/metrica-events/data/Sample_Game_3/Sample_Game_3_events.json');
fs.mkdirSync(path.join(work, 'media'), { recursive: true });
const video = path.join(work, 'media', 'full.mp4');
if (!fs.existsSync(video)) {
  const t0 = Date.now();
  // 320x180, 25 fps, broadcast-like GOP of 250 frames (10 s), a frame counter drawn on each frame.
  const font = '/usr/share/fonts/truetype/dejavu/DejaVuSans.ttf';
  const vf = fs.existsSync(font) ? `drawtext=fontfile=${font}:text='%{frame_num}':x=10:y=10:fontsize=20:fontcolor=white` : 'null';
  const r = spawnSync('ffmpeg', ['-hide_banner', '-loglevel', 'error', '-y', '-f', 'lavfi', '-i',
    `testsrc2=s=320x180:r=${FPS}:d=${MINUTES * 60}`, '-vf', vf, '-c:v', 'libx264', '-preset', 'ultrafast',
    '-g', '250', '-pix_fmt', 'yuv420p', '-movflags', '+faststart', video], { encoding: 'utf8' });
  if (r.status !== 0) throw new Error(r.stderr);
  console.error(`video: ${((Date.now() - t0) / 1000).toFixed(1)} s to encode`);
}
const db = path.join(work, `tags-${process.pid}.db`);
const bin = h.touchlineBinary();
const run = (...args) => {
  const r = spawnSync(bin, args, { encoding: 'utf8' });
  if (r.status !== 0) throw new Error(`${args.join(' ')}: ${r.stderr}`);
  return r.stdout;
};
run('tags', 'match', 'add', '--db', db, '--id', 'Metrica game 3', '--video', 'full.mp4', '--fps', String(FPS));
const imported = JSON.parse(run('tags', 'import', '--db', db, '--match', 'Metrica game 3', '--format', 'metrica-json', '--file', events));

const server = await h.startServer({ db, media: path.join(work, 'media'), token: TOKEN });
const stats = (xs) => {
  const s = [...xs].sort((a, b) => a - b);
  const q = (p) => s[Math.min(s.length - 1, Math.ceil(p * s.length) - 1)];
  return { n: s.length, p50: q(0.5), p99: q(0.99), max: s[s.length - 1] };
};
const timed = async (fn) => { const t = performance.now(); const r = await fn(); return [performance.now() - t, r]; };
const out = { imported: imported.imported, api: {}, page: {} };
// Steps timed inside the page (no DevTools round trip): a keydown event to
// the requestVideoFrameCallback that presents the new frame.
const inPageSteps = (page) => page.evaluate(async () => {
  const app = window.touchline;
  const times = [];
  for (let i = 0; i < 60; ++i) {
    const key = i < 30 ? 'ArrowRight' : 'ArrowLeft';
    const want = app.player.frame + (i < 30 ? 1 : -1);
    const t = performance.now();
    document.dispatchEvent(new KeyboardEvent('keydown', { key, bubbles: true }));
    await new Promise((resolve) => {
      const check = () => (app.player.frame === want ? resolve() : app.player.video.requestVideoFrameCallback(check));
      check();
    });
    times.push(performance.now() - t);
  }
  return times;
});
try {
  const match = (await h.api(server, TOKEN, 'GET', '/api/matches')).json.matches[0];
  const id = match.id;
  const tags = (await h.api(server, TOKEN, 'GET', `/api/matches/${id}/tags`)).json.tags;
  const rev = (await h.api(server, TOKEN, 'GET', '/api/status')).json.revision;
  const routes = {
    'GET tags (all)': () => h.api(server, TOKEN, 'GET', `/api/matches/${id}/tags`),
    'GET tags (1 min window)': () => h.api(server, TOKEN, 'GET', `/api/matches/${id}/tags?from_ms=2700000&to_ms=2760000`),
    'GET changes (poll)': () => h.api(server, TOKEN, 'GET', `/api/matches/${id}/changes?since=${rev}`),
    'GET query (passes)': () => h.api(server, TOKEN, 'GET', `/api/matches/${id}/query?where=${encodeURIComponent('code ^= attacking.pass')}`),
    'PATCH tag (qualifier)': (i) => h.api(server, TOKEN, 'PATCH', `/api/tags/${tags[i % tags.length].id}`, { analyst: 'bench', qualifiers: { outcome: i % 2 ? 'success' : 'failure' } }),
  };
  for (const [name, fn] of Object.entries(routes)) {
    const times = [];
    for (let i = 0; i < 200; ++i) {
      const [ms, r] = await timed(() => fn(i));
      if (r.status !== 200) throw new Error(`${name}: ${r.status} ${r.text}`);
      times.push(ms);
    }
    out.api[name] = stats(times);
  }

  const browser = await h.launchBrowser();
  try {
    const context = await browser.newContext({ viewport: { width: 1280, height: 720 } });
    const page = await context.newPage();
    const url = new URL(server.url);
    url.searchParams.set('token', TOKEN);
    url.searchParams.set('match', id);
    const [open] = await timed(async () => {
      await page.goto(url.href);
      await page.fill('#sign-in-name', 'bench');
      await page.click('#sign-in-submit');
      await page.waitForFunction((m) => document.body.dataset.matchReady === String(m), id, { timeout: 60000 });
    });
    out.page['sign in to match on screen (3,620 tags, timeline fit)'] = { ms: open };
    await h.waitForVideo(page);
    const inPage = (fn, arg) => page.evaluate(fn, arg);
    // Timeline renders: each window size, then back to fit.
    for (const w of ['60', '300', 'fit']) {
      const ms = await inPage(async (value) => {
        const t = performance.now();
        const sel = document.getElementById('timeline-window');
        sel.value = value;
        sel.dispatchEvent(new Event('change'));
        await new Promise((r) => requestAnimationFrame(() => r()));
        return performance.now() - t;
      }, w);
      out.page[`timeline window -> ${w} (render + next frame)`] = { ms };
    }
    // Seek-bar jumps to the middle of each half, then frame steps there.
    const seekTimes = [];
    for (const target of [900000, 2700000, 4500000, 5000000]) {
      seekTimes.push(await inPage(async (ms) => {
        const app = window.touchline;
        const t = performance.now();
        const frame = app.clock.frameAt(ms);
        app.player.seekToFrame(frame);
        await new Promise((resolve) => {
          const check = () => (app.player.frame === frame ? resolve() : requestAnimationFrame(check));
          check();
        });
        return performance.now() - t;
      }, target));
    }
    out.page['jump to a time (seek until the frame is on screen)'] = stats(seekTimes);
    const stepTimes = [];
    for (let i = 0; i < 60; ++i) {
      const f = await inPage(() => window.touchline.player.frame);
      const [ms] = await timed(async () => {
        await page.keyboard.press(i < 30 ? 'ArrowRight' : 'ArrowLeft');
        await page.waitForFunction((x) => window.touchline.player.frame === x &&
          document.getElementById('frame-number').textContent === String(x), i < 30 ? f + 1 : f - 1);
      });
      stepTimes.push(ms);
    }
    out.page['frame step (key press to frame on screen)'] = stats(stepTimes);
    out.page['frame step in the page (keydown to frame presented)'] = stats(await inPageSteps(page));
    const tagTimes = [];
    for (let i = 0; i < 10; ++i) {
      const n = await inPage(() => window.touchline.tags.size);
      const [ms] = await timed(async () => {
        await page.keyboard.press('1');
        await page.waitForFunction((k) => window.touchline.tags.size === k + 1, n);
      });
      tagTimes.push(ms);
      await page.keyboard.press('ArrowRight');
    }
    out.page['hotkey to tag stored and drawn'] = stats(tagTimes);
    await page.click('.tab[data-view="query"]');
    await page.fill('#query-text', 'code ^= attacking.pass');
    const [q] = await timed(async () => {
      await page.click('#query-run');
      await page.waitForFunction(() => /^[1-9]\d* hits?$/.test(document.getElementById('query-status').textContent) ||
        document.getElementById('query-error').textContent);
    });
    out.page['query of all passes listed'] = { ms: q, hits: await page.textContent('#query-status'),
      error: await page.textContent('#query-error') };
    await context.close();

    // The same with the seek-friendly proxy (keyframe every 5 frames).
    const [proxyMs, proxyOut] = await timed(async () => run('tags', 'match', 'set-video', '--db', db, '--id', 'Metrica game 3',
      '--video', 'full.mp4', '--media', path.join(work, 'media'), '--proxy'));
    out.page['make the seek proxy (tags match set-video --proxy; reused when up to date)'] = { ms: proxyMs, ...JSON.parse(proxyOut) };
    const c2 = await browser.newContext({ viewport: { width: 1280, height: 720 } });
    const p2 = await c2.newPage();
    await p2.goto(url.href);
    await p2.fill('#sign-in-name', 'bench');
    await p2.click('#sign-in-submit');
    await p2.waitForFunction((m) => document.body.dataset.matchReady === String(m), id, { timeout: 60000 });
    await h.waitForVideo(p2);
    if (!(await p2.evaluate(() => document.getElementById('video').currentSrc)).includes('.proxy.mp4')) throw new Error('proxy not used');
    const jumps = [];
    for (const target of [900000, 2700000, 4500000, 5000000]) {
      jumps.push(await p2.evaluate(async (ms) => {
        const app = window.touchline;
        const t = performance.now();
        const frame = app.clock.frameAt(ms);
        app.player.seekToFrame(frame);
        await new Promise((resolve) => {
          const check = () => (app.player.frame === frame ? resolve() : requestAnimationFrame(check));
          check();
        });
        return performance.now() - t;
      }, target));
    }
    out.page['with proxy: jump to a time'] = stats(jumps);
    const steps = [];
    for (let i = 0; i < 60; ++i) {
      const f = await p2.evaluate(() => window.touchline.player.frame);
      const [ms] = await timed(async () => {
        await p2.keyboard.press(i < 30 ? 'ArrowRight' : 'ArrowLeft');
        await p2.waitForFunction((x) => window.touchline.player.frame === x &&
          document.getElementById('frame-number').textContent === String(x), i < 30 ? f + 1 : f - 1);
      });
      steps.push(ms);
    }
    out.page['with proxy: frame step (key press to frame on screen)'] = stats(steps);
    out.page['with proxy: frame step in the page (keydown to frame presented)'] = stats(await inPageSteps(p2));
    await c2.close();
  } finally {
    await browser.close();
  }
} finally {
  await server.stop();
  fs.rmSync(db, { force: true });
  for (const ext of ['-wal', '-shm']) fs.rmSync(db + ext, { force: true });
}
console.log(JSON.stringify(out, null, 2));
