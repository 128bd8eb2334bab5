#!/usr/bin/env bash
# Pose accuracy and cost in one run on one machine: COCO OKS AP of the pose
# model on pose-coco-mini (ground-truth and detected boxes, with and without
# the flip test), and the cost of `analyze --pose` on the DFL clip against
# the same run without it. usage: bench/pose_eval.sh [BUILD_DIR]
# Figures go to bench/RESULTS.md ("Pose") with the machine and date.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
T="${1:-$root/build}/src/touchline/exe/touchline"
D="${TOUCHLINE_DATA_DIR:-$root/../shared/data}"
out="$(mktemp -d)"
trap 'rm -rf "$out"' EXIT
echo "machine: $(nproc) cores, load $(cut -d' ' -f1-3 /proc/loadavg), $(date -u +%F)"
for args in "--boxes gt" "--boxes gt --flip" "--boxes gt --decoding quarter" "--boxes detected" "--boxes detected --flip"; do
  echo "eval pose $args: $("$T" eval pose --dataset "$D/pose-coco-mini" $args 2>/dev/null)"
done
clip="$D/videos/dfl-bundesliga-08fd33_4/08fd33_4.mp4"
frames="${POSE_BENCH_FRAMES:-60}"
for pose in "" "--pose"; do
  start=$(date +%s.%N)
  "$T" analyze "$clip" --out "$out/run$pose" --max-frames "$frames" --no-videos $pose 2>/dev/null >/dev/null
  end=$(date +%s.%N)
  python3 - "$out/run$pose/summary.json" "$start" "$end" "$pose" <<'PY'
import json, sys
j = json.load(open(sys.argv[1]))
wall = float(sys.argv[3]) - float(sys.argv[2])
line = f"analyze {sys.argv[4] or '(no pose)'}: {j['frames']} frames, wall {wall:.1f} s"
p = j.get("pose")
if p:
    line += (f", poses {p['poses']} ({p['reliable_poses']} reliable), {p['ms_per_person']:.1f} ms/person, "
             f"{p['ms_per_frame']:.0f} ms/frame, stage pose {j['stage_ms']['pose']['total'] / 1000:.1f} s")
print(line)
PY
done
