#!/usr/bin/env bash
# Builds the robustness corpus of broken and unusual video files from the
# shared DFL clip with ffmpeg, for src/touchline/video/video_corpus_test.cc
# and src/touchline/pipeline/analyze_corpus_test.cc (which call this script;
# nothing here is committed). Short clips, so that the whole corpus takes a
# few seconds to build and to analyse.
#   scripts/make_video_corpus.sh OUT_DIR [SOURCE_CLIP]
# OUT_DIR is rebuilt only when this script, ffmpeg or the clip changed (a
# stamp file says which were used); concurrent callers wait on a lock.
#
# Case                   what it is (expected outcome in the tests)
# pts_zero_end.mp4       `ffmpeg -i 08fd33_4.mp4 -c:v libx264`: OpenCV reports 0 ms for the last
#                        two of its 169 frames (repaired: zero 2)
# pts_repeated_end.mkv   12 frames, the last with the PTS of the one before (repeated 1)
# pts_repeated_mid.mkv   12 frames, frame 5 with the PTS of frame 4 (repeated 1)
# pts_reset_mid.ts       two 8-frame MPEG-TS files concatenated: the clock goes back to 0 in
#                        the middle (zero 1, then the second part keeps its steps)
# pts_jump_mid.ts        the same with the second part 1 h later (jump 1)
# vfr.mkv                12 frames, 40 ms steps then 120 ms steps (kept exactly)
# wrong_rate.mkv         12 frames 80 ms apart in a container declaring 25 fps (times from PTS)
# truncated.mp4          25 frames cut at 60 % of the bytes (the frames before the cut)
# corrupt_mid.mp4        25 frames, 4000 bytes overwritten a third of the way in (frames skipped
#                        and counted as decode errors)
# size_853x480.mp4       odd width (4:4:4 H.264)
# size_1x1.mp4           one pixel
# size_7680x128.mp4      8K wide
# rotated_90.mp4         320x180 with a 90 degree display matrix (decoded upright: 180x320)
# interlaced.mkv         MPEG-2, top field first
# audio_only.mp4         AAC, no video stream (error)
# zero_length.mp4        0 bytes (error)
# not_video.mp4          a text file (error)
set -euo pipefail

