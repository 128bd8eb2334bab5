#!/usr/bin/env bash
# Runs bench/tag_store_bench on SQLite and on a throw-away PostgreSQL 15
# cluster (scripts/services/postgres.sh with TOUCHLINE_PG_DURABLE=1: fsync
# and synchronous commit on, as SQLite's synchronous=FULL, so both backends
# flush every commit to disk).
# usage: bench/tag_store_bench.sh [BUILD_DIR] [benchmark flags...]
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="${1:-$root/build}"
shift || true
dir="$(mktemp -d /tmp/tl-bench-pg-XXXXXX)"
trap '"$root/scripts/services/postgres.sh" stop "$dir"; rm -rf "$dir"' EXIT
TOUCHLINE_PG_DURABLE=1 "$root/scripts/services/postgres.sh" start "$dir" >/dev/null
export TOUCHLINE_BENCH_PG_URI="$("$root/scripts/services/postgres.sh" createdb "$dir" bench)"
"$build/bench/tag_store_bench" "$@"
