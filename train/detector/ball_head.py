"""A ball head for the shipped detector: a small centre-heatmap head (as
CenterNet, Zhou et al. 2019) on the detector's stride-8 neck output, trained
with everything else frozen.

Why: the YOLOX head predicts one object per cell, and the valid split's
missed balls are the ones at a player's feet (train/detector/README.md):
those cells are the player's. A head of its own scores every cell for "a
ball is centred here" independently of the person boxes, so the detector's
person outputs stay bit-for-bit the same.

    /usr/bin/python3 train/detector/ball_head.py                 # train (resumes out/last.pt)
    /usr/bin/python3 train/detector/ball_head.py --export        # best.pt -> models/yolox-nano-soccer-ballhead

Head: 3x3 conv (64) + ReLU, 3x3 conv (64) + ReLU, 1x1 conv to 5 channels at
stride 8: the centre logit, the centre's sub-cell offset (x, y, sigmoid) and
the box size (log w, log h in cells). Loss: CenterNet's penalty-reduced focal
loss on a Gaussian around each ball's cell, L1 on offset and size at the
ball's cell. Data: football-players-detection train, un-stretched to
1920x1080, crops of train.py (512x320 at the 960x544 scale or up to full
resolution, most around a ball, flips). Seeded by iteration like train.py.
"""

import argparse
import json
import math
import os
import sys
import time

import cv2
import numpy as np
import torch
import torch.nn as nn
import torch.nn.functional as F

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import train as T  # noqa: E402
from yolox import YOLOX, load_onnx_weights  # noqa: E402

STRIDE = 8


class BallHead(nn.Module):
    """kind "conv": two full 3x3 convolutions of 64 channels (about 74k
    multiply-adds a cell); "conv32": the same at 32 channels (about 28k);
    "dw": a 1x1 reduction to 32 channels and two
    depthwise-separable 3x3 blocks (about 5k a cell, the YOLOX head's own
    style). Both see 5x5 cells of the stride-8 features."""

    def __init__(self, cin=64, width=64, kind="conv"):
        super().__init__()
        if kind in ("conv", "conv32"):
            width = 32 if kind == "conv32" else width
            self.body = nn.Sequential(nn.Conv2d(cin, width, 3, padding=1), nn.ReLU(),
                                      nn.Conv2d(width, width, 3, padding=1), nn.ReLU())
        elif kind == "dw":
            width = 32
            self.body = nn.Sequential(
                nn.Conv2d(cin, width, 1), nn.ReLU(),
                nn.Conv2d(width, width, 3, padding=1, groups=width), nn.Conv2d(width, width, 1), nn.ReLU(),
                nn.Conv2d(width, width, 3, padding=1, groups=width), nn.Conv2d(width, width, 1), nn.ReLU())
        else:
            raise ValueError(f"unknown head kind {kind}")
        self.out = nn.Conv2d(width, 5, 1)
        nn.init.constant_(self.out.bias, 0.0)
        with torch.no_grad():
            self.out.bias[0] = -4.6  # A prior of 1 % ball cells.

    def forward(self, p3):
        return self.out(self.body(p3))


class DetectorWithBall(nn.Module):
    """The detector's outputs unchanged plus `ball`: 1 x 5 x H/8 x W/8
    (sigmoid centre score, sigmoid offsets, log sizes in cells)."""

    def __init__(self, det, head):
        super().__init__()
        self.det, self.head = det, head

    def forward(self, x):
        feats = self.det.backbone(x)
        out = self.det.head(feats)
        b = self.head(feats[0])
        ball = torch.cat([b[:, 0:3].sigmoid(), b[:, 3:5]], 1)
        return out, ball


def targets(boxes_per_crop, h, w):
    """heat (B,1,H,W) Gaussian peaks; reg (B,4,H,W) and mask (B,1,H,W) at ball cells."""
    gh, gw = h // STRIDE, w // STRIDE
    heat = torch.zeros(len(boxes_per_crop), 1, gh, gw)
    reg = torch.zeros(len(boxes_per_crop), 4, gh, gw)
    mask = torch.zeros(len(boxes_per_crop), 1, gh, gw)
    ys, xs = torch.meshgrid(torch.arange(gh).float(), torch.arange(gw).float(), indexing="ij")
    for i, b in enumerate(boxes_per_crop):
        for c, x0, y0, x1, y1 in b.tolist():
            if int(c) != 0:
                continue
            cx, cy = (x0 + x1) / 2 / STRIDE, (y0 + y1) / 2 / STRIDE
            j, k = int(min(cx, gw - 1e-3)), int(min(cy, gh - 1e-3))
            bw, bh = max(x1 - x0, 1.0) / STRIDE, max(y1 - y0, 1.0) / STRIDE
            sigma = 0.8
            g = torch.exp(-((xs - j) ** 2 + (ys - k) ** 2) / (2 * sigma ** 2))
            heat[i, 0] = torch.maximum(heat[i, 0], g)
            reg[i, :, k, j] = torch.tensor([cx - j, cy - k, math.log(bw), math.log(bh)])
            mask[i, 0, k, j] = 1
    return heat, reg, mask


