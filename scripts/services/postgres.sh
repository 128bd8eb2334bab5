#!/usr/bin/env bash
# Starts or stops a throw-away PostgreSQL 15 cluster (Debian postgresql-15)
# for tests, benchmarks and trials: initdb in DIR, the server listening only
# on a unix socket in DIR (no TCP port to collide on), trust authentication
# for the one role "touchline". Run as root, the cluster belongs to the
# unprivileged user TOUCHLINE_PG_OS_USER (default: nobody), as PostgreSQL
# refuses to run as root.
# usage: scripts/services/postgres.sh start DIR      (prints TOUCHLINE_PG_URI=...)
#        scripts/services/postgres.sh createdb DIR NAME   (prints the database URI)
#        scripts/services/postgres.sh stop DIR
# Durability is off (fsync=off) for tests; TOUCHLINE_PG_DURABLE=1 keeps
# PostgreSQL's defaults (fsync, synchronous_commit) for benchmarks.
set -euo pipefail
cmd="${1:?usage: postgres.sh start|createdb|stop DIR [NAME]}"
dir="${2:?usage: postgres.sh start|createdb|stop DIR [NAME]}"
bin="${TOUCHLINE_PG_BIN:-/usr/lib/postgresql/15/bin}"
os_user="${TOUCHLINE_PG_OS_USER:-nobody}"

as_owner() {
  if [ "$(id -u)" -eq 0 ]; then
    setpriv --reuid="$os_user" --regid="$(id -g "$os_user")" --clear-groups -- "$@"
  else
    "$@"
  fi
}

fail() {
  echo "postgres.sh: $*" >&2
  [ -f "$dir/server.log" ] && { echo "--- $dir/server.log (last lines)" >&2; tail -n 20 "$dir/server.log" >&2; }
  exit 1
}

uri() { echo "postgresql://touchline@/$1?host=$dir"; }

case "$cmd" in
  start)
    [ -x "$bin/initdb" ] || fail "$bin/initdb not found (install postgresql-15: scripts/setup.sh)"
    mkdir -p "$dir"
    dir="$(cd "$dir" && pwd)"
    [ "${#dir}" -lt 90 ] || fail "'$dir' is too long for a unix socket path (keep it under 90 characters)"
    if [ "$(id -u)" -eq 0 ]; then
      id "$os_user" >/dev/null 2>&1 || fail "user '$os_user' does not exist (set TOUCHLINE_PG_OS_USER)"
      chown "$os_user" "$dir"
    fi
    if [ ! -f "$dir/data/PG_VERSION" ]; then
      as_owner "$bin/initdb" -D "$dir/data" -U touchline --auth=trust -E UTF8 --locale=C.UTF-8 \
        --no-sync >"$dir/initdb.log" 2>&1 || { cat "$dir/initdb.log" >&2; fail "initdb failed"; }
    fi
    durability="-c fsync=off -c synchronous_commit=off -c full_page_writes=off"
    [ "${TOUCHLINE_PG_DURABLE:-0}" = 1 ] && durability=""
    as_owner "$bin/pg_ctl" -D "$dir/data" -l "$dir/server.log" -w -t 60 \
      -o "-c listen_addresses='' -k $dir $durability -c max_connections=50" \
      start >/dev/null || fail "the server did not start"
    echo "TOUCHLINE_PG_URI=$(uri postgres)"
    ;;
  createdb)
    name="${3:?usage: postgres.sh createdb DIR NAME}"
    dir="$(cd "$dir" && pwd)"
    "$bin/psql" -X -q -v ON_ERROR_STOP=1 "$(uri postgres)" -c "CREATE DATABASE \"$name\"" >/dev/null \
      || fail "cannot create database '$name'"
    uri "$name"
    ;;
  stop)
    [ -d "$dir/data" ] || exit 0
    dir="$(cd "$dir" && pwd)"
    as_owner "$bin/pg_ctl" -D "$dir/data" -m immediate -w stop >/dev/null 2>&1 || true
    ;;
  *) echo "postgres.sh: unknown command '$cmd' (start|createdb|stop)" >&2; exit 2 ;;
esac
