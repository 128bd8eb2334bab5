// Test fixtures for the browser tests: a generated match video with a frame
// counter, a tracks.csv whose boxes move by a known amount every frame and a
// pose.csv whose skeleton moves with them, a running `touchline serve` on a
// free port with a fresh database, and Chromium (Debian's /usr/bin/chromium, never a downloaded browser) driven by
// playwright-core.
import { spawn, spawnSync } from 'node:child_process';
import fs from 'node:fs';
import os from 'node:os';
import path from 'node:path';
import { chromium } from 'playwright-core';

export const FPS = 25;
export const FRAMES = 200;  // 8 s.
export const WIDTH = 640;
export const HEIGHT = 360;
export const CHROMIUM = process.env.TOUCHLINE_CHROMIUM || '/usr/bin/chromium';

export function touchlineBinary() {
  const bin = process.env.TOUCHLINE_BIN;
  if (!bin || !fs.existsSync(bin)) {
    throw new Error(`TOUCHLINE_BIN must name the built touchline binary (got '${bin}'); run through ctest`);
  }
  return bin;
}

export function webDir() {
  return process.env.TOUCHLINE_WEB_DIR || path.resolve(path.dirname(new URL(import.meta.url).pathname), '..');
}

export function tempDir(prefix) {
  return fs.mkdtempSync(path.join(os.tmpdir(), `touchline-${prefix}-`));
}

// The box of track 7 in frame n: it moves 3 px right per frame, so the
// overlay of a wrong frame lands visibly elsewhere.
export function boxOfFrame(n) {
  return { x: 40 + 3 * n, y: 120, w: 60, h: 120 };
}

// H.264 at exactly FPS with a keyframe every 10 frames, dark green (so the
// overlay's colours stand out) with the frame number drawn on each frame.
export function makeVideo(file) {
  const fonts = ['/usr/share/fonts/truetype/dejavu/DejaVuSans-Bold.ttf', '/usr/share/fonts/truetype/dejavu/DejaVuSans.ttf'];
  const font = fonts.find((f) => fs.existsSync(f));
  const filters = font
    ? `drawtext=fontfile=${font}:text='%{frame_num}':x=w-tw-20:y=20:fontsize=48:fontcolor=white`
    : 'null';
  const args = ['-hide_banner', '-loglevel', 'error', '-y', '-f', 'lavfi',
    '-i', `color=c=0x1f5f35:s=${WIDTH}x${HEIGHT}:r=${FPS}:d=${FRAMES / FPS}`,
    '-vf', filters, '-c:v', 'libx264', '-pix_fmt', 'yuv420p', '-g', '10', '-preset', 'veryfast',
    '-movflags', '+faststart', file];
  const r = spawnSync('ffmpeg', args, { encoding: 'utf8' });
  if (r.status !== 0) throw new Error(`ffmpeg failed: ${r.stderr}`);
}

export function writeTracks(file) {
  const lines = ['frame,time_ms,track_id,role,team,bbox_x_px,bbox_y_px,bbox_w_px,bbox_h_px,foot_x_px,foot_y_px,x_m,y_m,speed_mps,visible,interpolated,confidence'];
  for (let n = 0; n < FRAMES; ++n) {
    const t = (n * 1000) / FPS;
    const b = boxOfFrame(n);
    lines.push(`${n},${t},7,player,A,${b.x},${b.y},${b.w},${b.h},${b.x + b.w / 2},${b.y + b.h},${20 + n * 0.1},30,2.5,1,0,0.9`);
    lines.push(`${n},${t},9,player,B,300,250,50,80,325,330,70,40,1.0,1,0,0.8`);
  }
  fs.writeFileSync(file, `${lines.join('\n')}\n`);
}

// COCO-17 keypoint order (src/touchline/pose/keypoints.h), as in pose.csv's columns.
export const COCO_KEYPOINTS = ['nose', 'left_eye', 'right_eye', 'left_ear', 'right_ear',
  'left_shoulder', 'right_shoulder', 'left_elbow', 'right_elbow', 'left_wrist', 'right_wrist',
  'left_hip', 'right_hip', 'left_knee', 'right_knee', 'left_ankle', 'right_ankle'];

