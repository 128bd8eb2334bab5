#!/usr/bin/env bash
# Builds the seed corpora of the fuzz targets (fuzz/, doc/testing.md) from
# the shared data: small excerpts of real files, one folder per target.
# usage: scripts/make_fuzz_seeds.sh OUT_DIR
# Data from TOUCHLINE_DATA_DIR (default ../shared/data beside the project).
# Hand-made seeds of Touchline's own formats are in fuzz/seeds/ (committed);
# nothing here is copied into the repository.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
out="${1:?usage: make_fuzz_seeds.sh OUT_DIR}"
data="${TOUCHLINE_DATA_DIR:-$root/../shared/data}"
for need in mot-challenge kloppy-testfiles metrica-events soccertrack-wide-cameras \
            football-players-detection pitch-keypoints motmetrics-fixtures; do
  if [ ! -d "$data/$need" ]; then
    echo "make_fuzz_seeds: missing $data/$need (set TOUCHLINE_DATA_DIR to the shared data)" >&2
    exit 1
  fi
done
rm -rf "$out"
mkdir -p "$out"/{mot,sportscode,metrica_events,metrica_tracking,cvat,yolo_labels,yolo_yaml,tag_csv}

# MOT: ground truth, public detections, a tracker's output, seqinfo.ini.
head -n 40 "$data/mot-challenge/MOT17-train/MOT17-02-FRCNN/gt/gt.txt" > "$out/mot/mot17_gt.txt"
head -n 40 "$data/mot-challenge/MOT15-train/ADL-Rundle-6/gt/gt.txt" > "$out/mot/mot15_gt.txt"
cp "$data/mot-challenge/MOT15-train/ADL-Rundle-6/seqinfo.ini" "$out/mot/seqinfo.ini"
for f in "$data"/motmetrics-fixtures/TUD-Campus/*.txt; do
  head -n 40 "$f" > "$out/mot/tud_campus_$(basename "$f")"
done

# Sportscode XML (kloppy's fixture, 1.5 kB).
cp "$data/kloppy-testfiles/code_xml.xml" "$out/sportscode/"

# Metrica events: CSV heads and the first events of the JSON files.
head -n 30 "$data/metrica-events/data/Sample_Game_1/Sample_Game_1_RawEventsData.csv" \
  > "$out/metrica_events/game1.csv"
node -e '
  const fs = require("fs");
  const [src, dst] = process.argv.slice(1);
  const j = JSON.parse(fs.readFileSync(src, "utf8"));
  j.data = j.data.slice(0, 6);
  fs.writeFileSync(dst, JSON.stringify(j, null, 1));
' "$data/metrica-events/data/Sample_Game_3/Sample_Game_3_events.json" "$out/metrica_events/game3.json"
cp "$out/metrica_events/game1.csv" "$out/tag_csv/metrica_game1.csv"

# Metrica tracking: home CSV, separator, away CSV; EPTS: metadata, separator, data.
{ head -n 12 "$data/kloppy-testfiles/metrica_home.csv"; printf '\n====\n'
  head -n 12 "$data/kloppy-testfiles/metrica_away.csv"; } > "$out/metrica_tracking/csv"
{ cat "$data/kloppy-testfiles/epts_metrica_metadata.xml"; printf '\n====\n'
  head -n 6 "$data/kloppy-testfiles/epts_metrica_tracking.txt"; } > "$out/metrica_tracking/epts"

# CVAT point annotations of the SoccerTrack wide cameras.
cp "$data"/soccertrack-wide-cameras/*_keypoints.xml "$out/cvat/"

# YOLO labels (boxes; pitch keypoints) and data.yaml. `sed -n 1,Np`, not
# `head -n N`: head exits after N lines, and sort, still writing, is killed
# by SIGPIPE, which pipefail turns into a silent failure of this script
# (it failed the fuzz.seeds fixture, and so every fuzz test, now and then).
find "$data/football-players-detection/train/labels" -name '*.txt' | sort | sed -n 1,3p |
  while read -r f; do cp "$f" "$out/yolo_labels/boxes_$(basename "$f")"; done
find "$data/pitch-keypoints/train/labels" -name '*.txt' | sort | sed -n 1,2p |
  while read -r f; do cp "$f" "$out/yolo_labels/keypoints_$(basename "$f")"; done
cp "$data/football-players-detection/data.yaml" "$out/yolo_yaml/players.yaml"
cp "$data/pitch-keypoints/data.yaml" "$out/yolo_yaml/keypoints.yaml"

echo "make_fuzz_seeds: $(find "$out" -type f | wc -l) seed files in $out"
