// Screenshot of the tagging screen over a real `touchline analyze` output:
// the overlay (boxes, ids, team colours; with --skeletons also the poses of
// pose.csv) on the match video and the radar beside it, at one frame. Copies
// the video and the analyze folder into a temporary media folder (nothing is
// written next to the inputs).
// With --zoom X,Y,W,H (video pixels) the picture is only that part of the
// video, at three times the screen's resolution (far-side players are small).
// With --events the analyze folder's events.json is imported first as the
// analyst `auto` (`tags import --format touchline-events`), so the timeline
// shows the detector's lane.
// usage: TOUCHLINE_BIN=build/src/touchline/exe/touchline \
//   node web/test/screenshot_analysis.mjs VIDEO ANALYZE_DIR OUT.png [FRAME] [--skeletons] [--events] [--zoom X,Y,W,H]
import { spawnSync } from 'node:child_process';
import fs from 'node:fs';
import path from 'node:path';
import * as h from './helpers.mjs';

const args = process.argv.slice(2);
const skeletons = args.includes('--skeletons');
const withEvents = args.includes('--events');
const zoomAt = args.indexOf('--zoom');
const zoom = zoomAt >= 0 ? (args[zoomAt + 1] || '').split(',').map(Number) : null;
const positional = args.filter((a, i) => a !== '--skeletons' && a !== '--events' && (zoomAt < 0 || (i !== zoomAt && i !== zoomAt + 1)));
const [video, analysis, outPng, frameArg] = positional;
if (!video || !analysis || !outPng || (zoom && (zoom.length !== 4 || !zoom.every((v) => Number.isFinite(v)) || zoom[2] <= 0 || zoom[3] <= 0))) {
  console.error('usage: node web/test/screenshot_analysis.mjs VIDEO ANALYZE_DIR OUT.png [FRAME] [--skeletons] [--events] [--zoom X,Y,W,H]');
  process.exit(2);
}
const required = [['video', video], ['analyze folder', path.join(analysis, 'tracks.csv')]];
if (skeletons) required.push(['pose.csv (touchline analyze --pose)', path.join(analysis, 'pose.csv')]);
if (withEvents) required.push(['events.json (touchline analyze or touchline events)', path.join(analysis, 'events.json')]);
for (const [what, p] of required) {
  if (!fs.existsSync(p)) {
    console.error(`error: ${what} not found: ${p}`);
    process.exit(1);
  }
}
const frame = Number(frameArg ?? 100);
const dir = h.tempDir('analysis-shot');
const media = path.join(dir, 'media');
const stem = path.basename(video, path.extname(video));
fs.mkdirSync(path.join(media, stem), { recursive: true });
fs.copyFileSync(video, path.join(media, path.basename(video)));
for (const f of fs.readdirSync(analysis)) {
  if (f.endsWith('.csv') || f.endsWith('.json')) fs.copyFileSync(path.join(analysis, f), path.join(media, stem, f));
}
const token = 'analysis-shot-0123456789ab';
const db = path.join(dir, 'tags.db');
if (withEvents) {
  for (const cmd of [['tags', 'match', 'add', '--db', db, '--id', stem, '--video', path.basename(video)],
    ['tags', 'import', '--db', db, '--match', stem, '--format', 'touchline-events', '--file', path.join(analysis, 'events.json')]]) {
    const r = spawnSync(h.touchlineBinary(), cmd, { encoding: 'utf8' });
    if (r.status !== 0) { console.error(`error: touchline ${cmd.join(' ')}: ${r.stderr}`); process.exit(1); }
    if (cmd[1] === 'import') console.log(r.stdout.trim());
  }
}
const server = await h.startServer({ db, media, token });
const match = withEvents
  ? (await h.api(server, token, 'GET', '/api/matches')).json.matches.find((m) => m.name === stem)
  : (await h.api(server, token, 'POST', '/api/matches', { name: stem, video_path: path.basename(video) })).json;
const browser = await h.launchBrowser();
try {
  const { page } = await h.openUi(browser, server, token, 'analyst', { matchId: match.id, deviceScaleFactor: zoom ? 3 : 1 });
  await page.setViewportSize({ width: 1400, height: 860 });
  await page.waitForFunction(() => window.touchline.overlay.analysis !== null);
  if (skeletons) await page.check('#layers input[data-layer="skeletons"]');
  await h.seekToFrame(page, frame);
  await page.waitForFunction((f) => document.getElementById('overlay').dataset.frame === String(f), frame);
  if (skeletons) {
    await page.waitForFunction((f) => document.getElementById('overlay').dataset.poseFrame === String(f), frame);
    console.log(`frame ${frame}: ${await page.evaluate(() => document.getElementById('overlay').dataset.poses)} poses drawn`);
  }
  await page.waitForTimeout(500);
  if (zoom) {
    const [x, y, w, hgt] = zoom;
    const clip = await page.evaluate(([zx, zy, zw, zh]) => {
      const v = document.getElementById('video');
      const r = v.getBoundingClientRect();
      const s = r.width / v.videoWidth;
      return { x: r.left + zx * s, y: r.top + zy * s, width: zw * s, height: zh * s };
    }, [x, y, w, hgt]);
    await page.screenshot({ path: outPng, clip });
  } else {
    await page.screenshot({ path: outPng });
  }
  console.log(outPng, fs.statSync(outPng).size);
} finally {
  await browser.close();
  await server.stop();
}