def loss_fn(raw, heat, reg, mask):
    p = raw[:, 0:1].sigmoid().clamp(1e-4, 1 - 1e-4)
    pos = heat.eq(1).float()
    neg = 1 - pos
    pos_loss = -(torch.log(p) * (1 - p) ** 2 * pos).sum()
    neg_loss = -(torch.log(1 - p) * p ** 2 * (1 - heat) ** 4 * neg).sum()
    n = pos.sum().clamp(min=1)
    focal = (pos_loss + neg_loss) / n
    off = (F.l1_loss(raw[:, 1:3].sigmoid() * mask, reg[:, 0:2] * mask, reduction="sum")) / n
    size = (F.l1_loss(raw[:, 3:5] * mask, reg[:, 2:4] * mask, reduction="sum")) / n
    return focal + off + 0.5 * size


def decode_balls(ball, scale, conf=0.01, top=20):
    """ball: (5, H, W) export-layout tensor -> [score, x0, y0, x1, y1] in image px."""
    s = ball[0:1][None]
    peaks = (s == F.max_pool2d(s, 3, 1, 1)).float()[0, 0] * ball[0]
    flat = peaks.flatten()
    k = min(top, flat.numel())
    sc, idx = flat.topk(k)
    out = []
    w = ball.shape[2]
    for v, i in zip(sc.tolist(), idx.tolist()):
        if v < conf:
            break
        y, x = divmod(i, w)
        cx = (x + ball[1, y, x].item()) * STRIDE / scale
        cy = (y + ball[2, y, x].item()) * STRIDE / scale
        bw = math.exp(ball[3, y, x].item()) * STRIDE / scale
        bh = math.exp(ball[4, y, x].item()) * STRIDE / scale
        out.append([v, cx - bw / 2, cy - bh / 2, cx + bw / 2, cy + bh / 2])
    return np.array(out, np.float32).reshape(-1, 5)


def evaluate(model, images, labels, w=960, h=544):
    model.eval()
    dets, gts = [], []
    with torch.no_grad():
        for img, lab in zip(images, labels):
            lb, s = T.letterbox(img, w, h)
            x = torch.from_numpy(lb.transpose(2, 0, 1).astype(np.float32))[None]
            _, ball = model(x)
            dets.append(decode_balls(ball[0], s))
            gts.append(lab[lab[:, 0] == 0][:, 1:])
    model.head.train()
    return T.average_precision(dets, gts)


