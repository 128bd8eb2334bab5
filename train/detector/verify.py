"""Checks that the PyTorch YOLOX-nano and an ONNX file give the same outputs on
a real frame: the raw output tensor against OpenCV DNN (cv2.dnn, the runtime
Touchline uses), and the decoded boxes against `touchline detect` (the C++
letterbox + YOLOX decode + NMS).

    /usr/bin/python3 train/detector/verify.py [--onnx M] [--pt best.pt] [--classes 80|4] [--act relu] \
        [--image frame.png] [--touchline build/src/touchline/exe/touchline]

Without --pt the PyTorch model gets the ONNX file's own weights (the check
that the re-created architecture is YOLOX-nano); with --pt the fine-tuned
checkpoint (the check that the exported file is that model).
"""

import argparse
import json
import os
import subprocess
import sys
import tempfile

import cv2
import numpy as np
import torch

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import train as T  # noqa: E402
from yolox import YOLOX, load_onnx_weights  # noqa: E402


def main():
    here = os.path.dirname(os.path.abspath(__file__))
    root = os.path.join(here, "..", "..")
    shared = os.path.join(root, "..", "shared")
    ap = argparse.ArgumentParser()
    ap.add_argument("--onnx", default=os.path.join(shared, "models", "yolox-nano-coco", "yolox_nano.onnx"))
    ap.add_argument("--pt", default="")
    ap.add_argument("--card", default="")
    ap.add_argument("--classes", type=int, default=80)
    ap.add_argument("--act", default="", help="silu or relu (default: the checkpoint's; without --pt silu, the COCO file's)")
    ap.add_argument("--image", default="")
    ap.add_argument("--size", default="960x544")
    ap.add_argument("--conf", type=float, default=0.3)
    ap.add_argument("--touchline", default=os.path.join(root, "build", "src", "touchline", "exe", "touchline"))
    args = ap.parse_args()
    w, h = map(int, args.size.split("x"))
    torch.set_num_threads(2)

    ck = torch.load(args.pt) if args.pt else None
    # The checkpoint says its activation (train.py --act); the COCO file is SiLU.
    act = args.act or (ck.get("act", "silu") if ck else "silu")
    model = YOLOX(args.classes, act=act).eval()
    if ck:
        model.load_state_dict(ck["model"])
    else:
        load_onnx_weights(model, args.onnx, trailing_ok=True)
    tmp = tempfile.mkdtemp()
    image_path = args.image
    if not image_path:
        # A real broadcast frame: frame 50 of the DFL clip.
        cap = cv2.VideoCapture(os.path.join(shared, "data", "videos", "dfl-bundesliga-08fd33_4", "08fd33_4.mp4"))
        for _ in range(51):
            ok, frame = cap.read()
        if not ok:
            raise SystemExit("cannot read the DFL clip")
        image_path = os.path.join(tmp, "frame.png")
        cv2.imwrite(image_path, frame)
    img = cv2.imread(image_path)
    lb, s = T.letterbox(img, w, h)
    blob = lb.transpose(2, 0, 1)[None].astype(np.float32)
    net = cv2.dnn.readNetFromONNX(args.onnx)
    net.setInput(blob)
    # A file with a ball head (ball_head.py) has a second, 4-D output: the
    # detector's is the 3-D one; the head is checked by ball_head.py --export.
    outs = net.forward(net.getUnconnectedOutLayersNames())
    ref = next(o for o in outs if o.ndim == 3)
    ball_head = any(o.ndim == 4 for o in outs)
    with torch.no_grad():
        out = model(torch.from_numpy(blob)).numpy()
    tensor_diff = float(np.abs(ref - out).max())

    # Decoded boxes: PyTorch + Python decode/NMS against touchline detect.
    py = T.detect(model, img, w, h, conf=args.conf)
    cmd = [args.touchline, "detect", "--model", args.onnx, "--input", image_path, "--out",
           os.path.join(tmp, "d.jsonl"), "--size", args.size, "--conf", str(args.conf)]
    if args.card:
        cmd += ["--card", args.card]
    subprocess.run(cmd, check=True, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    cc = json.loads(open(os.path.join(tmp, "d.jsonl")).readline())["detections"]
    if ball_head:  # Touchline's balls come from the head there.
        cc = [d for d in cc if d.get("role") != "ball"]
        py = py[py[:, 0] != 0]
    # Match each C++ box to the nearest Python box.
    worst, unmatched = 0.0, 0
    for d in cc:
        x, y, bw, bh = d["bbox"]
        box = np.array([x, y, x + bw, y + bh])
        if len(py) == 0:
            unmatched += 1
            continue
        diffs = np.abs(py[:, 2:6] - box).max(1)
        k = int(diffs.argmin())
        if diffs[k] > 1.0:
            unmatched += 1
        worst = max(worst, float(diffs[k]))
    # COCO: only person (0) and sports ball (32) are Touchline roles.
    py_roles = py if args.classes != 80 else py[np.isin(py[:, 0], [0, 32])]
    print(json.dumps({"onnx": args.onnx, "image": image_path, "size": args.size,
                      "max_abs_diff_pytorch_vs_cv2dnn": tensor_diff, "max_abs_output": float(np.abs(ref).max()),
                      "detections_cpp": len(cc), "detections_pytorch": int(len(py_roles)),
                      "cpp_boxes_without_pytorch_box_within_1px": unmatched,
                      "max_box_diff_px": worst}, indent=1))


if __name__ == "__main__":
    main()
