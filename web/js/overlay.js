// Tracking overlays from `touchline analyze` outputs: boxes, ids and team
// colours drawn on a canvas over the video for the frame on screen (the
// frame whose PTS matches the presented media time), skeletons from pose.csv
// (`analyze --pose`) for the same frame, and a radar view of the same frame
// in pitch metres. Tracks are fetched in windows of CHUNK_MS, poses in
// windows of POSE_CHUNK_MS, so a full match never loads at once.
import { api } from './api.js';
import { createPitch } from './pitch.js';

const CHUNK_MS = 20000;
// A pose row is ~20 times the bytes of a tracks row (17 keypoints), so pose
// windows are shorter, the next one is fetched ahead while playing, and only
// the windows next to the playhead are kept.
const POSE_CHUNK_MS = 10000;
const POSE_PREFETCH_MS = 3000;
// Limbs and joints are drawn only between keypoints the model is at least
// this sure of (COCO-style visualisation threshold).
const MIN_KEYPOINT_SCORE = 0.3;
const DEFAULT_COLOURS = { A: '#e63946', B: '#3a86ff', referee: '#ffd60a', goalkeeper: '#2ec4b6', ball: '#ffffff', other: '#bbbbbb' };

// Kit colours closer than this (RGB distance) cannot tell the teams apart
// on screen (two grey-green shirts on grass): the fixed pair is used then.
const MIN_TEAM_COLOUR_DISTANCE = 120;

