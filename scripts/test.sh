#!/usr/bin/env bash
# Sets up, builds and runs all tests (unit, whole-command and browser tests,
# all registered with CTest). usage: scripts/test.sh [--sanitize|--sanitize-gcc] [ctest args...]
# --sanitize builds the Clang 16 sanitizer tree (-fsanitize=address,undefined,
# with the libFuzzer targets; build-asan-clang/) and runs the same tests there
# plus each fuzz target for a few seconds (label fuzz; doc/testing.md); any
# sanitizer report or crash fails the test. --sanitize-gcc: the same unit
# tests in the GCC sanitizer tree (build-asan/), without the fuzz targets.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
"$root/scripts/setup.sh"
build_dir="${TOUCHLINE_BUILD_DIR:-$root/build}"
sanitize=""
case "${1:-}" in
  --sanitize) sanitize=clang; build_dir="${TOUCHLINE_ASAN_CLANG_BUILD_DIR:-$root/build-asan-clang}"; shift ;;
  --sanitize-gcc) sanitize=gcc; build_dir="${TOUCHLINE_ASAN_BUILD_DIR:-$root/build-asan}"; shift ;;
esac
if [ -n "$sanitize" ]; then
  if [ "$sanitize" = clang ]; then
    "$root/scripts/build.sh" --sanitize-clang
  else
    "$root/scripts/build.sh" --sanitize
  fi
  export ASAN_OPTIONS="detect_leaks=1:abort_on_error=1:halt_on_error=1"
  export UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1"
  # Clang's sanitizer runtime prints bare addresses unless it is told where
  # llvm-symbolizer is (Debian 12 has it as llvm-symbolizer-16 or -14).
  if [ -z "${ASAN_SYMBOLIZER_PATH:-}" ]; then
    for s in /usr/lib/llvm-16/bin/llvm-symbolizer /usr/lib/llvm-14/bin/llvm-symbolizer; do
      if [ -x "$s" ]; then export ASAN_SYMBOLIZER_PATH="$s" UBSAN_SYMBOLIZER_PATH="$s"; break; fi
    done
  fi
  # Browser tests exercise the same server code as the unit tests; under the
  # sanitizer they run only in the Release pass.
  set -- -LE browser "$@"
else
  "$root/scripts/build.sh"
fi
cd "$build_dir"
ctest --output-on-failure -j "${TOUCHLINE_JOBS:-$(nproc)}" "$@"