def main():
    here = os.path.dirname(os.path.abspath(__file__))
    data_dir = os.environ.get("TOUCHLINE_DATA_DIR", os.path.join(here, "..", "..", "..", "shared", "data"))
    models = os.path.join(here, "..", "..", "models")
    shipped = os.path.join(models, "yolox-nano-soccer", "yolox_nano_soccer.onnx")
    with_head = os.path.join(models, "yolox-nano-soccer-ballhead", "yolox_nano_soccer_ballhead.onnx")
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--dataset", default=os.path.join(data_dir, "football-players-detection"))
    ap.add_argument("--detector", default=shipped, help="the detector ONNX whose weights are frozen")
    ap.add_argument("--out", default=os.path.join(here, "checkpoints-ball-head"))
    ap.add_argument("--iters", type=int, default=4000)
    ap.add_argument("--batch", type=int, default=16)
    ap.add_argument("--crop", default="512x320")
    ap.add_argument("--lr", type=float, default=2e-3)
    ap.add_argument("--ball-crop-p", type=float, default=0.7)
    ap.add_argument("--full-scale-p", type=float, default=0.33)
    ap.add_argument("--eval-every", type=int, default=500)
    ap.add_argument("--seed", type=int, default=13)
    ap.add_argument("--threads", type=int, default=2)
    ap.add_argument("--max-minutes", type=float, default=0)
    ap.add_argument("--head", choices=["conv", "conv32", "dw"], default="conv")
    ap.add_argument("--export", action="store_true")
    ap.add_argument("--export-path", default=with_head)
    ap.add_argument("--export-size", default="960x544")
    args = ap.parse_args()
    torch.set_num_threads(args.threads)
    torch.manual_seed(args.seed)
    os.makedirs(args.out, exist_ok=True)
    cw, ch = map(int, args.crop.split("x"))

    det = YOLOX(len(T.CLASSES), act="relu").eval()
    load_onnx_weights(det, args.detector, trailing_ok=True)
    for p in det.parameters():
        p.requires_grad_(False)
    head = BallHead(kind=args.head)
    model = DetectorWithBall(det, head)

    if args.export:
        ck = torch.load(os.path.join(args.out, "best.pt"))
        head = BallHead(kind=ck.get("kind", "conv"))
        model = DetectorWithBall(det, head)
        head.load_state_dict(ck["head"])
        model.eval()
        ew, eh = map(int, args.export_size.split("x"))
        import onnx
        import rewrite_onnx
        path = args.export_path
        torch.onnx.export(model, torch.zeros(1, 3, eh, ew), path, opset_version=11,
                          input_names=["images"], output_names=["output", "ball"])
        graph = onnx.load(path)
        if not rewrite_onnx.fuse(graph):
            raise SystemExit("export: the Focus stem was not found in the export")
        rewrite_onnx.cascade_spp(graph)
        onnx.checker.check_model(graph)
        onnx.save(graph, path)
        # Both outputs against cv2.dnn (Touchline's runtime) on a real frame.
        cap = cv2.VideoCapture(os.path.join(data_dir, "videos", "dfl-bundesliga-08fd33_4", "08fd33_4.mp4"))
        ok, frame = cap.read()
        if not ok:
            raise SystemExit("export check: cannot read the DFL clip")
        lb, _ = T.letterbox(frame, ew, eh)
        blob = lb.transpose(2, 0, 1)[None].astype(np.float32)
        net = cv2.dnn.readNetFromONNX(path)
        net.setInput(blob)
        outs = net.forward(net.getUnconnectedOutLayersNames())
        with torch.no_grad():
            t_out, t_ball = model(torch.from_numpy(blob))
        c_out = next(o for o in outs if o.ndim == 3)
        c_ball = next(o for o in outs if o.ndim == 4)
        print(json.dumps({"exported": path, "iteration": ck["iteration"], "valid_ball_ap50": ck["valid"],
                          "max_abs_diff_output": float(np.abs(c_out - t_out.numpy()).max()),
                          "max_abs_diff_ball": float(np.abs(c_ball - t_ball.numpy()).max())}))
        return

    opt = torch.optim.AdamW(head.parameters(), lr=args.lr, weight_decay=1e-4)
    last = os.path.join(args.out, "last.pt")
    start, best, history = 0, -1.0, []
    if os.path.exists(last):
        ck = torch.load(last)
        head.load_state_dict(ck["head"])
        opt.load_state_dict(ck["opt"])
        start, best, history = ck["iteration"], ck["best"], ck["history"]
        print(f"resumed at iteration {start} (best {best:.4f})", flush=True)
    t0 = time.time()
    train_img, train_lab = T.load_split(args.dataset, "train")
    valid_img, valid_lab = T.load_split(args.dataset, "valid")
    print(f"loaded {len(train_img)} train, {len(valid_img)} valid images in {time.time() - t0:.0f} s", flush=True)
    t_start = time.time()
    for it in range(start, args.iters):
        rng = np.random.default_rng([args.seed, it])
        lr = T.lr_at(args.lr, it, args.iters)
        for g in opt.param_groups:
            g["lr"] = lr
        xs, bs = [], []
        for _ in range(args.batch):
            k = int(rng.integers(len(train_img)))
            crop, boxes = T.make_crop(train_img[k], train_lab[k], rng, cw, ch, args.ball_crop_p, args.full_scale_p)
            xs.append(torch.from_numpy(crop.transpose(2, 0, 1).astype(np.float32)))
            bs.append(boxes)
        x = torch.stack(xs)
        with torch.no_grad():
            p3 = det.backbone(x)[0]
        raw = head(p3)
        heat, reg, mask = targets(bs, ch, cw)
        loss = loss_fn(raw, heat, reg, mask)
        opt.zero_grad()
        loss.backward()
        opt.step()
        done = it + 1
        if done % 10 == 0:
            print(f"it {done} loss {loss.item():.3f} lr {lr:.2e} {(time.time() - t_start) / (done - start):.2f} s/it", flush=True)
        timeout = args.max_minutes > 0 and time.time() - t_start > 60 * args.max_minutes
        if done % args.eval_every == 0 or done == args.iters or timeout:
            apb = evaluate(model, valid_img, valid_lab)
            history.append({"iteration": done, "ball": round(apb, 4)})
            print(f"valid @ {done}: ball AP50 {apb:.3f}", flush=True)
            if apb > best:
                best = apb
                torch.save({"head": head.state_dict(), "iteration": done, "valid": apb, "kind": args.head},
                           os.path.join(args.out, "best.pt"))
        if done % 25 == 0 or done == args.iters or timeout:
            torch.save({"head": head.state_dict(), "opt": opt.state_dict(), "iteration": done, "best": best,
                        "history": history}, last + ".tmp")
            os.replace(last + ".tmp", last)
        if timeout:
            break
    print(json.dumps({"history": history, "best": best, "minutes": (time.time() - t_start) / 60}), flush=True)


if __name__ == "__main__":
    main()