function rgbOf(info) {
  if (!info) return null;
  if (Array.isArray(info.color_bgr) && info.color_bgr.length === 3) {
    const [b, g, r] = info.color_bgr.map((v) => Math.max(0, Math.min(255, Math.round(v))));
    return [r, g, b];
  }
  const c = info.color || info.colour || info.rgb;
  if (typeof c === 'string' && /^#[0-9a-f]{6}$/i.test(c)) return [1, 3, 5].map((i) => parseInt(c.slice(i, i + 2), 16));
  if (Array.isArray(c) && c.length === 3) return c.map((v) => Math.max(0, Math.min(255, Math.round(v))));
  return null;
}

// Team colours from summary.json when it gives them: "color_bgr": [b, g, r]
// (what `touchline analyze` writes: the fitted shirt colour, so the boxes
// match annotated.mp4) or "color": "#rrggbb" | [r, g, b]. When the two
// teams' kit colours are too close to tell apart, the boxes use the fixed
// contrasting pair (A red, B blue, as analyze's annotated.mp4 and radar.mp4
// do then) and `kits` keeps the measured colours for a swatch.
export function teamColours(summary) {
  const colours = { ...DEFAULT_COLOURS };
  const kits = {};
  const teams = summary && summary.teams;
  if (teams && typeof teams === 'object') {
    for (const [name, info] of Object.entries(teams)) {
      const rgb = rgbOf(info);
      if (rgb) kits[name] = rgb;
    }
  }
  const a = kits.A;
  const b = kits.B;
  const alike = a && b && Math.hypot(a[0] - b[0], a[1] - b[1], a[2] - b[2]) < MIN_TEAM_COLOUR_DISTANCE;
  for (const [name, rgb] of Object.entries(kits)) {
    if (alike && (name === 'A' || name === 'B')) continue;
    colours[name] = `rgb(${rgb.join(',')})`;
  }
  Object.defineProperty(colours, 'kits', { value: kits, enumerable: false });
  Object.defineProperty(colours, 'replaced', { value: Boolean(alike), enumerable: false });
  return colours;
}

export function colourOf(obj, colours) {
  if (obj.role === 'ball') return colours.ball;
  if (obj.role === 'referee') return colours.referee;
  if (obj.team && colours[obj.team]) return colours[obj.team];
  if (obj.role === 'goalkeeper') return colours.goalkeeper;
  return colours.other;
}

export class Overlay {
  constructor(app) {
    this.app = app;
    this.canvas = document.getElementById('overlay');
    this.ctx = this.canvas.getContext('2d');
    this.layerInputs = [...document.querySelectorAll('#layers input[data-layer]')];
    this.layers = {};
    this.syncLayers();
    this.chunks = new Map();
    this.poseChunks = new Map();
    this.skeleton = null;  // Limb pairs from the pose answer (keypoints.h CocoSkeleton).
    this.hasPose = false;
    this.analysis = null;
    this.radarBox = document.getElementById('radar-box');
    this.radar = createPitch(document.getElementById('radar'));
    this.skeletonToggle = document.getElementById('skeletons-toggle');
    this.skeletonInput = this.skeletonToggle.querySelector('input');
    for (const input of this.layerInputs) {
      input.addEventListener('change', () => {
        this.syncLayers();
        this.draw(this.app.player.mediaTimeMs);
      });
    }
  }

  // From the checkboxes themselves: a reload may restore their state.
  syncLayers() {
    for (const input of this.layerInputs) this.layers[input.dataset.layer] = input.checked && !input.disabled;
  }

  setAnalysis(matchId, analysis) {
    this.matchId = matchId;
    this.analysis = analysis && analysis.available && analysis.frame_times_ms.length ? analysis : null;
    // New maps, not clear(): a window still in flight for the previous match
    // lands in the old map and is never drawn over this one.
    this.chunks = new Map();
    this.poseChunks = new Map();
    this.hasPose = Boolean(this.analysis && analysis.has_pose);
    this.skeletonToggle.hidden = !this.hasPose;
    this.skeletonInput.disabled = !this.hasPose;
    this.poseErrorShown = false;
    this.syncLayers();
    this.colours = teamColours(analysis && analysis.summary);
    this.renderKits();
    this.lastDrawn = null;
    this.draw(this.app.player.mediaTimeMs);
  }

  // Swatches of the measured kit colours beside the colour each team is drawn in.
  renderKits() {
    const box = document.getElementById('kits');
    box.replaceChildren();
    const kits = this.colours.kits || {};
    for (const team of ['A', 'B']) {
      if (!kits[team]) continue;
      const s = document.createElement('span');
      s.setAttribute('data-testid', 'kit-swatch');
      const kit = document.createElement('i');
      kit.className = 'kit-swatch';
      kit.style.background = `rgb(${kits[team].join(',')})`;
      const drawn = document.createElement('i');
      drawn.className = 'kit-swatch';
      drawn.style.background = this.colours[team];
      s.append(` ${team} kit`, kit, 'drawn', drawn);
      s.title = this.colours.replaced ? 'the two kits look alike: drawn in a contrasting pair' : 'drawn in the kit colour';
      box.appendChild(s);
    }
  }

  chunk(index) {
    const chunks = this.chunks;
    if (!chunks.has(index)) {
      const from = index * CHUNK_MS;
      const promise = api.tracks(this.matchId, from, from + CHUNK_MS - 0.001)
        .then((r) => { chunks.set(index, r.frames); this.draw(this.app.player.mediaTimeMs); })
        .catch(() => chunks.delete(index));
      chunks.set(index, promise);
    }
    const c = chunks.get(index);
    return Array.isArray(c) ? c : null;
  }

  // The pose frames of window `index` once loaded, else null (fetching).
  // A failed window stays failed (the error is shown once) instead of being
  // asked for again on every presented frame.
  poseChunk(index) {
    const chunks = this.poseChunks;
    if (!chunks.has(index)) {
      const from = index * POSE_CHUNK_MS;
      const promise = api.pose(this.matchId, from, from + POSE_CHUNK_MS - 0.001)
        .then((r) => {
          this.skeleton = r.skeleton;
          chunks.set(index, r.frames);
          if (chunks === this.poseChunks) this.draw(this.app.player.mediaTimeMs);
        })
        .catch((e) => {
          chunks.set(index, { error: e.message });
          if (chunks === this.poseChunks && !this.poseErrorShown) {
            this.poseErrorShown = true;
            this.app.toast(`skeletons: ${e.message}`, true);
          }
        });
      chunks.set(index, promise);
    }
    const c = chunks.get(index);
    return Array.isArray(c) ? c : null;
  }

  // The pose frame at tracking frame time frameTime (null while its window
  // loads or when pose.csv has no row for that frame), fetching the next
  // window ahead and dropping windows away from the playhead.
  poseFrameAt(frameTime) {
    const index = Math.floor(frameTime / POSE_CHUNK_MS);
    for (const k of this.poseChunks.keys()) {
      if (k < index - 1 || k > index + 1) this.poseChunks.delete(k);
    }
    if (frameTime >= (index + 1) * POSE_CHUNK_MS - POSE_PREFETCH_MS) this.poseChunk(index + 1);
    const frames = this.poseChunk(index);
    if (!frames) return null;
    return frames.find((f) => Math.abs(f.time_ms - frameTime) < 0.01) || null;
  }

  // Time of the tracking frame presented at media time tMs, or null when no
  // tracking frame lies that close (before the first, after the last).
  frameTimeAt(tMs) {
    const a = this.analysis;
    if (!a) return null;
    const clock = this.app.clock;
    const i = clock.frameAt(tMs);
    const frameTime = a.frame_times_ms[Math.min(i, a.frame_times_ms.length - 1)];
    if (Math.abs(frameTime - tMs) > clock.frameMs) return null;
    return frameTime;
  }

  // The tracking frame shown at media time tMs, or null.
  frameAt(tMs) {
    const frameTime = this.frameTimeAt(tMs);
    if (frameTime === null) return null;
    const frames = this.chunk(Math.floor(frameTime / CHUNK_MS));
    if (!frames) return null;
    return frames.find((f) => Math.abs(f.time_ms - frameTime) < 0.01) || null;
  }

  resize() {
    const v = this.app.player.video;
    if (v.videoWidth && (this.canvas.width !== v.videoWidth || this.canvas.height !== v.videoHeight)) {
      this.canvas.width = v.videoWidth;
      this.canvas.height = v.videoHeight;
    }
  }

  draw(tMs) {
    this.resize();
    const ctx = this.ctx;
    ctx.clearRect(0, 0, this.canvas.width, this.canvas.height);
    this.radarBox.hidden = !this.analysis || !this.layers.radar;
    this.radar.clear();
    const frame = this.frameAt(tMs);
    this.canvas.dataset.frame = frame ? String(frame.frame) : '';
    // Skeletons wait for the frame's tracks too: their colour is the track's.
    const poseFrame = frame && this.hasPose && this.layers.skeletons ? this.poseFrameAt(frame.time_ms) : null;
    const posesDrawn = poseFrame && this.skeleton ? this.drawSkeletons(poseFrame, frame) : 0;
    // What the browser tests wait for: set only once the skeletons are drawn.
    this.canvas.dataset.poseFrame = posesDrawn ? String(poseFrame.frame) : '';
    this.canvas.dataset.poses = String(posesDrawn);
    if (!frame) return;
    const lw = Math.max(2, this.canvas.width / 400);
    ctx.lineWidth = lw;
    ctx.font = `${Math.max(12, this.canvas.width / 80)}px system-ui, sans-serif`;
    for (const o of frame.objects) {
      const isBall = o.role === 'ball';
      if (isBall && !this.layers.ball) continue;
      const colour = colourOf(o, this.colours);
      const [x, y, w, h] = o.box;
      if (w > 0 && h > 0) {
        if (this.layers.boxes) {
          ctx.strokeStyle = colour;
          ctx.setLineDash(o.visible ? [] : [6, 4]);
          ctx.strokeRect(x, y, w, h);
        }
        if (this.layers.ids && !isBall) {
          const label = String(o.id);
          const tw = ctx.measureText(label).width + 6;
          const th = parseInt(ctx.font, 10) + 4;
          ctx.fillStyle = colour;
          ctx.fillRect(x, y - th, tw, th);
          ctx.fillStyle = '#000';
          ctx.fillText(label, x + 3, y - 4);
        }
      }
      if (this.layers.radar && o.x_m !== null && o.y_m !== null) {
        this.radar.dot(o.x_m, o.y_m, {
          r: isBall ? 0.9 : 1.9, fill: colour, label: isBall ? '' : String(o.id), testid: `radar-${o.id}`,
        });
      }
    }
    ctx.setLineDash([]);
  }

  // Limbs (between keypoints both at least MIN_KEYPOINT_SCORE) and joints of
  // every pose in the frame, in the colour of its track's box; poses too small
  // for trustworthy keypoints (reliable = false) thinner and dashed. A dark
  // edge under each line keeps a limb visible over a shirt of its own colour.
  // Joints and dashes shrink with the person's box, so that a 30 px far-side
  // player keeps a readable figure instead of a chain of dots.
  // Returns how many poses were drawn.
  drawSkeletons(poseFrame, trackFrame) {
    const ctx = this.ctx;
    const byId = new Map(trackFrame.objects.map((o) => [o.id, o]));
    const base = Math.max(2, this.canvas.width / 400);
    const seen = (k) => k && k[2] >= MIN_KEYPOINT_SCORE && Number.isFinite(k[0]) && Number.isFinite(k[1]);
    let drawn = 0;
    for (const pose of poseFrame.poses) {
      const track = pose.track_id === null ? null : byId.get(pose.track_id);
      const colour = track ? colourOf(track, this.colours) : this.colours.other;
      const kp = pose.keypoints;
      const width = pose.reliable ? base : Math.max(1, base * 0.6);
      const path = new Path2D();
      for (const [a, b] of this.skeleton) {
        if (!seen(kp[a]) || !seen(kp[b])) continue;
        path.moveTo(kp[a][0], kp[a][1]);
        path.lineTo(kp[b][0], kp[b][1]);
      }
      const h = pose.box[3] > 0 ? pose.box[3] : 100;
      const clamp = (v, lo, hi) => Math.min(hi, Math.max(lo, v));
      ctx.setLineDash(pose.reliable ? [] : [clamp(h / 10, 2, 4), clamp(h / 16, 1.5, 3)]);
      ctx.lineCap = 'butt';
      ctx.strokeStyle = 'rgba(0,0,0,0.55)';
      ctx.lineWidth = width + 2;
      ctx.stroke(path);
      ctx.strokeStyle = colour;
      ctx.lineWidth = width;
      ctx.stroke(path);
      ctx.setLineDash([]);
      const r = clamp(h / 40, 0.8, base * 1.1) * (pose.reliable ? 1 : 0.7);
      ctx.fillStyle = colour;
      ctx.strokeStyle = 'rgba(0,0,0,0.55)';
      ctx.lineWidth = Math.min(1, r / 2);
      for (const k of kp) {
        if (!seen(k)) continue;
        ctx.beginPath();
        ctx.arc(k[0], k[1], r, 0, 2 * Math.PI);
        ctx.fill();
        ctx.stroke();
      }
      drawn += 1;
    }
    return drawn;
  }
}