// Track 7's pose in frame n: a standing figure inside boxOfFrame(n), so it
// moves with the box. Keypoint index -> [x, y, score]. The left wrist is
// below the 0.3 drawing threshold, so the left forearm must not be drawn.
export function poseOfFrame(n) {
  const { x, y } = boxOfFrame(n);
  const at = {
    nose: [30, 10], left_eye: [27, 8], right_eye: [33, 8], left_ear: [24, 10], right_ear: [36, 10],
    left_shoulder: [15, 30], right_shoulder: [45, 30], left_elbow: [10, 50], right_elbow: [50, 50],
    left_wrist: [8, 68], right_wrist: [52, 68], left_hip: [20, 70], right_hip: [40, 70],
    left_knee: [20, 90], right_knee: [40, 90], left_ankle: [20, 115], right_ankle: [40, 115],
  };
  return COCO_KEYPOINTS.map((k) => [x + at[k][0], y + at[k][1], k === 'left_wrist' ? 0.2 : 0.9]);
}

// Track 9's pose (its box is fixed at 300,250 50x80): only the shoulders are
// seen, so the one limb drawn is the horizontal shoulder line at y = 265,
// x 310..340; the pose is unreliable (too small), so that line is dashed.
export function unreliablePose() {
  return COCO_KEYPOINTS.map((k) => {
    if (k === 'left_shoulder') return [310, 265, 0.9];
    if (k === 'right_shoulder') return [340, 265, 0.9];
    return [0, 0, 0];
  });
}

// pose.csv (doc/formats.md) for every frame: track 7 reliable, track 9 not.
export function writePose(file) {
  const header = ['frame', 'time_ms', 'track_id', 'box_x_px', 'box_y_px', 'box_w_px', 'box_h_px', 'score', 'reliable'];
  for (const k of COCO_KEYPOINTS) header.push(`${k}_x_px`, `${k}_y_px`, `${k}_score`);
  const lines = [header.join(',')];
  for (let n = 0; n < FRAMES; ++n) {
    const t = (n * 1000) / FPS;
    const b = boxOfFrame(n);
    lines.push([n, t, 7, b.x, b.y, b.w, b.h, 0.9, 1, ...poseOfFrame(n).flat()].join(','));
    lines.push([n, t, 9, 300, 250, 50, 80, 0.9, 0, ...unreliablePose().flat()].join(','));
  }
  fs.writeFileSync(file, `${lines.join('\n')}\n`);
}

// Starts `touchline serve` and resolves once it prints its URL.
export async function startServer({ db, media, token, extraArgs = [] }) {
  const args = ['serve', '--db', db, '--port', '0', '--web', webDir(), '--token', token];
  if (media) args.push('--media', media);
  args.push(...extraArgs);
  const child = spawn(touchlineBinary(), args, { stdio: ['ignore', 'pipe', 'pipe'] });
  let stderr = '';
  const url = await new Promise((resolve, reject) => {
    const timer = setTimeout(() => reject(new Error(`serve did not start: ${stderr}`)), 15000);
    child.stderr.on('data', (d) => {
      stderr += d;
      const m = stderr.match(/listening on (http:\/\/[^\s]+\/)/);
      if (m) { clearTimeout(timer); resolve(m[1]); }
    });
    child.on('exit', (code) => { clearTimeout(timer); reject(new Error(`serve exited ${code}: ${stderr}`)); });
  });
  return {
    url,
    child,
    get stderr() { return stderr; },
    async stop() {
      if (child.exitCode !== null) return;
      const exited = new Promise((r) => child.once('exit', r));
      child.kill('SIGTERM');
      await exited;
    },
  };
}

export async function api(server, token, method, route, body) {
  const res = await fetch(new URL(route, server.url), {
    method,
    headers: { Authorization: `Bearer ${token}`, ...(body ? { 'Content-Type': 'application/json' } : {}) },
    body: body ? JSON.stringify(body) : undefined,
  });
  const text = await res.text();
  let json = null;
  try { json = JSON.parse(text); } catch { /* not JSON */ }
  return { status: res.status, json, text, headers: res.headers };
}

