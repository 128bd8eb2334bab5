"""Fine-tunes YOLOX-nano (COCO weights from the shipped ONNX) on the 4-class
football-players-detection dataset (ball, goalkeeper, player, referee).

    /usr/bin/python3 train/detector/train.py            # train (resumes from out/last.pt)
    /usr/bin/python3 train/detector/train.py --export   # best.pt -> ONNX + model card

CPU schedule for a 2-core machine: images un-stretched to 1920x1080 (the
dataset stores them stretched to 1280x1280), crops of 512x320 at the
detector's default scale 0.5 (960x540, the 960x544 letterbox) or, for a third
of the crops, a random scale up to 1.0 (the ball tracker's full-resolution
window), half of the crops placed around a ball; horizontal flips; the
CSPDarknet backbone frozen, neck and head trained with YOLOX's loss (SimOTA
assignment, IoU + objectness + class BCE). New classes start from COCO's:
ball from "sports ball", the three human classes from "person". Valid AP@0.5
at 960x544 (whole frames) is computed every --eval-every iterations; the best
(person AP + ball AP) is kept. Seeded: the crops of iteration i depend only
on (seed, i), so a resumed run sees the same data as an uninterrupted one.
"""

import argparse
import glob
import json
import math
import os
import sys
import time

import cv2
import numpy as np
import torch
import torch.nn.functional as F

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from yolox import YOLOX, Conv, load_onnx_weights  # noqa: E402

CLASSES = ["ball", "goalkeeper", "player", "referee"]
COCO_INIT = [32, 0, 0, 0]  # COCO class each new class starts from.
STRIDES = (8, 16, 32)
FULL_W, FULL_H = 1920, 1080


def load_split(root, split):
    """Images un-stretched to 1920x1080 (uint8 BGR) and boxes [cls, x0, y0, x1, y1] in those pixels."""
    images, labels = [], []
    for path in sorted(glob.glob(os.path.join(root, split, "images", "*.jpg"))):
        img = cv2.imread(path)
        if img is None:
            raise RuntimeError(f"cannot read {path}")
        img = cv2.resize(img, (FULL_W, FULL_H), interpolation=cv2.INTER_LINEAR)
        lab = os.path.join(root, split, "labels", os.path.splitext(os.path.basename(path))[0] + ".txt")
        boxes = []
        if os.path.exists(lab):
            for line in open(lab):
                v = line.split()
                if len(v) != 5:
                    continue
                c, cx, cy, w, h = int(v[0]), *map(float, v[1:])
                boxes.append([c, (cx - w / 2) * FULL_W, (cy - h / 2) * FULL_H,
                              (cx + w / 2) * FULL_W, (cy + h / 2) * FULL_H])
        images.append(img)
        labels.append(np.array(boxes, np.float32).reshape(-1, 5))
    return images, labels


def make_crop(img, boxes, rng, cw, ch, ball_p, full_scale_p):
    scale = 0.5 if rng.random() >= full_scale_p else rng.uniform(0.5, 1.0)
    sw, sh = cw / scale, ch / scale  # Crop size in 1920x1080 pixels.
    balls = boxes[boxes[:, 0] == 0]
    if len(balls) and rng.random() < ball_p:
        b = balls[rng.integers(len(balls))]
        bx, by = (b[1] + b[3]) / 2, (b[2] + b[4]) / 2
        x0 = bx - rng.uniform(0.1, 0.9) * sw
        y0 = by - rng.uniform(0.1, 0.9) * sh
    else:
        x0 = rng.uniform(0, FULL_W - sw)
        y0 = rng.uniform(0, FULL_H - sh)
    x0 = float(np.clip(x0, 0, FULL_W - sw))
    y0 = float(np.clip(y0, 0, FULL_H - sh))
    m = np.array([[scale, 0, -x0 * scale], [0, scale, -y0 * scale]], np.float64)
    crop = cv2.warpAffine(img, m, (cw, ch), flags=cv2.INTER_LINEAR, borderValue=(114, 114, 114))
    out = []
    for c, a0, b0, a1, b1 in boxes:
        nx0, ny0, nx1, ny1 = (a0 - x0) * scale, (b0 - y0) * scale, (a1 - x0) * scale, (b1 - y0) * scale
        area = (nx1 - nx0) * (ny1 - ny0)
        cx0, cy0, cx1, cy1 = max(nx0, 0), max(ny0, 0), min(nx1, cw), min(ny1, ch)
        if cx1 - cx0 < 1 or cy1 - cy0 < 1 or (cx1 - cx0) * (cy1 - cy0) < 0.5 * area:
            continue
        out.append([c, cx0, cy0, cx1, cy1])
    out = np.array(out, np.float32).reshape(-1, 5)
    if rng.random() < 0.5:
        crop = crop[:, ::-1]
        out[:, [1, 3]] = cw - out[:, [3, 1]]
    return np.ascontiguousarray(crop), out


