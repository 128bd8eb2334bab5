#!/usr/bin/env bash
# bench/pipeline.sh [OUT_DIR]: in one run on one machine, times decode only,
# detection only (at the analyze input size, at 10 Hz and on every frame) and
# the whole `touchline analyze` pipeline (post-match at --detection-hz 10 and
# 0, without the videos) on the DFL clip and on a 1080p clip made here from
# the SoccerTrack wide camera (ffmpeg scale of left_camera.mp4, first 5 s; not
# committed), prints the ratios, compares the strided run's tracks with the
# every-frame run's (bench/compare_tracks.py: rows kept, median position
# difference, identity switches), and runs real time on a 720p live feed
# (--live: the file read at its own rate; latency p50/p99, dropped frames).
# Each line of OUT_DIR/results.jsonl is one measurement. Needs the Release
# build (build/, with bench/pipeline_bench) and ffmpeg. BENCH_SIZE (default
# 960x544) and BENCH_MODEL (default: analyze's default detector) choose the
# detector input size and model; BENCH_CLIPS (default "dfl hd p720") the
# clips.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="${TOUCHLINE_BUILD_DIR:-$root/build}"
tl="$build/src/touchline/exe/touchline"
pb="$build/bench/pipeline_bench"
data="${TOUCHLINE_DATA_DIR:-$root/../shared/data}"
out="${1:-/tmp/touchline-bench-pipeline}"
size="${BENCH_SIZE:-960x544}"
model="${BENCH_MODEL:-}"
clips="${BENCH_CLIPS:-dfl hd p720}"
model_args=()
[ -n "$model" ] && model_args=(--model "$model")
mkdir -p "$out"
results="$out/results.jsonl"
: > "$results"

dfl="$data/videos/dfl-bundesliga-08fd33_4/08fd33_4.mp4"
hd="$out/soccertrack_left_1080p.mp4"
p720="$out/soccertrack_left_720p.mp4"
wide="$data/soccertrack-wide-cameras/left_camera.mp4"
[ -s "$hd" ] || ffmpeg -v error -y -i "$wide" -frames:v 125 -vf scale=1920:1080 -c:v libx264 -preset veryfast -crf 18 -pix_fmt yuv420p "$hd"
[ -s "$p720" ] || ffmpeg -v error -y -i "$wide" -frames:v 250 -vf scale=1280:720 -c:v libx264 -preset veryfast -crf 18 -pix_fmt yuv420p "$p720"

note() { echo "{\"clip\": \"$1\", \"what\": \"$2\", \"result\": $3}" >> "$results"; echo "$1 $2: $3"; }
summary_keys() {
  python3 -c 'import json,sys; d=json.load(open(sys.argv[1])); print(json.dumps({k: d.get(k) for k in ["frames","duration_s","wall_s","realtime_factor","detection_hz","rows","calibrated_frames","dropped_frames","latency_ms"]} | {"stage_ms_per_frame": {k: round(v["per_frame"], 2) for k, v in d["stage_ms"].items()}}))' "$1"
}

for clip in dfl hd; do
  case " $clips " in *" $clip "*) ;; *) continue ;; esac
  video="${!clip}"
  note "$clip" decode "$("$pb" decode "$video")"
  note "$clip" "detect ${size} 10 Hz" "$("$pb" detect "$video" "$size" 10 0 "$model")"
  note "$clip" "detect ${size} every frame" "$("$pb" detect "$video" "$size" 0 0 "$model")"
  for hz in 10 0; do
    rm -rf "$out/${clip}_hz$hz"
    "$tl" analyze "$video" --out "$out/${clip}_hz$hz" --no-videos --detection-hz "$hz" --size "$size" "${model_args[@]}" 2> "$out/${clip}_hz$hz.log" > /dev/null
    note "$clip" "analyze postmatch --detection-hz $hz" "$(summary_keys "$out/${clip}_hz$hz/summary.json")"
  done
  note "$clip" "strided vs every frame" "$(python3 "$root/bench/compare_tracks.py" "$out/${clip}_hz0/tracks.csv" "$out/${clip}_hz10/tracks.csv")"
done

case " $clips " in *" p720 "*)
  rm -rf "$out/live720"
  "$tl" analyze "$p720" --out "$out/live720" --mode realtime --live --no-videos "${model_args[@]}" 2> "$out/live720.log" > /dev/null
  note p720 "analyze realtime --live" "$(summary_keys "$out/live720/summary.json")" ;;
esac

python3 - "$results" <<'PY'
import json, sys
rows = [json.loads(l) for l in open(sys.argv[1])]
get = lambda clip, what: next(r["result"] for r in rows if r["clip"] == clip and r["what"].startswith(what))
for clip in sorted({r["clip"] for r in rows} - {"p720"}):
    dec, d10, dall = get(clip, "decode"), get(clip, "detect") , [r["result"] for r in rows if r["clip"] == clip and "every frame" in r["what"] and r["what"].startswith("detect")][0]
    a10, a0 = get(clip, "analyze postmatch --detection-hz 10"), get(clip, "analyze postmatch --detection-hz 0")
    cmp = get(clip, "strided vs every frame")
    print(f"{clip}: realtime factor decode {dec['realtime_factor']:.2f}, detection 10 Hz {d10['realtime_factor']:.2f} "
          f"(every frame {dall['realtime_factor']:.2f}), pipeline 10 Hz {a10['realtime_factor']:.2f} "
          f"(every frame {a0['realtime_factor']:.2f}; speed-up x{a10['realtime_factor'] / a0['realtime_factor']:.2f}), "
          f"detection_hz {a10['detection_hz']:.2f}, rows {a10['rows']} (every frame {a0['rows']}); "
          f"rows {cmp['rows_ratio']:.3f} of every-frame, median position diff {cmp['median_position_diff_m']} m, "
          f"identity switches {cmp['identity_switches']}")
if any(r["clip"] == "p720" for r in rows):
  live = get("p720", "analyze realtime --live")
  print(f"720p live: latency p50 {live['latency_ms']['p50']} ms, p99 {live['latency_ms']['p99']} ms, "
      f"dropped {live['dropped_frames']} of {live['frames'] + live['dropped_frames']} frames")
PY
