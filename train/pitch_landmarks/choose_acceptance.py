#!/usr/bin/env python3
"""Chooses the image calibrator's acceptance thresholds (calib/image_calibration.h)
from a per-image evaluation of the landmark model on the *train* split:

    build/src/touchline/exe/touchline eval calibration --from-image \
        --dataset ../shared/data/pitch-keypoints --split train --method model \
        --per-image --json > /tmp/train_per_image.json
    /usr/bin/python3 train/pitch_landmarks/choose_acceptance.py /tmp/train_per_image.json

Each image's `model_attempt` (the model's fit, also when it was refused)
holds the figures the acceptance test reads: landmarks, inliers, precision,
precision_wide, supported_markings, and the fit's mean keypoint error at
1920x1080 (mean_px). The rule, as in ImageCalibrator:

    inliers >= min_inliers and inliers >= min_inlier_share * landmarks and
    ((precision >= min_precision and supported_markings >= min_supported_markings)
     or (inliers >= min_strong_inliers and precision_wide >= min_strong_precision_wide))

A grid over the six thresholds; the choice is the rule that accepts the most
images while at least --min-correct-share (0.97) of those accepted are correct
(mean error <= 20 px); ties go to fewer wrong ones, then to the stricter rule.
model_attempt holds the fit whatever the thresholds the evaluation ran with,
so any rule can be replayed from one run. Prints the chosen rule and the
runners-up as JSON.
Deterministic (no randomness).
"""
import argparse
import itertools
import json
import sys


def accepts(a, r):
    if a is None or a.get("landmarks", 0) <= 0:
        return False
    inl, lm = a.get("inliers", 0), a.get("landmarks", 0)
    if inl < r["min_inliers"] or inl < r["min_inlier_share"] * lm:
        return False
    lines = a.get("precision", 0) >= r["min_precision"] and a.get("supported_markings", 0) >= r["min_supported_markings"]
    strong = inl >= r["min_strong_inliers"] and a.get("precision_wide", 0) >= r["min_strong_precision_wide"]
    return lines or strong


def strictness(r):
    return (r["min_inliers"], r["min_inlier_share"], r["min_precision"], r["min_supported_markings"],
            -r["min_strong_inliers"], r["min_strong_precision_wide"])


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("per_image_json")
    ap.add_argument("--min-correct-share", type=float, default=0.97)
    ap.add_argument("--correct-px", type=float, default=20.0)
    ap.add_argument("--top", type=int, default=5)
    args = ap.parse_args()
    d = json.load(open(args.per_image_json))
    if d.get("split") not in (None, "train"):
        print(f"warning: split is {d.get('split')!r}: thresholds are meant to be chosen on train", file=sys.stderr)
    attempts = [im.get("model_attempt") for im in d["per_image"]]
    correct = [a is not None and a.get("mean_px") is not None and a["mean_px"] <= args.correct_px for a in attempts]
    grid = {
        "min_inliers": [5, 6, 7, 8],
        "min_inlier_share": [0.3, 0.4, 0.5, 0.6, 0.7],
        "min_precision": [0.2, 0.25, 0.3, 0.35, 0.4, 0.5],
        "min_supported_markings": [1, 2, 3, 4],
        "min_strong_inliers": [8, 10, 12, 15, 1000],
        "min_strong_precision_wide": [0.1, 0.2, 0.3],
    }
    keys = list(grid)
    scored = []
    for values in itertools.product(*(grid[k] for k in keys)):
        r = dict(zip(keys, values))
        acc = [i for i, a in enumerate(attempts) if accepts(a, r)]
        ok = sum(correct[i] for i in acc)
        if not acc or ok / len(acc) < args.min_correct_share:
            continue
        scored.append(((len(acc), -(len(acc) - ok), strictness(r)), r, len(acc), ok))
    if not scored:
        print("no rule of the grid reaches the correct share", file=sys.stderr)
        return 1
    scored.sort(key=lambda s: s[0], reverse=True)
    out = {
        "images": len(attempts),
        "fits_within_correct_px": sum(correct),
        "min_correct_share": args.min_correct_share,
        "chosen": {"rule": scored[0][1], "accepted": scored[0][2], "correct": scored[0][3]},
        "runners_up": [{"rule": s[1], "accepted": s[2], "correct": s[3]} for s in scored[1:args.top]],
    }
    print(json.dumps(out, indent=1))
    return 0


if __name__ == "__main__":
    sys.exit(main())
