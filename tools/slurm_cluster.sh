#!/usr/bin/env bash
# A real single-node Slurm cluster on localhost for the tests (Debian's slurm-wlm and munge, no systemd):
#   tools/slurm_cluster.sh start DIR [PORT]   munged, slurmctld and slurmd with their state, logs and
#                                              slurm.conf in DIR; waits until the node is idle
#   tools/slurm_cluster.sh stop DIR            stops what `start DIR` started
# Clients then need SLURM_CONF=DIR/slurm.conf. If a daemon cannot start, `start` prints its log and exits 1.
# Runs as root (slurmd must); the daemons' own munged has its key and socket in DIR, so it leaves the
# machine's munge alone.
set -euo pipefail

action=${1:?usage: slurm_cluster.sh start|stop DIR [PORT]}
dir=${2:?usage: slurm_cluster.sh start|stop DIR [PORT]}
port=${3:-}  # slurmctld's; slurmd takes the next. Default: the first free pair from 16817, away from Slurm's 6817.

stop_daemons() {
  for name in slurmd slurmctld munged; do
    local pidfile="$dir/run/$name.pid"
    [ -f "$pidfile" ] || continue
    local pid
    pid=$(cat "$pidfile" 2>/dev/null || true)
    if [ -n "$pid" ] && kill -0 "$pid" 2>/dev/null; then
      kill "$pid" 2>/dev/null || true
      for _ in $(seq 50); do kill -0 "$pid" 2>/dev/null || break; sleep 0.1; done
      kill -9 "$pid" 2>/dev/null || true
    fi
    rm -f "$pidfile"
  done
}

show_logs() {
  for log in "$dir"/log/*.log; do
    [ -f "$log" ] || continue
    echo "---- $log (last 40 lines)" >&2
    tail -n 40 "$log" >&2
  done
}

fail() {
  echo "slurm_cluster.sh: $*" >&2
  show_logs
  stop_daemons
  exit 1
}

if [ "$action" = stop ]; then
  stop_daemons
  exit 0
fi
[ "$action" = start ] || { echo "usage: slurm_cluster.sh start|stop DIR [PORT]" >&2; exit 2; }
for program in munged slurmctld slurmd sinfo; do
  command -v "$program" >/dev/null || fail "$program is not installed (tools/install-deps.sh installs slurm-wlm and munge)"
done

mkdir -p "$dir"
dir=$(cd "$dir" && pwd)
stop_daemons  # a cluster an interrupted run left behind
rm -rf "$dir/munge" "$dir/state" "$dir/spool" "$dir/log" "$dir/run"
mkdir -p "$dir/munge" "$dir/state" "$dir/spool" "$dir/log" "$dir/run"

# munge: its own key (1024 random bytes, 0400) and socket, in folders only the munge user may write.
head -c 1024 /dev/urandom >"$dir/munge/munge.key"
chmod 0400 "$dir/munge/munge.key"
chown -R munge:munge "$dir/munge"
chmod 0755 "$dir/munge"  # others need execute to reach the socket
munge_socket="$dir/munge/munge.socket"
# munged checks that no folder above its socket is writable by others without the sticky bit.
runuser -u munge -- munged --key-file="$dir/munge/munge.key" --socket="$munge_socket" \
  --log-file="$dir/munge/munged.log" --pid-file="$dir/munge/munged.pid" --seed-file="$dir/munge/munged.seed" \
  || { cp "$dir/munge/munged.log" "$dir/log/munged.log" 2>/dev/null || true; fail "munged did not start"; }
cp "$dir/munge/munged.pid" "$dir/run/munged.pid"
munge --socket="$munge_socket" -n | unmunge --socket="$munge_socket" >/dev/null \
  || fail "munge -n | unmunge failed"

listening() { (exec 3<>"/dev/tcp/127.0.0.1/$1") 2>/dev/null; }
if [ -z "$port" ]; then  # another cluster (another build folder's tests) may hold the first pair
  port=16817
  while listening "$port" || listening $((port + 1)); do port=$((port + 2)); done
fi
host=$(hostname -s)
cpus=$(nproc)
cat >"$dir/slurm.conf" <<EOF
# Written by tools/slurm_cluster.sh: a single-node cluster for tubeswarm's tests.
ClusterName=tubeswarm-test
SlurmctldHost=$host
SlurmUser=root
SlurmctldPort=$port
SlurmdPort=$((port + 1))
AuthType=auth/munge
CredType=cred/munge
AuthInfo=socket=$munge_socket
StateSaveLocation=$dir/state
SlurmdSpoolDir=$dir/spool
SlurmctldPidFile=$dir/run/slurmctld.pid
SlurmdPidFile=$dir/run/slurmd.pid
SlurmctldLogFile=$dir/log/slurmctld.log
SlurmdLogFile=$dir/log/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
SelectType=select/cons_tres
SelectTypeParameters=CR_Core
ReturnToService=2
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
MpiDefault=none
SchedulerType=sched/backfill
MinJobAge=600
KillWait=5
# Arrays of task numbers 0..4 only: a sweep of more tasks than that is cheap to test (the others use at most 3).
MaxArraySize=5
NodeName=$host CPUs=$cpus State=UNKNOWN
PartitionName=test Nodes=$host Default=YES MaxTime=INFINITE State=UP
EOF

slurmctld -f "$dir/slurm.conf" || fail "slurmctld did not start"
slurmd -f "$dir/slurm.conf" || fail "slurmd did not start"
export SLURM_CONF="$dir/slurm.conf"
for _ in $(seq 100); do
  if [ "$(sinfo -h -o %T 2>/dev/null | head -n 1)" = idle ]; then
    echo "slurm_cluster.sh: node $host idle; SLURM_CONF=$SLURM_CONF"
    exit 0
  fi
  sleep 0.2
done
sinfo >&2 || true
fail "the node did not become idle within 20 s"