export async function launchBrowser() {
  if (!fs.existsSync(CHROMIUM)) throw new Error(`${CHROMIUM} is missing: run scripts/setup.sh (Debian package chromium)`);
  // launch() starts Chromium on a fresh temporary profile (Playwright refuses
  // an explicit --user-data-dir here), so no state leaks between runs.
  return chromium.launch({
    executablePath: CHROMIUM,
    headless: true,
    args: ['--headless', '--no-sandbox', '--disable-gpu', '--disable-quic', '--no-first-run',
      '--disable-background-networking', '--disable-component-update', '--disable-sync',
      '--autoplay-policy=no-user-gesture-required'],
  });
}

// Opens the UI signed in as `name` (token from the URL, as printed by serve).
export async function openUi(browser, server, token, name, { matchId, deviceScaleFactor = 1 } = {}) {
  const context = await browser.newContext({ viewport: { width: 1400, height: 900 }, deviceScaleFactor });
  const page = await context.newPage();
  page.on('pageerror', (e) => { throw e; });
  const url = new URL(server.url);
  url.searchParams.set('token', token);
  if (matchId) url.searchParams.set('match', matchId);
  await page.goto(url.href);
  await page.fill('#sign-in-name', name);
  await page.click('#sign-in-submit');
  await page.waitForSelector('#code-buttons .code-btn');
  await waitForVideo(page);
  return { context, page };
}

export async function waitForVideo(page) {
  await page.waitForFunction(() => {
    const v = document.getElementById('video');
    return v && v.readyState >= 2 && v.videoWidth > 0;
  }, null, { timeout: 20000 });
}

// Seeks to frame n with the player and waits until that frame is on screen.
export async function seekToFrame(page, n) {
  await page.evaluate((frame) => window.touchline.player.seekToFrame(frame), n);
  try {
    await page.waitForFunction((frame) => window.touchline.player.frame === frame &&
      document.getElementById('frame-number').textContent === String(frame), n, { timeout: 10000 });
  } catch (e) {
    // Say where the player and the video element were, for a failure that
    // does not reproduce.
    const state = await page.evaluate(() => {
      const p = window.touchline.player;
      const v = p.video;
      return { frame: p.frame, targetFrame: p.targetFrame, mediaTimeMs: p.mediaTimeMs, shown: document.getElementById('frame-number').textContent,
        currentTime: v.currentTime, seeking: v.seeking, paused: v.paused, readyState: v.readyState, networkState: v.networkState,
        src: v.currentSrc, clock: [p.clock.source, p.clock.fps] };
    }).catch((err) => String(err));
    throw new Error(`seekToFrame(${n}): ${e.message}; player state ${JSON.stringify(state)}`);
  }
}

// RGB of screen pixels (page coordinates) in one screenshot, decoded by the
// browser itself so that the tests need no PNG library.
export async function pixelsAt(page, points) {
  const png = await page.screenshot();
  const decoder = await page.context().newPage();
  try {
    return await decoder.evaluate(async ({ data, pts }) => {
      const img = new Image();
      img.src = `data:image/png;base64,${data}`;
      await img.decode();
      const c = document.createElement('canvas');
      c.width = img.width;
      c.height = img.height;
      const ctx = c.getContext('2d');
      ctx.drawImage(img, 0, 0);
      return pts.map(([x, y]) => Array.from(ctx.getImageData(Math.round(x), Math.round(y), 1, 1).data.slice(0, 3)));
    }, { data: png.toString('base64'), pts: points });
  } finally {
    await decoder.close();
  }
}

// Page coordinates of a point given in video pixels.
export async function videoToPage(page, x, y) {
  return page.evaluate(([vx, vy]) => {
    const v = document.getElementById('video');
    const r = v.getBoundingClientRect();
    return [r.left + (vx / v.videoWidth) * r.width, r.top + (vy / v.videoHeight) * r.height];
  }, [x, y]);
}

export function sqlite(db, sql) {
  const r = spawnSync('sqlite3', ['-json', db, sql], { encoding: 'utf8' });
  if (r.status !== 0) throw new Error(`sqlite3 failed: ${r.stderr}`);
  return r.stdout.trim() ? JSON.parse(r.stdout) : [];
}
