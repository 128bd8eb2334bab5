#!/usr/bin/python3
"""Trains the pitch-landmark heatmap model (Touchline issue 12).

One command (from the repository root):
    /usr/bin/python3 train/pitch_landmarks/train.py --data ../shared/data/pitch-keypoints \
        --out train/pitch_landmarks/run --export models/pitch-landmarks/pitch_landmarks.onnx

Reads the YOLOv8-pose labels of the pitch-keypoints dataset (images stretched
to 640x640; each image is un-stretched to 16:9 before use), trains a small
encoder-decoder from scratch that outputs one heatmap per pitch keypoint at
output stride 4 (sigmoid, CenterNet-style focal loss on Gaussian targets),
checkpoints every epoch (rerunning the command resumes), chooses the epoch
with the best keypoint F1 on the valid split and exports it to ONNX.
"""
import argparse
import csv
import glob
import json
import math
import os
import random
import sys
import time

import cv2
import numpy as np
import torch
import torch.nn as nn
import torch.nn.functional as F

NUM_KP = 32
IN_W, IN_H = 384, 224  # Network input (about 16:9; divisible by 32).
STRIDE = 4
OUT_W, OUT_H = IN_W // STRIDE, IN_H // STRIDE
BASE_W, BASE_H = 640, 360  # Un-stretched size images are held at in memory.
SIGMA = 1.5  # Heatmap Gaussian sigma (output px).


def flip_permutation(coords):
    """Index permutation of a horizontal image flip: keypoint i at pitch (x, y)
    becomes the keypoint at (105 - x, y) (the pitch is symmetric about the
    halfway line, so the mirrored image is a view of the same pitch)."""
    perm = []
    for (x, y) in coords:
        target = (105.0 - x, y)
        best = min(range(len(coords)),
                   key=lambda j: (coords[j][0] - target[0]) ** 2 + (coords[j][1] - target[1]) ** 2)
        d = math.hypot(coords[best][0] - target[0], coords[best][1] - target[1])
        assert d < 0.05, f"no mirror keypoint for {x},{y}"
        perm.append(best)
    assert sorted(perm) == list(range(len(coords)))
    return perm


def read_coords(data_dir):
    coords = []
    with open(os.path.join(data_dir, "keypoint_pitch_coordinates_105x68.csv")) as f:
        for row in csv.DictReader(f):
            coords.append((float(row["x_m"]), float(row["y_m"])))
    assert len(coords) == NUM_KP
    return coords


def read_split(data_dir, split, coords):
    """Returns a list of (name, image BASE_WxBASE_H BGR, keypoints (32,3) in
    BASE px with v in {0,1}, ignore points (k,2) in BASE px)."""
    items = []
    world = np.array(coords, np.float64)
    for path in sorted(glob.glob(os.path.join(data_dir, split, "images", "*.jpg"))):
        name = os.path.basename(path)
        label = os.path.join(data_dir, split, "labels", name.rsplit(".", 1)[0] + ".txt")
        vals = [float(t) for t in open(label).read().split()]
        kp = np.array(vals[5:5 + 3 * NUM_KP], np.float64).reshape(NUM_KP, 3)
        kp[:, 0] *= BASE_W
        kp[:, 1] *= BASE_H
        vis = (kp[:, 2] > 0) & (kp[:, 0] >= 0) & (kp[:, 0] <= BASE_W) & (kp[:, 1] >= 0) & (kp[:, 1] <= BASE_H)
        kp[:, 2] = vis.astype(np.float64)
        # Keypoints the labeller left out that the labels' own homography puts
        # inside the image: occluded or skipped, so neither positive nor
        # negative there (ignored in the loss).
        ignore = []
        if vis.sum() >= 6:
            H, _ = cv2.findHomography(world[vis], kp[vis, :2], 0)
            if H is not None:
                proj = cv2.perspectiveTransform(world[None], H)[0]
                res = np.linalg.norm(proj[vis] - kp[vis, :2], axis=1).mean()
                if res < 6.0:
                    for i in np.where(~vis)[0]:
                        w = H[2] @ np.array([world[i, 0], world[i, 1], 1.0])
                        x, y = proj[i]
                        if w > 0 and -10 <= x <= BASE_W + 10 and -10 <= y <= BASE_H + 10:
                            ignore.append((x, y))
        img = cv2.resize(cv2.imread(path), (BASE_W, BASE_H), interpolation=cv2.INTER_AREA)
        items.append((name, img, kp.astype(np.float32), np.array(ignore, np.float32).reshape(-1, 2)))
    return items


