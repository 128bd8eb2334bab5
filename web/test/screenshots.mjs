// Regenerates doc/screenshots/*.png: the main screens of the web UI on a
// generated clip (frame counter on green) with synthetic tracking of two
// teams, a referee and the ball, tagged by two analysts, at 1280x720 (the
// smallest screen the layout is made for).
// usage: TOUCHLINE_BIN=build/src/touchline/exe/touchline node web/test/screenshots.mjs
import fs from 'node:fs';
import path from 'node:path';
import * as h from './helpers.mjs';

const out = path.resolve(h.webDir(), '..', 'doc', 'screenshots');
fs.mkdirSync(out, { recursive: true });
const dir = h.tempDir('shots');
const media = path.join(dir, 'media');
fs.mkdirSync(path.join(media, 'clip'), { recursive: true });
h.makeVideo(path.join(media, 'clip.mp4'));

// A fake elevated camera: pitch metres to image pixels (640 x 360).
const toImage = (x, y) => [40 + x * 5.3, 60 + y * 4.0];
const lines = ['frame,time_ms,track_id,role,team,bbox_x_px,bbox_y_px,bbox_w_px,bbox_h_px,foot_x_px,foot_y_px,x_m,y_m,speed_mps,visible,interpolated,confidence'];
const formation = [[10, 34], [25, 12], [25, 28], [25, 40], [25, 56], [40, 20], [40, 34], [40, 48], [50, 14], [52, 34], [50, 54]];
for (let n = 0; n < h.FRAMES; ++n) {
  const t = (n * 1000) / h.FPS;
  const objects = [];
  formation.forEach(([x, y], i) => {
    objects.push([1 + i, i === 0 ? 'goalkeeper' : 'player', 'A', x + n * 0.04, y + Math.sin(n / 30 + i) * 1.5]);
    objects.push([20 + i, i === 0 ? 'goalkeeper' : 'player', 'B', 105 - x - 10 + n * 0.03, 68 - y + Math.cos(n / 25 + i)]);
  });
  objects.push([40, 'referee', '', 48 + n * 0.02, 30]);
  objects.push([50, 'ball', '', 45 + n * 0.08, 33 + Math.sin(n / 20) * 4]);
  for (const [id, role, team, x, y] of objects) {
    const [fx, fy] = toImage(x, y);
    const hgt = role === 'ball' ? 6 : 30;
    const w = role === 'ball' ? 6 : 12;
    lines.push(`${n},${t},${id},${role},${team},${fx - w / 2},${fy - hgt},${w},${hgt},${fx},${fy},${x},${y},3,1,0,0.9`);
  }
}
fs.writeFileSync(path.join(media, 'clip', 'tracks.csv'), `${lines.join('\n')}\n`);

const token = 'screens-0123456789abcdef';
const server = await h.startServer({ db: path.join(dir, 'tags.db'), media, token });
const match = (await h.api(server, token, 'POST', '/api/matches', { name: 'Demo: generated clip', video_path: 'clip.mp4' })).json;
const plan = [
  ['alice', 'attacking.pass.short', 1000], ['bob', 'attacking.pass.short', 1160],
  ['alice', 'attacking.pass.long', 3000], ['bob', 'attacking.pass.medium', 3080],
  ['alice', 'attacking.shot.open_play', 5000], ['bob', 'attacking.dribble.take_on', 5400, 6600],
  ['alice', 'attacking.pass.through_ball', 6400], ['bob', 'attacking.pass.through_ball', 6360],
];
for (const [analyst, code, start, end] of plan) {
  await h.api(server, token, 'POST', `/api/matches/${match.id}/tags`, { analyst, code, start_ms: start, end_ms: end ?? start });
}
const browser = await h.launchBrowser();
try {
  const signIn = await browser.newContext({ viewport: { width: 1280, height: 720 } });
  const p0 = await signIn.newPage();
  await p0.goto(server.url);
  await p0.fill('#sign-in-name', 'alice');
  await p0.waitForFunction(() => document.getElementById('sign-in').open);
  await p0.screenshot({ path: path.join(out, 'sign-in.png') });
  await signIn.close();

  const { page } = await h.openUi(browser, server, token, 'alice', { matchId: match.id });
  await page.setViewportSize({ width: 1280, height: 720 });
  await page.waitForFunction((id) => document.body.dataset.matchReady === String(id), match.id);
  await h.seekToFrame(page, 100);
  await page.keyboard.press('5');
  await page.waitForSelector('#editor:not([hidden])');
  await page.locator('#qualifiers select').first().selectOption({ index: 1 });
  const box = await page.locator('#mini-pitch svg').boundingBox();
  await page.mouse.click(box.x + (75 / 111) * box.width, box.y + (25 / 74) * box.height);
  await page.waitForSelector('[data-testid="location-dot"]');
  await page.waitForFunction(() => window.touchline.selectedTag() && window.touchline.selectedTag().x_m !== null);
  await page.click('#edit-history');
  await page.waitForSelector('#history li:has-text("update")');
  await page.evaluate(() => document.activeElement && document.activeElement.blur());
  await page.screenshot({ path: path.join(out, 'tagging-history.png') });
  await page.evaluate(() => { document.querySelector('.right').scrollTop = 0; });
  await page.screenshot({ path: path.join(out, 'tagging.png') });

  await page.click('.tab[data-view="agreement"]');
  await page.click('#agreement-run');
  await page.waitForSelector('[data-testid="agreement-levels"]');
  await page.screenshot({ path: path.join(out, 'agreement.png') });

  await page.click('.tab[data-view="query"]');
  await page.fill('#query-text', 'code ^= attacking.pass and analyst = bob');
  await page.click('#query-run');
  await page.waitForSelector('[data-testid="query-hit"]');
  await page.click('#query-play');
  await page.waitForFunction(() => document.getElementById('query-status').textContent.startsWith('playing clip 2'), null, { timeout: 15000 });
  await page.screenshot({ path: path.join(out, 'query.png') });
  await page.click('#query-stop');

  // A match with imported events and no video: empty player, timeline over its tags.
  const nv = (await h.api(server, token, 'POST', '/api/matches', { name: 'Imported events, no video' })).json;
  for (let i = 0; i < 60; ++i) {
    const code = ['attacking.pass.short', 'attacking.pass.long', 'attacking.dribble.carry', 'attacking.shot.open_play'][i % 4];
    await h.api(server, token, 'POST', `/api/matches/${nv.id}/tags`, { analyst: 'metrica', code, start_ms: 20000 + i * 88000, end_ms: 22000 + i * 88000 });
  }
  await page.click('.tab[data-view="tag"]');
  await page.waitForFunction(() => document.querySelector('#match-select option:nth-child(2)'));
  await page.selectOption('#match-select', String(nv.id));
  await page.waitForFunction((id) => document.body.dataset.matchReady === String(id), nv.id);
  await page.locator('[data-testid="lane-metrica"] [data-testid="tag"]').nth(30).click();
  await page.waitForSelector('#editor:not([hidden])');
  await page.screenshot({ path: path.join(out, 'no-video.png') });
} finally {
  await browser.close();
  await server.stop();
}
for (const f of fs.readdirSync(out)) console.log(f, fs.statSync(path.join(out, f)).size);
