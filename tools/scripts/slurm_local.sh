#!/usr/bin/env bash
# A one-node Slurm on this machine, for trying sweeps with --slurm and for the Slurm test
# (Debian's slurm-wlm and munge; as root). Everything lives in DIR: the configuration, munge's
# socket, the spool and state folders, the logs and the pids; nothing in /etc changes.
#   tools/scripts/slurm_local.sh start DIR   starts munged, slurmctld and slurmd; waits for the node to be
#                                    idle; prints `export SLURM_CONF=DIR/slurm.conf`
#   tools/scripts/slurm_local.sh stop DIR    stops them by their pids
set -euo pipefail
cmd="${1:-}"
W="${2:-}"
[ -n "$cmd" ] && [ -n "$W" ] || { echo "usage: $0 start|stop DIR" >&2; exit 2; }
if [ "$cmd" = stop ]; then
  for d in slurmd slurmctld munged; do
    if [ -f "$W/$d.pid" ]; then kill "$(cat "$W/$d.pid")" 2>/dev/null || true; fi
  done
  for d in slurmd slurmctld munged; do
    if [ -f "$W/$d.pid" ]; then
      pid="$(cat "$W/$d.pid")"
      for _ in $(seq 50); do kill -0 "$pid" 2>/dev/null || break; sleep 0.1; done
      kill -9 "$pid" 2>/dev/null || true
      rm -f "$W/$d.pid"
    fi
  done
  exit 0
fi
[ "$cmd" = start ] || { echo "usage: $0 start|stop DIR" >&2; exit 2; }
[ "$(id -u)" -eq 0 ] || { echo "$0: needs root (the daemons)" >&2; exit 77; }
for p in /usr/sbin/munged /usr/sbin/slurmctld /usr/sbin/slurmd sinfo; do
  command -v "$p" >/dev/null || { echo "$0: $p is missing: apt-get install slurm-wlm munge" >&2; exit 1; }
done
[ -r /etc/munge/munge.key ] || { echo "$0: /etc/munge/munge.key is missing (the munge package writes it)" >&2; exit 1; }
W="$(mkdir -p "$W" && cd "$W" && pwd)"
# Two free TCP ports for slurmctld and slurmd.
read -r P1 P2 < <(/usr/bin/python3 -c '
import socket
s = [socket.socket() for _ in range(2)]
for x in s: x.bind(("127.0.0.1", 0))
print(*[x.getsockname()[1] for x in s])')
H="$(hostname -s)"
MEM=$(( $(awk '/MemTotal/{print int($2/1024)}' /proc/meminfo) - 1024 ))  # MiB, 1 GiB kept
mkdir -p "$W/state" "$W/spool" "$W/log"
cat > "$W/slurm.conf" <<CONF
ClusterName=stylecostlocal
SlurmctldHost=$H
SlurmctldPort=$P1
SlurmdPort=$P2
SlurmUser=root
AuthType=auth/munge
AuthInfo=socket=$W/munge.sock
StateSaveLocation=$W/state
SlurmdSpoolDir=$W/spool
SlurmctldPidFile=$W/slurmctld.pid
SlurmdPidFile=$W/slurmd.pid
SlurmctldLogFile=$W/log/slurmctld.log
SlurmdLogFile=$W/log/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
SelectType=select/cons_tres
SelectTypeParameters=CR_Core
ReturnToService=2
MpiDefault=none
NodeName=$H CPUs=$(nproc) RealMemory=$MEM State=UNKNOWN
PartitionName=stylecost Nodes=$H Default=YES MaxTime=INFINITE State=UP
CONF
export SLURM_CONF="$W/slurm.conf"
/usr/sbin/munged -f --socket="$W/munge.sock" --pid-file="$W/munged.pid" \
  --log-file="$W/log/munged.log" --seed-file="$W/munge.seed"
/usr/sbin/slurmctld -f "$SLURM_CONF"
/usr/sbin/slurmd -f "$SLURM_CONF"
state=""
for _ in $(seq 150); do
  state="$(sinfo -h -o %T 2>/dev/null || true)"
  [ "$state" = idle ] && break
  sleep 0.2
done
if [ "$state" != idle ]; then
  echo "$0: the node is '$state', not idle after 30 s; logs in $W/log" >&2
  exit 1
fi
echo "slurm: node $H idle (partition stylecost, ports $P1 $P2)" >&2
echo "export SLURM_CONF=$SLURM_CONF"