if [ $# -lt 1 ]; then
  echo "usage: $0 OUT_DIR [SOURCE_CLIP]" >&2
  exit 2
fi
out="$1"
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
data="${TOUCHLINE_DATA_DIR:-$root/../shared/data}"
clip="${2:-$data/videos/dfl-bundesliga-08fd33_4/08fd33_4.mp4}"
if [ ! -f "$clip" ]; then
  echo "$0: source clip not found: $clip (set TOUCHLINE_DATA_DIR)" >&2
  exit 1
fi
if ! command -v ffmpeg >/dev/null; then
  echo "$0: ffmpeg not found (scripts/setup.sh installs it)" >&2
  exit 1
fi

stamp="script $(sha256sum "${BASH_SOURCE[0]}" | cut -c1-16); $(ffmpeg -version | head -1); clip $(stat -c %s "$clip") bytes"
mkdir -p "$(dirname "$out")"
exec 9>"$out.lock"
flock 9
if [ -f "$out/STAMP" ] && [ "$(cat "$out/STAMP")" = "$stamp" ]; then
  exit 0
fi

tmp="$out.tmp.$$"
rm -rf "$tmp"
mkdir -p "$tmp"
trap 'rm -rf "$tmp"' EXIT
ff() { ffmpeg -nostdin -hide_banner -loglevel error -y "$@"; }
small="scale=320:180"

ff -i "$clip" -c:v libx264 "$tmp/pts_zero_end.mp4"

# Timestamps are edited on the packets (setts), after encoding, so that the
# encoder does not refuse them; Matroska accepts equal timestamps.
ff -i "$clip" -frames:v 12 -vf "$small" -c:v mpeg4 -q:v 4 "$tmp/base.mkv"
ff -i "$tmp/base.mkv" -c copy -bsf:v "setts=pts=if(eq(N\,11)\,PREV_INPTS\,PTS):dts=if(eq(N\,11)\,PREV_INDTS\,DTS)" \
  "$tmp/pts_repeated_end.mkv"
ff -i "$tmp/base.mkv" -c copy -bsf:v "setts=pts=if(eq(N\,5)\,PREV_INPTS\,PTS):dts=if(eq(N\,5)\,PREV_INDTS\,DTS)" \
  "$tmp/pts_repeated_mid.mkv"
rm "$tmp/base.mkv"

ff -i "$clip" -frames:v 8 -vf "$small" -c:v mpeg4 -q:v 4 -f mpegts "$tmp/a.ts"
ff -ss 1 -i "$clip" -frames:v 8 -vf "$small" -c:v mpeg4 -q:v 4 -f mpegts "$tmp/b.ts"
ff -ss 1 -i "$clip" -frames:v 8 -vf "$small" -c:v mpeg4 -q:v 4 -output_ts_offset 3600 -f mpegts "$tmp/c.ts"
cat "$tmp/a.ts" "$tmp/b.ts" >"$tmp/pts_reset_mid.ts"
cat "$tmp/a.ts" "$tmp/c.ts" >"$tmp/pts_jump_mid.ts"
rm "$tmp/a.ts" "$tmp/b.ts" "$tmp/c.ts"

ff -i "$clip" -frames:v 12 -vf "$small,setpts='if(lt(N,6),N,3*N-12)/(25*TB)'" -fps_mode passthrough \
  -c:v mpeg4 -q:v 4 "$tmp/vfr.mkv"
ff -i "$clip" -frames:v 12 -vf "$small,setpts='2*N/(25*TB)'" -fps_mode passthrough -r 25 \
  -c:v mpeg4 -q:v 4 "$tmp/wrong_rate.mkv"

ff -i "$clip" -frames:v 25 -vf "$small" -c:v libx264 -g 5 -movflags +faststart "$tmp/whole.mp4"
size=$(stat -c %s "$tmp/whole.mp4")
head -c $((size * 6 / 10)) "$tmp/whole.mp4" >"$tmp/truncated.mp4"
cp "$tmp/whole.mp4" "$tmp/corrupt_mid.mp4"
head -c 4000 /dev/zero | tr '\0' '\377' |
  dd of="$tmp/corrupt_mid.mp4" bs=1 seek=$((size / 3)) conv=notrunc status=none
rm "$tmp/whole.mp4"

ff -i "$clip" -frames:v 6 -vf scale=853:480 -c:v libx264 -pix_fmt yuv444p "$tmp/size_853x480.mp4"
ff -i "$clip" -frames:v 6 -vf scale=1:1 -c:v libx264 -pix_fmt yuv444p "$tmp/size_1x1.mp4"
ff -i "$clip" -frames:v 6 -vf scale=7680:128 -c:v libx264 "$tmp/size_7680x128.mp4"
ff -i "$clip" -frames:v 6 -vf "$small" -c:v libx264 "$tmp/upright.mp4"
ff -i "$tmp/upright.mp4" -c copy -metadata:s:v:0 rotate=90 "$tmp/rotated_90.mp4"
rm "$tmp/upright.mp4"
ff -i "$clip" -frames:v 12 -vf "$small,tinterlace=interleave_top,setfield=tff" -flags +ildct+ilme \
  -c:v mpeg2video "$tmp/interlaced.mkv"

ff -f lavfi -i "sine=frequency=440:duration=1" -c:a aac "$tmp/audio_only.mp4"
: >"$tmp/zero_length.mp4"
printf 'This is not a video.\nIt is a text file that was given a video name.\n' >"$tmp/not_video.mp4"

echo "$stamp" >"$tmp/STAMP"
rm -rf "$out"
mv "$tmp" "$out"
trap - EXIT