def make_targets(kp, ignore, rng_sigma=SIGMA):
    """kp in output px (32,3); returns heatmap (32,OUT_H,OUT_W) and weight map
    (1,OUT_H,OUT_W) that is 0 around ignored points."""
    ys, xs = np.mgrid[0:OUT_H, 0:OUT_W].astype(np.float32)
    hm = np.zeros((NUM_KP, OUT_H, OUT_W), np.float32)
    for i in range(NUM_KP):
        if kp[i, 2] > 0:
            x, y = kp[i, 0], kp[i, 1]
            if -3 * rng_sigma <= x < OUT_W + 3 * rng_sigma and -3 * rng_sigma <= y < OUT_H + 3 * rng_sigma:
                g = np.exp(-((xs - x) ** 2 + (ys - y) ** 2) / (2 * rng_sigma ** 2))
                # The cell nearest a visible keypoint is the positive (value
                # 1: the focal loss counts cells >= 0.99 as positives); the
                # Gaussian is scaled, not moved, so the ratios of the
                # neighbours still carry the sub-cell position.
                if -0.5 <= x < OUT_W - 0.5 and -0.5 <= y < OUT_H - 0.5:
                    g /= g.max()
                hm[i] = g
    wt = np.ones((NUM_KP, OUT_H, OUT_W), np.float32)
    for (i, x, y) in ignore:
        wt[int(i)][((xs - x) ** 2 + (ys - y) ** 2) < (3.0 * rng_sigma) ** 2] = 0.0
    return hm, wt


def augment(img, kp, ignore_pts, ignore_idx, rng, perm, train):
    """Returns the network input (3,IN_H,IN_W float), keypoints in output px,
    ignored points (idx, x, y) in output px."""
    kp = kp.copy()
    ign = ignore_pts.copy()
    ign_idx = ignore_idx.copy()
    img = img.copy()
    if train and rng.random() < 0.5:
        img = img[:, ::-1].copy()
        kp[:, 0] = BASE_W - kp[:, 0]
        new = np.zeros_like(kp)
        for i in range(NUM_KP):
            new[perm[i]] = kp[i]
        kp = new
        if len(ign):
            ign[:, 0] = BASE_W - ign[:, 0]
            ign_idx = np.array([perm[i] for i in ign_idx], np.int64)
    # Similarity transform BASE -> IN: scale (zoom in up to 2.2x, out to 0.7x),
    # small rotation, translation.
    s = IN_W / BASE_W
    if train:
        zoom = math.exp(rng.uniform(math.log(0.7), math.log(2.2)))
        ang = rng.uniform(-6, 6)
        cx = rng.uniform(0.2, 0.8) * BASE_W if zoom > 1 else BASE_W / 2 + rng.uniform(-0.1, 0.1) * BASE_W
        cy = rng.uniform(0.25, 0.75) * BASE_H if zoom > 1 else BASE_H / 2 + rng.uniform(-0.1, 0.1) * BASE_H
        sy = rng.uniform(0.92, 1.08)  # Aspect jitter (sources' aspect is not exactly known).
    else:
        zoom, ang, cx, cy, sy = 1.0, 0.0, BASE_W / 2, BASE_H / 2, 1.0
    a = math.radians(ang)
    sc = s * zoom
    M = np.array([[sc * math.cos(a), -sc * math.sin(a), 0], [sc * sy * math.sin(a), sc * sy * math.cos(a), 0]], np.float64)
    c = M[:, :2] @ np.array([cx, cy])
    M[:, 2] = np.array([IN_W / 2, IN_H / 2]) - c
    border = cv2.BORDER_CONSTANT if not train or rng.random() < 0.5 else cv2.BORDER_REFLECT
    out = cv2.warpAffine(img, M, (IN_W, IN_H), flags=cv2.INTER_LINEAR, borderMode=border)
    pts = kp[:, :2] @ M[:, :2].T + M[:, 2]
    vis = (kp[:, 2] > 0) & (pts[:, 0] >= 0) & (pts[:, 0] < IN_W) & (pts[:, 1] >= 0) & (pts[:, 1] < IN_H)
    if border == cv2.BORDER_REFLECT:
        pass  # Reflected margins may show mirrored markings; targets stay on the true points only.
    if train:
        out = out.astype(np.float32)
        # Colour: brightness, contrast, saturation, hue shift.
        hsv = cv2.cvtColor(np.clip(out, 0, 255).astype(np.uint8), cv2.COLOR_BGR2HSV).astype(np.float32)
        hsv[..., 0] = (hsv[..., 0] + rng.uniform(-8, 8)) % 180
        hsv[..., 1] *= rng.uniform(0.6, 1.4)
        hsv[..., 2] *= rng.uniform(0.6, 1.4)
        out = cv2.cvtColor(np.clip(hsv, 0, 255).astype(np.uint8), cv2.COLOR_HSV2BGR).astype(np.float32)
        out = (out - out.mean()) * rng.uniform(0.75, 1.25) + out.mean()
        out = np.clip(out, 0, 255).astype(np.uint8)
        if rng.random() < 0.3:
            k = rng.choice([3, 5])
            out = cv2.GaussianBlur(out, (k, k), 0)
        if rng.random() < 0.5:
            q = int(rng.uniform(20, 90))
            ok, enc = cv2.imencode(".jpg", out, [cv2.IMWRITE_JPEG_QUALITY, q])
            out = cv2.imdecode(enc, cv2.IMREAD_COLOR)
        if rng.random() < 0.2:
            noise = np.random.default_rng(rng.randrange(1 << 30)).normal(0, rng.uniform(2, 8), out.shape)
            out = np.clip(out.astype(np.float32) + noise, 0, 255).astype(np.uint8)
    kp_out = np.zeros((NUM_KP, 3), np.float32)
    kp_out[:, :2] = (pts + 0.5) / STRIDE - 0.5
    kp_out[:, 2] = vis
    ign_out = []
    if len(ign):
        ip = ign @ M[:, :2].T + M[:, 2]
        for j in range(len(ign)):
            ign_out.append((ign_idx[j], (ip[j, 0] + 0.5) / STRIDE - 0.5, (ip[j, 1] + 0.5) / STRIDE - 0.5))
    x = preprocess(out)
    return x, kp_out, ign_out


