#!/usr/bin/env python3
"""Compares the tracks.csv of a strided run with that of an every-frame run
(the reference): rows kept, median difference of matched positions (m on the
pitch where both have one, px of the foot point otherwise) and identity
switches, counted as in CLEAR MOT with the reference as the truth: a
reference track whose matched track id changes from one matched frame to the
next. Rows are matched frame by frame, greedily by box IoU >= 0.5, players,
goalkeepers and referees only (the ball has its own tracker).
usage: compare_tracks.py REFERENCE/tracks.csv STRIDED/tracks.csv  (one JSON line)"""
import csv
import json
import statistics
import sys


def read(path):
    frames = {}
    with open(path, newline="") as f:
        for r in csv.DictReader(f):
            if r["role"] == "ball":
                continue
            box = tuple(float(r[k]) for k in ("bbox_x_px", "bbox_y_px", "bbox_w_px", "bbox_h_px"))
            xm = float(r["x_m"]) if r.get("x_m") else None
            ym = float(r["y_m"]) if r.get("y_m") else None
            foot = (float(r["foot_x_px"]), float(r["foot_y_px"]))
            frames.setdefault(int(r["frame"]), []).append((int(r["track_id"]), box, xm, ym, foot))
    return frames


def iou(a, b):
    ax2, ay2, bx2, by2 = a[0] + a[2], a[1] + a[3], b[0] + b[2], b[1] + b[3]
    w = min(ax2, bx2) - max(a[0], b[0])
    h = min(ay2, by2) - max(a[1], b[1])
    if w <= 0 or h <= 0:
        return 0.0
    inter = w * h
    return inter / (a[2] * a[3] + b[2] * b[3] - inter)


def main():
    ref, run = read(sys.argv[1]), read(sys.argv[2])
    diffs_m, diffs_px, matched = [], [], 0
    last_match = {}
    switches = 0
    for frame, rows in ref.items():
        pairs = []
        for i, r in enumerate(rows):
            for j, s in enumerate(run.get(frame, [])):
                v = iou(r[1], s[1])
                if v >= 0.5:
                    pairs.append((v, i, j))
        pairs.sort(reverse=True)
        used_i, used_j = set(), set()
        for v, i, j in pairs:
            if i in used_i or j in used_j:
                continue
            used_i.add(i)
            used_j.add(j)
            r, s = rows[i], run[frame][j]
            matched += 1
            if r[2] is not None and s[2] is not None:
                diffs_m.append(((r[2] - s[2]) ** 2 + (r[3] - s[3]) ** 2) ** 0.5)
            diffs_px.append(((r[4][0] - s[4][0]) ** 2 + (r[4][1] - s[4][1]) ** 2) ** 0.5)
            if r[0] in last_match and last_match[r[0]] != s[0]:
                switches += 1
            last_match[r[0]] = s[0]
    n_ref = sum(len(v) for v in ref.values())
    n_run = sum(len(v) for v in run.values())
    print(json.dumps({
        "reference_rows": n_ref,
        "rows": n_run,
        "rows_ratio": round(n_run / n_ref, 4) if n_ref else None,
        "matched_rows": matched,
        "matched_share_of_reference": round(matched / n_ref, 4) if n_ref else None,
        "median_position_diff_m": round(statistics.median(diffs_m), 4) if diffs_m else None,
        "median_foot_diff_px": round(statistics.median(diffs_px), 3) if diffs_px else None,
        "identity_switches": switches,
        "reference_tracks": len({r[0] for v in ref.values() for r in v}),
        "tracks": len({r[0] for v in run.values() for r in v}),
    }))


if __name__ == "__main__":
    main()
