#!/usr/bin/env bash
# Configures and builds Touchline. usage: scripts/build.sh [--sanitize|--sanitize-clang] [cmake targets...]
# Release build in build/, address+undefined sanitizer build in build-asan/;
# --sanitize-clang: the same sanitizer build with Clang 16 plus the libFuzzer
# targets (fuzz/, doc/testing.md) in build-asan-clang/.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build_dir="${TOUCHLINE_BUILD_DIR:-$root/build}"
cmake_args=(-DCMAKE_BUILD_TYPE=Release)
if [ "${1:-}" = "--sanitize" ]; then
  shift
  build_dir="${TOUCHLINE_ASAN_BUILD_DIR:-$root/build-asan}"
  # -O1 with line tables only (-g1): sanitizer reports keep file:line stack
  # traces, and the build is about a third faster than RelWithDebInfo on CI.
  cmake_args=(-DCMAKE_BUILD_TYPE=Debug "-DCMAKE_CXX_FLAGS_DEBUG=-O1 -g1" -DTOUCHLINE_SANITIZE=ON
              -DTOUCHLINE_BUILD_BENCH=OFF)
elif [ "${1:-}" = "--sanitize-clang" ]; then
  shift
  build_dir="${TOUCHLINE_ASAN_CLANG_BUILD_DIR:-$root/build-asan-clang}"
  cmake_args=(-DCMAKE_CXX_COMPILER=clang++-16 -DCMAKE_BUILD_TYPE=Debug "-DCMAKE_CXX_FLAGS_DEBUG=-O1 -g1"
              -DTOUCHLINE_SANITIZE=ON -DTOUCHLINE_FUZZ=ON -DTOUCHLINE_BUILD_BENCH=OFF)
fi
# TOUCHLINE_PCH=1: precompiled system headers in a tree configured now
# (doc/testing.md "Build time"; opt-in until a whole CI run has used them).
if [ "${TOUCHLINE_PCH:-0}" = 1 ]; then cmake_args+=(-DTOUCHLINE_PCH=ON); fi
generator=()
if command -v ninja >/dev/null 2>&1; then generator=(-G Ninja); fi
if [ ! -f "$build_dir/CMakeCache.txt" ]; then
  cmake -S "$root" -B "$build_dir" "${generator[@]}" "${cmake_args[@]}" >/dev/null
fi
jobs="${TOUCHLINE_JOBS:-$(nproc)}"
if [ $# -gt 0 ]; then
  cmake --build "$build_dir" -j "$jobs" --target "$@"
else
  cmake --build "$build_dir" -j "$jobs"
fi
