#!/usr/bin/env bash
# Starts or stops a single-node Slurm cluster on localhost for tests and
# trials: munged with a fresh key, slurmctld and slurmd, all files (key,
# sockets, spool, logs, slurm.conf) under DIR. Needs root (slurmd launches
# jobs as the submitting user) and Debian's slurm-wlm and munge.
# usage: scripts/services/slurm.sh start DIR   (prints SLURM_CONF=DIR/slurm.conf)
#        scripts/services/slurm.sh stop DIR
set -euo pipefail
cmd="${1:?usage: slurm.sh start|stop DIR}"
dir="${2:?usage: slurm.sh start|stop DIR}"
mkdir -p "$dir"
dir="$(cd "$dir" && pwd)"

stop() {
  for name in slurmd slurmctld munged; do
    if [ -f "$dir/$name.pid" ]; then
      pid="$(cat "$dir/$name.pid" 2>/dev/null || true)"
      if [ -n "$pid" ] && kill -0 "$pid" 2>/dev/null; then
        kill "$pid" 2>/dev/null || true
        for _ in $(seq 50); do kill -0 "$pid" 2>/dev/null || break; sleep 0.1; done
        kill -9 "$pid" 2>/dev/null || true
      fi
      rm -f "$dir/$name.pid"
    fi
  done
}

fail() {
  echo "slurm.sh: $*" >&2
  for f in munged.log slurmctld.log slurmd.log; do
    if [ -f "$dir/$f" ]; then echo "--- $dir/$f (last lines)" >&2; tail -n 15 "$dir/$f" >&2; fi
  done
  stop
  exit 1
}

if [ "$cmd" = stop ]; then stop; exit 0; fi
[ "$cmd" = start ] || { echo "slurm.sh: unknown command '$cmd' (start|stop)" >&2; exit 2; }
[ "$(id -u)" -eq 0 ] || { echo "slurm.sh: must run as root (slurmd starts jobs as the submitting user)" >&2; exit 1; }
for b in munged mungekey slurmctld slurmd sbatch squeue scontrol; do
  command -v "$b" >/dev/null 2>&1 || [ -x "/usr/sbin/$b" ] || fail "'$b' not found (install munge and slurm-wlm: scripts/setup.sh)"
done
export PATH="$PATH:/usr/sbin"
stop
mkdir -p "$dir/spool/ctld" "$dir/spool/d" "$dir/munge"
chmod 700 "$dir/munge"

# munge: a fresh key; munged refuses keys and sockets other users can write.
rm -f "$dir/munge/munge.key"
mungekey --create --keyfile="$dir/munge/munge.key" >/dev/null 2>&1 || \
  dd if=/dev/urandom of="$dir/munge/munge.key" bs=1024 count=1 status=none
chmod 400 "$dir/munge/munge.key"
munged --force --key-file="$dir/munge/munge.key" --socket="$dir/munge/munge.socket" \
  --pid-file="$dir/munged.pid" --log-file="$dir/munged.log" --seed-file="$dir/munge/seed" \
  >/dev/null 2>&1 || fail "munged did not start"

host="$(hostname -s)"
cpus="$(nproc)"
mem_mb="$(awk '/MemTotal/ {print int($2 / 1024 * 0.8)}' /proc/meminfo)"
# Free TCP ports for slurmctld and slurmd (python3 asks the kernel; without
# it, two random high ports).
fallback="$((20000 + RANDOM % 20000)) $((40000 + RANDOM % 20000))"
read -r ctld_port d_port < <(python3 - <<'PY' 2>/dev/null || echo "$fallback"
import socket
s1, s2 = socket.socket(), socket.socket()
s1.bind(("127.0.0.1", 0)); s2.bind(("127.0.0.1", 0))
print(s1.getsockname()[1], s2.getsockname()[1])
PY
)
cat >"$dir/slurm.conf" <<CONF
ClusterName=touchline-test
SlurmctldHost=$host(127.0.0.1)
SlurmctldPort=$ctld_port
SlurmdPort=$d_port
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
AuthInfo=socket=$dir/munge/munge.socket
CredType=cred/munge
StateSaveLocation=$dir/spool/ctld
SlurmdSpoolDir=$dir/spool/d
SlurmctldPidFile=$dir/slurmctld.pid
SlurmdPidFile=$dir/slurmd.pid
SlurmctldLogFile=$dir/slurmctld.log
SlurmdLogFile=$dir/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
SelectType=select/cons_tres
SelectTypeParameters=CR_Core
SchedulerType=sched/backfill
AccountingStorageType=accounting_storage/none
JobAcctGatherType=jobacct_gather/none
JobCompType=jobcomp/filetxt
JobCompLoc=$dir/jobcomp.txt
MpiDefault=none
ReturnToService=2
MinJobAge=600
SlurmctldTimeout=30
SlurmdTimeout=30
InactiveLimit=0
KillWait=5
NodeName=$host NodeAddr=127.0.0.1 CPUs=$cpus RealMemory=$mem_mb State=UNKNOWN
PartitionName=debug Nodes=$host Default=YES MaxTime=INFINITE State=UP
CONF
export SLURM_CONF="$dir/slurm.conf"
slurmctld -c -f "$SLURM_CONF" || fail "slurmctld did not start"
slurmd -f "$SLURM_CONF" || fail "slurmd did not start"
for _ in $(seq 100); do
  state="$(sinfo -h -o %t 2>/dev/null | head -1 || true)"
  case "$state" in idle|mix|alloc) echo "SLURM_CONF=$SLURM_CONF"; exit 0 ;; esac
  sleep 0.2
done
fail "the node did not become idle within 20 s (sinfo state '${state:-none}')"