def preprocess(bgr):
    """BGR uint8 IN_HxIN_W -> (3,H,W) float32, RGB scaled to [0,1] then
    normalised (mean 0.5, std 0.25). The C++ side does the same."""
    rgb = bgr[:, :, ::-1].astype(np.float32) / 255.0
    return ((rgb - 0.5) / 0.25).transpose(2, 0, 1).copy()


def conv_bn(cin, cout, k=3, s=1, d=1):
    return nn.Sequential(nn.Conv2d(cin, cout, k, s, padding=d * (k // 2), dilation=d, bias=False),
                         nn.BatchNorm2d(cout), nn.ReLU(inplace=True))


class Block(nn.Module):
    """Residual block: 3x3 conv, 3x3 conv (optionally dilated)."""

    def __init__(self, c, d=1):
        super().__init__()
        self.a = conv_bn(c, c, 3, 1, d)
        self.b = nn.Sequential(nn.Conv2d(c, c, 3, 1, padding=d, dilation=d, bias=False), nn.BatchNorm2d(c))

    def forward(self, x):
        return F.relu(x + self.b(self.a(x)))


class PitchLandmarkNet(nn.Module):
    """Compact U-shaped encoder-decoder: stride-32 encoder (with dilated
    blocks for context: which box, which side), top-down fusion back to
    stride 4, one sigmoid heatmap per keypoint."""

    def __init__(self, widths=(16, 32, 64, 96, 128)):
        super().__init__()
        w1, w2, w3, w4, w5 = widths
        self.stem = conv_bn(3, w1, 3, 2)                                            # /2
        self.s2 = conv_bn(w1, w2, 3, 2)                                             # /4
        self.s3 = nn.Sequential(conv_bn(w2, w3, 3, 2), Block(w3))                   # /8
        self.s4 = nn.Sequential(conv_bn(w3, w4, 3, 2), Block(w4), Block(w4, 2))     # /16
        self.s5 = nn.Sequential(conv_bn(w4, w5, 3, 2), Block(w5, 1), Block(w5, 2))  # /32
        dw = 64
        self.l5 = conv_bn(w5, dw, 1)
        self.l4 = conv_bn(w4, dw, 1)
        self.l3 = conv_bn(w3, dw, 1)
        self.f4 = conv_bn(dw, dw)
        self.f3 = conv_bn(dw, dw)
        hw = 32  # Stride-4 width: the full-resolution part is the costly one.
        self.r3 = conv_bn(dw, hw, 1)
        self.l2 = conv_bn(w2, hw, 1)
        self.f2 = conv_bn(hw, hw)
        self.head = nn.Conv2d(hw, NUM_KP, 1)
        nn.init.constant_(self.head.bias, -4.6)  # Prior 0.01 (focal-loss init).

    def forward(self, x):
        x2 = self.s2(self.stem(x))
        x3 = self.s3(x2)
        x4 = self.s4(x3)
        x5 = self.s5(x4)
        up = lambda t: F.interpolate(t, scale_factor=2.0, mode="nearest")
        p = self.l5(x5)
        p = self.f4(up(p) + self.l4(x4))
        p = self.f3(up(p) + self.l3(x3))
        p = self.f2(up(self.r3(p)) + self.l2(x2))
        return torch.sigmoid(self.head(p))


def focal_loss(pred, gt, wt):
    """CenterNet penalty-reduced focal loss (Law & Deng 2018; Zhou et al.
    2019), normalised by the number of positives."""
    pred = pred.clamp(1e-4, 1 - 1e-4)
    pos = gt.ge(0.99).float()
    neg = (1 - pos) * wt
    pos_loss = torch.log(pred) * (1 - pred) ** 2 * pos
    neg_loss = torch.log(1 - pred) * pred ** 2 * (1 - gt) ** 4 * neg
    n = pos.sum().clamp(min=1)
    return -(pos_loss.sum() + neg_loss.sum()) / n


def decode(hm, thresh):
    """Heatmaps (32,H,W) numpy -> list of (x, y, conf) in output px or None:
    the maximum with a 3x3 weighted-centroid refinement. The C++ decoder
    (calib/pitch_landmarks.cc) does the same."""
    out = []
    H, W = hm.shape[1:]
    for i in range(hm.shape[0]):
        idx = int(np.argmax(hm[i]))
        y, x = divmod(idx, W)
        c = float(hm[i, y, x])
        if c < thresh:
            out.append(None)
            continue
        y0, y1, x0, x1 = max(0, y - 1), min(H, y + 2), max(0, x - 1), min(W, x + 2)
        patch = hm[i, y0:y1, x0:x1]
        yy, xx = np.mgrid[y0:y1, x0:x1]
        s = patch.sum()
        out.append((float((patch * xx).sum() / s), float((patch * yy).sum() / s), c))
    return out


def evaluate(model, items, perm, thresh=0.2):
    """Keypoint precision/recall/F1 on un-augmented images: a detection is a
    true positive within 20 px at 1920x1080 of its label. Also the median
    error of the true positives (px at 1920x1080)."""
    model.eval()
    tp = fp = fn = 0
    errs = []
    rng = random.Random(0)
    scale = 1920.0 / IN_W
    with torch.no_grad():
        for (name, img, kp, ign) in items:
            x, kpo, _ = augment(img, kp, ign, np.zeros(len(ign), np.int64), rng, perm, False)
            hm = model(torch.from_numpy(x)[None])[0].numpy()
            det = decode(hm, thresh)
            for i in range(NUM_KP):
                lab = kpo[i]
                if det[i] is None:
                    fn += int(lab[2] > 0)
                    continue
                if lab[2] > 0:
                    e = math.hypot(det[i][0] - lab[0], det[i][1] - lab[1]) * STRIDE * scale
                    if e <= 20:
                        tp += 1
                        errs.append(e)
                    else:
                        fp += 1
                        fn += 1
                else:
                    fp += 1
    p = tp / max(1, tp + fp)
    r = tp / max(1, tp + fn)
    f1 = 2 * p * r / max(1e-9, p + r)
    return {"precision": p, "recall": r, "f1": f1, "median_err_px_1080p": float(np.median(errs)) if errs else None,
            "tp": tp, "fp": fp, "fn": fn}


def batch_iter(items, perm, rng, batch, train):
    order = list(range(len(items)))
    if train:
        rng.shuffle(order)
    for b in range(0, len(order), batch):
        xs, hms, wts = [], [], []
        for j in order[b:b + batch]:
            name, img, kp, ign = items[j]
            ign_idx = ign_index[name]
            x, kpo, igo = augment(img, kp, ign[:, :2] if len(ign) else ign, ign_idx, rng, perm, train)
            hm, wt = make_targets(kpo, igo)
            xs.append(x)
            hms.append(hm)
            wts.append(wt)
        yield torch.from_numpy(np.stack(xs)), torch.from_numpy(np.stack(hms)), torch.from_numpy(np.stack(wts))


ign_index = {}


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--data", default="../shared/data/pitch-keypoints")
    ap.add_argument("--out", default="train/pitch_landmarks/run")
    ap.add_argument("--export", default="models/pitch-landmarks/pitch_landmarks.onnx")
    ap.add_argument("--epochs", type=int, default=60)
    ap.add_argument("--batch", type=int, default=16)
    ap.add_argument("--lr", type=float, default=2e-3)
    ap.add_argument("--seed", type=int, default=12)
    ap.add_argument("--threads", type=int, default=2)
    ap.add_argument("--eval-every", type=int, default=3)
    ap.add_argument("--bench", action="store_true", help="time a few iterations and exit")
    args = ap.parse_args()

    torch.set_num_threads(args.threads)
    random.seed(args.seed)
    np.random.seed(args.seed)
    torch.manual_seed(args.seed)
    os.makedirs(args.out, exist_ok=True)

    coords = read_coords(args.data)
    perm = flip_permutation(coords)
    t0 = time.time()
    train_items = read_split(args.data, "train", coords)
    valid_items = read_split(args.data, "valid", coords)
    print(f"loaded {len(train_items)} train, {len(valid_items)} valid in {time.time() - t0:.1f}s; flip {perm}", flush=True)
    # Ignore points carry their keypoint index: recover it from the labels' homography order.
    world = np.array(coords, np.float64)
    for items in (train_items, valid_items):
        for k, (name, img, kp, ign) in enumerate(items):
            idx = []
            if len(ign):
                vis = kp[:, 2] > 0
                H, _ = cv2.findHomography(world[vis], kp[vis, :2].astype(np.float64), 0)
                proj = cv2.perspectiveTransform(world[None], H)[0]
                for (x, y) in ign:
                    d = np.linalg.norm(proj - np.array([x, y]), axis=1)
                    d[vis] = 1e9
                    idx.append(int(np.argmin(d)))
            ign_index[name] = np.array(idx, np.int64)

    model = PitchLandmarkNet()
    nparam = sum(p.numel() for p in model.parameters())
    print(f"parameters {nparam}", flush=True)
    opt = torch.optim.AdamW(model.parameters(), lr=args.lr, weight_decay=1e-4)
    steps_per_epoch = math.ceil(len(train_items) / args.batch)
    total = args.epochs * steps_per_epoch
    # Linear warm-up over the first 5% of the steps, then cosine to zero: a
    # function of (step, total), so a resumed run may change --epochs.
    def lr_at(step):
        warm = max(1, int(0.05 * total))
        if step < warm:
            return args.lr * (0.1 + 0.9 * step / warm)
        return args.lr * 0.5 * (1 + math.cos(math.pi * min(1.0, (step - warm) / max(1, total - warm))))

    if args.bench:
        rng = random.Random(0)
        model.train()
        t = time.time()
        n = 0
        for x, hm, wt in batch_iter(train_items, perm, rng, args.batch, True):
            ta = time.time()
            loss = focal_loss(model(x), hm, wt)
            opt.zero_grad()
            loss.backward()
            opt.step()
            n += 1
            print(f"iter {n} loss {loss.item():.3f} total {time.time() - t:.2f}s step {time.time() - ta:.2f}s", flush=True)
            if n == 4:
                break
        print(f"est epoch {((time.time() - t) / n) * steps_per_epoch:.0f}s")
        return

    ckpt_path = os.path.join(args.out, "last.pt")
    best_path = os.path.join(args.out, "best.pt")
    log_path = os.path.join(args.out, "history.json")
    start_epoch, best_f1, history = 0, -1.0, []
    if os.path.exists(ckpt_path):
        ck = torch.load(ckpt_path)
        model.load_state_dict(ck["model"])
        opt.load_state_dict(ck["opt"])
        start_epoch, best_f1, history = ck["epoch"] + 1, ck["best_f1"], ck["history"]
        random.setstate(ck["py_rng"])
        print(f"resumed at epoch {start_epoch}", flush=True)
    rng = random.Random(args.seed) if start_epoch == 0 else random.Random(args.seed * 1000 + start_epoch)

    t_start = time.time()
    for epoch in range(start_epoch, args.epochs):
        model.train()
        te = time.time()
        losses = []
        for b, (x, hm, wt) in enumerate(batch_iter(train_items, perm, rng, args.batch, True)):
            for g in opt.param_groups:
                g["lr"] = lr_at(epoch * steps_per_epoch + b)
            loss = focal_loss(model(x), hm, wt)
            opt.zero_grad()
            loss.backward()
            opt.step()
            losses.append(loss.item())
        rec = {"epoch": epoch, "loss": float(np.mean(losses)), "seconds": time.time() - te}
        if (epoch + 1) % args.eval_every == 0 or epoch + 1 == args.epochs:
            rec["valid"] = evaluate(model, valid_items, perm)
            if rec["valid"]["f1"] > best_f1:
                best_f1 = rec["valid"]["f1"]
                torch.save({"model": model.state_dict(), "epoch": epoch, "valid": rec["valid"]}, best_path)
        history.append(rec)
        print(json.dumps(rec), flush=True)
        torch.save({"model": model.state_dict(), "opt": opt.state_dict(),
                    "epoch": epoch, "best_f1": best_f1, "history": history, "py_rng": random.getstate()}, ckpt_path)
        with open(log_path, "w") as f:
            json.dump(history, f, indent=1)
    print(f"training done in {time.time() - t_start:.0f}s (this invocation)", flush=True)

    best = torch.load(best_path)
    model.load_state_dict(best["model"])
    model.eval()
    train_eval = evaluate(model, train_items, perm)
    print("best epoch", best["epoch"], "valid", json.dumps(best["valid"]), "train", json.dumps(train_eval), flush=True)
    export(model, args.export)
    with open(os.path.join(args.out, "summary.json"), "w") as f:
        json.dump({"best_epoch": best["epoch"], "valid": best["valid"], "train": train_eval,
                   "epochs": args.epochs, "seed": args.seed, "input": [IN_W, IN_H], "stride": STRIDE,
                   "parameters": nparam}, f, indent=1)


def inline_identity_initializers(path):
    """torch.onnx deduplicates equal folded constants (e.g. identical
    batch-norm biases) into Identity nodes on one initializer, which OpenCV
    4.6's importer rejects; give each its own copy instead."""
    import onnx
    m = onnx.load(path)
    inits = {i.name: i for i in m.graph.initializer}
    keep = []
    for n in m.graph.node:
        if n.op_type == "Identity" and n.input[0] in inits:
            t = onnx.TensorProto()
            t.CopyFrom(inits[n.input[0]])
            t.name = n.output[0]
            m.graph.initializer.append(t)
        else:
            keep.append(n)
    del m.graph.node[:]
    m.graph.node.extend(keep)
    onnx.checker.check_model(m)
    onnx.save(m, path)


def export(model, path):
    os.makedirs(os.path.dirname(path) or ".", exist_ok=True)
    dummy = torch.zeros(1, 3, IN_H, IN_W)
    torch.onnx.export(model, dummy, path, opset_version=11, input_names=["image"], output_names=["heatmaps"],
                      do_constant_folding=True)
    inline_identity_initializers(path)
    # Check OpenCV DNN reads it and agrees with PyTorch.
    net = cv2.dnn.readNetFromONNX(path)
    x = torch.randn(1, 3, IN_H, IN_W)
    with torch.no_grad():
        ref = model(x).numpy()
    net.setInput(x.numpy())
    got = net.forward()
    diff = float(np.abs(got - ref).max())
    print(f"exported {path} ({os.path.getsize(path)} bytes); OpenCV {cv2.__version__} max |diff| vs PyTorch {diff:.2e}", flush=True)
    assert diff < 1e-3


if __name__ == "__main__":
    main()
