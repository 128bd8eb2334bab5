#!/usr/bin/env bash
# Installs every Debian package that building, running and testing Touchline
# needs. Idempotent: packages already installed are skipped, and `apt-get
# update` runs at most once per invocation (and only when something is missing).
set -euo pipefail

PACKAGES=(
  build-essential cmake ninja-build pkg-config git
  libfmt-dev               # string formatting (std::format is missing from GCC 12)
  libopencv-dev            # imaging, video I/O, calib3d, DNN inference (OpenCV 4.6)
  ffmpeg                   # clip cutting, HEVC/H.264 decoding via OpenCV's FFmpeg back end
  nlohmann-json3-dev       # JSON files and API
  libsqlite3-dev sqlite3   # tag store
  libpugixml-dev           # Sportscode XML import/export
  libcpp-httplib-dev       # HTTP server for `touchline serve`
  libgtest-dev libgmock-dev googletest  # unit tests
  libbenchmark-dev         # bench/
  clang-16 libclang-rt-16-dev  # Clang sanitizer build + libFuzzer targets (build.sh --sanitize-clang; doc/testing.md: why 16)
  chromium                 # web UI end-to-end tests (playwright-core drives Debian chromium)
  libpq-dev                # PostgreSQL tag store backend (libpq client)
  postgresql-15            # PostgreSQL tag store tests: a throw-away cluster (scripts/services/postgres.sh)
  slurm-wlm munge          # touchline batch --runner slurm tests: single-node Slurm (scripts/services/slurm.sh)
)
# Node.js and npm run the browser tests. Machines that already have them (for
# example from NodeSource, whose nodejs package bundles npm and conflicts
# with Debian's npm package) keep theirs; otherwise Debian's are installed.
if ! command -v node >/dev/null 2>&1; then PACKAGES+=(nodejs); fi
if ! command -v npm >/dev/null 2>&1; then PACKAGES+=(npm); fi

missing=()
for p in "${PACKAGES[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done

if [ ${#missing[@]} -gt 0 ]; then
  echo "setup: installing ${missing[*]}" >&2
  SUDO=""
  if [ "$(id -u)" -ne 0 ]; then SUDO="sudo"; fi
  $SUDO apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
fi

# Front-end test dependencies (playwright-core only; it drives Debian's chromium).
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
if [ -f "$root/web/package.json" ] && [ ! -d "$root/web/node_modules/playwright-core" ]; then
  echo "setup: npm install in web/" >&2
  (cd "$root/web" && npm install --no-audit --no-fund --loglevel=error >/dev/null)
fi
