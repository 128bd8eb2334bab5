#!/usr/bin/env bash
# Runs the libFuzzer targets of fuzz/ (doc/testing.md "Fuzzing").
# usage: scripts/fuzz.sh [--seconds N | --runs N] [--keep-corpus] [--binary PATH] [--seeds DIR]
#                        [--work DIR] [TARGET...]
# Default: every target for 3 s from a fresh corpus with a fixed seed.
# --runs N instead tries exactly N inputs per target (fixed seed): the same
# inputs on any machine at any load, which is what ctest's fuzz tests run. Nightly: --seconds 600 --keep-corpus keeps the
# corpus each target grew in WORK/NAME/corpus for the next night.
# A crash, leak, sanitizer report or timeout fails the run; the input is left
# in WORK/NAME/ (crash-*, leak-*, timeout-*): minimise it with
# `touchline_fuzz --target=NAME -minimize_crash=1 FILE`, fix the bug, and
# commit the input under fuzz/regressions/NAME/ so that every run replays it.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="${TOUCHLINE_ASAN_CLANG_BUILD_DIR:-$root/build-asan-clang}"
binary="$build/fuzz/touchline_fuzz"
seeds="$build/fuzz/seeds"
work="$build/fuzz"
seconds=3
runs=0
keep=0
targets=()
while [ $# -gt 0 ]; do
  case "$1" in
    --seconds) seconds="$2"; shift 2 ;;
    --runs) runs="$2"; shift 2 ;;
    --keep-corpus) keep=1; shift ;;
    --binary) binary="$2"; shift 2 ;;
    --seeds) seeds="$2"; shift 2 ;;
    --work) work="$2"; shift 2 ;;
    -h|--help) sed -n 2,13p "$0"; exit 0 ;;
    -*) echo "fuzz.sh: unknown option $1" >&2; exit 2 ;;
    *) targets+=("$1"); shift ;;
  esac
done
if [ ! -x "$binary" ]; then
  echo "fuzz.sh: no fuzz binary at $binary; build it with scripts/build.sh --sanitize-clang touchline_fuzz" >&2
  exit 2
fi
if [ ${#targets[@]} -eq 0 ]; then
  for f in "$root"/fuzz/*_fuzz.cc; do n="$(basename "$f" .cc)"; targets+=("${n%_fuzz}"); done
fi
if [ ! -d "$seeds" ]; then "$root/scripts/make_fuzz_seeds.sh" "$seeds"; fi

export ASAN_OPTIONS="${ASAN_OPTIONS:-detect_leaks=1:abort_on_error=1:halt_on_error=1}"
export UBSAN_OPTIONS="${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}"
status=0
for name in "${targets[@]}"; do
  dir="$work/$name"
  if [ "$keep" -eq 0 ]; then rm -rf "$dir/corpus"; fi
  mkdir -p "$dir/corpus"
  corpora=("$dir/corpus")
  for c in "$root/fuzz/regressions/$name" "$root/fuzz/seeds/$name" "$seeds/$name"; do
    if [ -d "$c" ]; then corpora+=("$c"); fi
  done
  if [ "$runs" -gt 0 ]; then budget=(-runs="$runs"); what="$runs inputs"; else budget=(-max_total_time="$seconds"); what="${seconds} s"; fi
  echo "fuzz.sh: $name for $what (${corpora[*]})"
  # -timeout: an input that takes 10 s is a hang; -rss_limit_mb: one that
  # needs 2.5 GB is a memory blow-up. Both count as failures.
  if ! "$binary" --target="$name" -seed=1 "${budget[@]}" -timeout=10 \
       -rss_limit_mb=2560 -print_final_stats=1 -artifact_prefix="$dir/" "${corpora[@]}"; then
    echo "fuzz.sh: $name FAILED; the input is in $dir/" >&2
    status=1
  fi
done
exit $status