def grids_for(h, w):
    g, s = [], []
    for st in STRIDES:
        ys, xs = torch.meshgrid(torch.arange(h // st), torch.arange(w // st), indexing="ij")
        g.append(torch.stack([xs, ys], -1).reshape(-1, 2).float())
        s.append(torch.full((g[-1].shape[0],), float(st)))
    return torch.cat(g), torch.cat(s)


def decode(raw, grid, stride):
    xy = (raw[..., :2] + grid) * stride[:, None]
    wh = torch.exp(raw[..., 2:4].clamp(max=10)) * stride[:, None]
    return torch.cat([xy - wh / 2, xy + wh / 2], -1)  # x0 y0 x1 y1


def box_iou(a, b):
    lt = torch.max(a[:, None, :2], b[None, :, :2])
    rb = torch.min(a[:, None, 2:], b[None, :, 2:])
    inter = (rb - lt).clamp(min=0).prod(-1)
    area_a = (a[:, 2:] - a[:, :2]).clamp(min=0).prod(-1)
    area_b = (b[:, 2:] - b[:, :2]).clamp(min=0).prod(-1)
    return inter / (area_a[:, None] + area_b[None] - inter + 1e-9)


def simota(boxes, cls_logit, obj_logit, gt, grid, stride, nc, ball_min_k=1):
    """SimOTA (YOLOX): returns (fg mask over anchors, matched gt index per fg anchor).
    ball_min_k: at least this many anchors for a ball (class 0): its dynamic k
    (the sum of its top-10 IoUs) is 1 for a ball a few px wide, against 5-10
    for a player."""
    centers = (grid + 0.5) * stride[:, None]
    gxy = (gt[:, 1:3] + gt[:, 3:5]) / 2
    in_box = ((centers[None, :, 0] > gt[:, None, 1]) & (centers[None, :, 0] < gt[:, None, 3]) &
              (centers[None, :, 1] > gt[:, None, 2]) & (centers[None, :, 1] < gt[:, None, 4]))
    r = 2.5 * stride[None]
    in_ctr = ((centers[None, :, 0] - gxy[:, None, 0]).abs() < r) & ((centers[None, :, 1] - gxy[:, None, 1]).abs() < r)
    cand = (in_box | in_ctr).any(0)
    if cand.sum() == 0:
        return cand, torch.zeros(0, dtype=torch.long)
    ious = box_iou(gt[:, 1:5], boxes[cand])
    onehot = F.one_hot(gt[:, 0].long(), nc).float()
    p = (cls_logit[cand].sigmoid() * obj_logit[cand, None].sigmoid()).sqrt()
    cls_cost = F.binary_cross_entropy(p[None].expand(len(gt), -1, -1).clamp(1e-6, 1 - 1e-6),
                                      onehot[:, None].expand(-1, p.shape[0], -1), reduction="none").sum(-1)
    cost = cls_cost + 3.0 * -torch.log(ious + 1e-8) + 1e5 * (~(in_box & in_ctr)[:, cand]).float()
    k = torch.topk(ious, min(10, ious.shape[1]), 1).values.sum(1).int().clamp(min=1)
    if ball_min_k > 1:
        k = torch.where(gt[:, 0] == 0, k.clamp(min=ball_min_k), k)
    match = torch.zeros_like(cost, dtype=torch.bool)
    for g in range(len(gt)):
        idx = torch.topk(cost[g], int(min(k[g], cost.shape[1])), largest=False).indices
        match[g, idx] = True
    multi = match.sum(0) > 1
    if multi.any():
        best = cost[:, multi].argmin(0)
        match[:, multi] = False
        match[best, multi.nonzero()[:, 0]] = True
    fg_c = match.any(0)
    fg = cand.clone()
    fg[cand] = fg_c
    return fg, match[:, fg_c].float().argmax(0)


def yolox_loss(raw, targets, grid, stride, nc, ball_weight=1.0, ball_min_k=1):
    """ball_weight multiplies the box, class and objectness terms of the
    anchors assigned to a ball (1: YOLOX's loss)."""
    boxes = decode(raw.detach(), grid, stride)
    loss_iou = loss_obj = loss_cls = 0.0
    nfg = 0
    for b in range(raw.shape[0]):
        gt = targets[b]
        obj_t = torch.zeros(raw.shape[1])
        if len(gt):
            with torch.no_grad():
                fg, gi = simota(boxes[b], raw[b, :, 5:], raw[b, :, 4], gt, grid, stride, nc, ball_min_k)
        obj_w = torch.ones(raw.shape[1])
        if len(gt) and fg.any():
            pbox = decode(raw[b, fg], grid[fg], stride[fg])
            iou = box_iou(pbox, gt[gi, 1:5]).diagonal()
            w = torch.where(gt[gi, 0] == 0, torch.tensor(float(ball_weight)), torch.tensor(1.0))
            loss_iou = loss_iou + (w * (1 - iou ** 2)).sum()
            cls_t = F.one_hot(gt[gi, 0].long(), nc).float() * iou.detach()[:, None]
            loss_cls = loss_cls + (w[:, None] * F.binary_cross_entropy_with_logits(
                raw[b, fg, 5:], cls_t, reduction="none")).sum()
            obj_t[fg] = 1
            obj_w[fg] = w
            nfg += int(fg.sum())
        loss_obj = loss_obj + (obj_w * F.binary_cross_entropy_with_logits(raw[b, :, 4], obj_t, reduction="none")).sum()
    n = max(nfg, 1)
    return (5.0 * loss_iou + loss_obj + loss_cls) / n


def lr_at(base, it, iters, warmup=30):
    """Learning rate of iteration `it`: linear warm-up over `warmup`
    iterations, then cosine from base down to 5 % of it at `iters`."""
    return base * min(1.0, (it + 1) / warmup) * (0.05 + 0.95 * 0.5 * (1 + math.cos(math.pi * it / iters)))


def letterbox(img, w, h):
    s = min(w / img.shape[1], h / img.shape[0])
    nw, nh = int(round(img.shape[1] * s)), int(round(img.shape[0] * s))
    out = np.full((h, w, 3), 114, np.uint8)
    out[:nh, :nw] = cv2.resize(img, (nw, nh), interpolation=cv2.INTER_LINEAR)
    return out, s


def nms(boxes, scores, thr):
    order = scores.argsort()[::-1]
    keep = []
    while len(order):
        i = order[0]
        keep.append(i)
        if len(order) == 1:
            break
        xx0 = np.maximum(boxes[i, 0], boxes[order[1:], 0])
        yy0 = np.maximum(boxes[i, 1], boxes[order[1:], 1])
        xx1 = np.minimum(boxes[i, 2], boxes[order[1:], 2])
        yy1 = np.minimum(boxes[i, 3], boxes[order[1:], 3])
        inter = np.clip(xx1 - xx0, 0, None) * np.clip(yy1 - yy0, 0, None)
        a = (boxes[i, 2] - boxes[i, 0]) * (boxes[i, 3] - boxes[i, 1])
        b = (boxes[order[1:], 2] - boxes[order[1:], 0]) * (boxes[order[1:], 3] - boxes[order[1:], 1])
        order = order[1:][inter / (a + b - inter + 1e-9) <= thr]
    return keep


def detect(model, img, w=960, h=544, conf=0.01, nms_iou=0.45):
    """Detections [cls, score, x0, y0, x1, y1] in img pixels (class-aware NMS)."""
    lb, s = letterbox(img, w, h)
    x = torch.from_numpy(lb.transpose(2, 0, 1).astype(np.float32))[None]
    grid, stride = grids_for(h, w)
    with torch.no_grad():
        out = model(x)[0]
    boxes = (decode(out, grid, stride) / s).numpy()
    scores = (out[:, 4:5] * out[:, 5:]).numpy()
    dets = []
    for c in range(scores.shape[1]):
        m = scores[:, c] >= conf
        if not m.any():
            continue
        bc, sc = boxes[m], scores[m, c]
        for i in nms(bc, sc, nms_iou):
            dets.append([c, sc[i], *bc[i]])
    return np.array(dets, np.float32).reshape(-1, 6)


def average_precision(dets, gts, iou_thr=0.5):
    """AP@iou_thr, COCO 101-point interpolation. dets: list per image of [score, box4]; gts: list of [box4]."""
    n_gt = sum(len(g) for g in gts)
    if n_gt == 0:
        return float("nan")
    rec = []
    for i, (d, g) in enumerate(zip(dets, gts)):
        used = np.zeros(len(g), bool)
        for det in d[np.argsort(-d[:, 0])] if len(d) else []:
            tp = 0
            if len(g):
                ious = box_iou(torch.tensor(det[None, 1:5]), torch.tensor(g)).numpy()[0]
                ious[used] = -1
                j = int(ious.argmax())
                if ious[j] >= iou_thr:
                    used[j] = True
                    tp = 1
            rec.append((det[0], tp))
    if not rec:
        return 0.0
    rec.sort(key=lambda t: -t[0])
    tp = np.cumsum([t[1] for t in rec])
    fp = np.cumsum([1 - t[1] for t in rec])
    recall = tp / n_gt
    precision = tp / np.maximum(tp + fp, 1e-9)
    for i in range(len(precision) - 2, -1, -1):
        precision[i] = max(precision[i], precision[i + 1])
    ap = 0.0
    for r in np.linspace(0, 1, 101):
        k = np.searchsorted(recall, r, side="left")
        ap += precision[k] if k < len(precision) else 0.0
    return ap / 101


def evaluate(model, images, labels, w=960, h=544):
    model.eval()
    per = {c: ([], []) for c in CLASSES + ["person"]}
    for img, lab in zip(images, labels):
        d = detect(model, img, w, h)
        for k, c in enumerate(CLASSES):
            per[c][0].append(d[d[:, 0] == k][:, 1:])
            per[c][1].append(lab[lab[:, 0] == k][:, 1:])
        per["person"][0].append(d[d[:, 0] > 0][:, 1:])
        per["person"][1].append(lab[lab[:, 0] > 0][:, 1:])
    model.train()
    return {c: average_precision(*per[c]) for c in per}


def build_model(onnx_path, act="silu"):
    model = YOLOX(len(CLASSES), act=act)
    coco_cls = load_onnx_weights(model, onnx_path, skip_classes=True)
    with torch.no_grad():
        for conv, (w, b) in zip(model.head.cls_preds, coco_cls):
            conv.weight.copy_(w[COCO_INIT])
            conv.bias.copy_(b[COCO_INIT])
    return model


def export(model, path, w, h):
    """ONNX for OpenCV DNN: PyTorch's export, then the exact rewrites of
    rewrite_onnx.py (the Focus stem as one 6x6 stride-2 convolution, SPP as
    cascaded 5x5 pools), which OpenCV 4.6 runs about a third faster."""
    import onnx
    import rewrite_onnx
    model.eval()
    torch.onnx.export(model, torch.zeros(1, 3, h, w), path, opset_version=11,
                      input_names=["images"], output_names=["output"])
    graph = onnx.load(path)
    if not rewrite_onnx.fuse(graph):
        raise SystemExit("export: the Focus stem was not found in the export")
    rewrite_onnx.cascade_spp(graph)
    onnx.checker.check_model(graph)
    onnx.save(graph, path)


def main():
    here = os.path.dirname(os.path.abspath(__file__))
    data_dir = os.environ.get("TOUCHLINE_DATA_DIR", os.path.join(here, "..", "..", "..", "shared", "data"))
    model_dir = os.environ.get("TOUCHLINE_MODEL_DIR", os.path.join(here, "..", "..", "..", "shared", "models"))
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--dataset", default=os.path.join(data_dir, "football-players-detection"))
    ap.add_argument("--coco-onnx", default=os.path.join(model_dir, "yolox-nano-coco", "yolox_nano.onnx"))
    ap.add_argument("--out", default=os.path.join(here, "checkpoints"))
    ap.add_argument("--iters", type=int, default=360)
    ap.add_argument("--batch", type=int, default=8)
    ap.add_argument("--crop", default="512x320")
    ap.add_argument("--lr", type=float, default=1e-3)
    ap.add_argument("--freeze", choices=["backbone", "none"], default="backbone")
    ap.add_argument("--ball-crop-p", type=float, default=0.5)
    ap.add_argument("--ball-weight", type=float, default=1.0, help="weight of the loss terms of ball-assigned anchors")
    ap.add_argument("--ball-min-k", type=int, default=1, help="SimOTA: at least this many anchors per ball")
    ap.add_argument("--full-scale-p", type=float, default=0.33)
    ap.add_argument("--eval-every", type=int, default=90)
    ap.add_argument("--max-minutes", type=float, default=0, help="stop (with a checkpoint) after this long; 0 = no limit")
    ap.add_argument("--act", choices=["silu", "relu"], default="silu",
                    help="activation of every convolution (relu: fused into the convolution by OpenCV DNN)")
    ap.add_argument("--init", default="", help="start from this checkpoint's weights (e.g. the SiLU fine-tune) instead of COCO's")
    ap.add_argument("--teacher", default="", help="distil from this checkpoint (a SiLU model): every convolution's output and the raw head are matched")
    ap.add_argument("--distill", type=float, default=4.0, help="weight of the distillation loss")
    ap.add_argument("--seed", type=int, default=13)
    ap.add_argument("--threads", type=int, default=2)
    ap.add_argument("--export", action="store_true", help="export best.pt to ONNX + card and exit")
    ap.add_argument("--export-path", default=os.path.join(here, "..", "..", "models", "yolox-nano-soccer", "yolox_nano_soccer.onnx"))
    ap.add_argument("--export-size", default="960x544")
    args = ap.parse_args()
    torch.set_num_threads(args.threads)
    torch.manual_seed(args.seed)
    os.makedirs(args.out, exist_ok=True)
    cw, ch = map(int, args.crop.split("x"))

    model = build_model(args.coco_onnx, args.act)
    if args.init and not os.path.exists(os.path.join(args.out, "last.pt")):
        model.load_state_dict(torch.load(args.init)["model"])
        print(f"weights from {args.init} ({args.act})", flush=True)
    teacher, t_feats, s_feats = None, [], []
    if args.teacher and not args.export:
        teacher = YOLOX(len(CLASSES), act="silu")
        teacher.load_state_dict(torch.load(args.teacher)["model"])
        teacher.eval()
        for p in teacher.parameters():
            p.requires_grad_(False)
        for net, store in ((teacher, t_feats), (model, s_feats)):
            for m in net.modules():
                if isinstance(m, Conv):
                    # Only while training: evaluate() runs whole frames.
                    m.register_forward_hook(lambda mod, i, o, store=store: store.append(o) if mod.training or store is t_feats else None)
        if args.freeze != "none":
            raise SystemExit("--teacher needs --freeze none")
    if args.export:
        # best.pt (the best valid score) when there is one, else last.pt (the
        # committed checkpoint; the best so far when the run ended at an eval).
        path = os.path.join(args.out, "best.pt")
        if not os.path.exists(path):
            path = os.path.join(args.out, "last.pt")
        best = torch.load(path)
        model = build_model(args.coco_onnx, best.get("act", best.get("args", {}).get("act", "silu")))
        if "valid" not in best:
            best["valid"] = best["history"][-1]
        model.load_state_dict(best["model"])
        ew, eh = map(int, args.export_size.split("x"))
        os.makedirs(os.path.dirname(args.export_path), exist_ok=True)
        export(model, args.export_path, ew, eh)
        print(json.dumps({"exported": args.export_path, "iteration": best["iteration"], "valid": best["valid"]}))
        return

    trainable = [p for n, p in model.named_parameters()
                 if not (args.freeze == "backbone" and n.startswith("backbone.backbone."))]
    if args.freeze == "backbone":
        for p in model.backbone.backbone.parameters():
            p.requires_grad_(False)
    decay = [p for p in trainable if p.ndim > 1]
    no_decay = [p for p in trainable if p.ndim <= 1]
    opt = torch.optim.AdamW([{"params": decay, "weight_decay": 5e-4}, {"params": no_decay, "weight_decay": 0}],
                            lr=args.lr)
    start, best_score, history = 0, -1.0, []
    last = os.path.join(args.out, "last.pt")
    if os.path.exists(last):
        ck = torch.load(last)
        model.load_state_dict(ck["model"])
        opt.load_state_dict(ck["opt"])
        start, best_score, history = ck["iteration"], ck["best_score"], ck["history"]
        print(f"resumed at iteration {start} (best {best_score:.4f})", flush=True)

    t0 = time.time()
    train_img, train_lab = load_split(args.dataset, "train")
    valid_img, valid_lab = load_split(args.dataset, "valid")
    print(f"loaded {len(train_img)} train, {len(valid_img)} valid images in {time.time() - t0:.0f} s", flush=True)
    grid, stride = grids_for(ch, cw)
    warmup = 30
    model.train()
    if args.freeze == "backbone":
        model.backbone.backbone.eval()
    t_start = time.time()

    def save(it):
        ck = {"model": model.state_dict(), "opt": opt.state_dict(), "iteration": it,
              "best_score": best_score, "history": history, "args": vars(args)}
        torch.save(ck, last + ".tmp")
        os.replace(last + ".tmp", last)

    it = start
    for it in range(start, args.iters):
        rng = np.random.default_rng([args.seed, it])
        lr = lr_at(args.lr, it, args.iters, warmup)
        for g in opt.param_groups:
            g["lr"] = lr
        xs, ts = [], []
        for _ in range(args.batch):
            k = int(rng.integers(len(train_img)))
            crop, boxes = make_crop(train_img[k], train_lab[k], rng, cw, ch, args.ball_crop_p, args.full_scale_p)
            xs.append(torch.from_numpy(crop.transpose(2, 0, 1).astype(np.float32)))
            ts.append(torch.from_numpy(boxes))
        x = torch.stack(xs)
        if args.freeze == "backbone":
            with torch.no_grad():
                feats = model.backbone.backbone(x)
            neck = model.backbone
            x2, x1, x0 = feats
            fpn_out0 = neck.lateral_conv0(x0)
            f = neck.C3_p4(torch.cat([neck.up(fpn_out0), x1], 1))
            fpn_out1 = neck.reduce_conv1(f)
            pan_out2 = neck.C3_p3(torch.cat([neck.up(fpn_out1), x2], 1))
            pan_out1 = neck.C3_n3(torch.cat([neck.bu_conv2(pan_out2), fpn_out1], 1))
            pan_out0 = neck.C3_n4(torch.cat([neck.bu_conv1(pan_out1), fpn_out0], 1))
            raw = model.head((pan_out2, pan_out1, pan_out0), raw=True)
        else:
            raw = model(x, raw=True)
        loss = yolox_loss(raw, ts, grid, stride, len(CLASSES), args.ball_weight, args.ball_min_k)
        if teacher is not None:
            t_feats.clear()
            with torch.no_grad():
                t_raw = teacher(x, raw=True)
            dl = sum(((s - t) ** 2).mean() / ((t ** 2).mean() + 1e-3) for s, t in zip(s_feats, t_feats)) / len(t_feats)
            dl = dl + ((raw - t_raw) ** 2).mean() / ((t_raw ** 2).mean() + 1e-3)
            loss = loss + args.distill * dl
        s_feats.clear()
        opt.zero_grad()
        loss.backward()
        torch.nn.utils.clip_grad_norm_(trainable, 10.0)
        opt.step()
        done = it + 1
        if done % 10 == 0:
            el = time.time() - t_start
            print(f"it {done} loss {loss.item():.3f} lr {lr:.2e} {el / (done - start):.2f} s/it", flush=True)
        timeout = args.max_minutes > 0 and time.time() - t_start > 60 * args.max_minutes
        if done % args.eval_every == 0 or done == args.iters or timeout:
            r = evaluate(model, valid_img, valid_lab)
            if args.freeze == "backbone":
                model.backbone.backbone.eval()
            score = r["person"] + r["ball"]
            history.append({"iteration": done, **{k: round(v, 4) for k, v in r.items()}})
            print(f"valid @ {done}: " + " ".join(f"{k} {v:.3f}" for k, v in r.items()), flush=True)
            if score > best_score:
                best_score = score
                torch.save({"model": model.state_dict(), "iteration": done, "valid": r, "act": args.act}, os.path.join(args.out, "best.pt"))
            save(done)
        elif done % 25 == 0:
            save(done)
        if timeout:
            print(f"stopping after {args.max_minutes} min at iteration {done}", flush=True)
            break
    print(json.dumps({"history": history, "best_score": best_score, "minutes": (time.time() - t_start) / 60}), flush=True)


if __name__ == "__main__":
    main()
