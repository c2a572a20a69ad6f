#!/usr/bin/env bash
# Stops the one-node cluster start_slurm.sh STATE_DIR started (ctest fixture slurm_cluster,
# FIXTURES_CLEANUP): cancels its jobs, then ends exactly the daemons whose pids it recorded
# (each checked to still be that daemon), and removes its runtime folder, keeping the logs
# in STATE_DIR/logs.
set -uo pipefail

state=${1:?usage: stop_slurm.sh STATE_DIR}
[ -f "$state/cluster.env" ] || { echo "stop_slurm: no cluster recorded in $state"; exit 0; }
# shellcheck source=/dev/null
. "$state/cluster.env"

# The pid still belongs to the daemon named (not to a process that reused the number).
is() { [ -n "${2:-}" ] && [ "$(cat "/proc/$2/comm" 2>/dev/null)" = "$1" ]; }

stop() {  # stop NAME PID
  local name=$1 pid=${2:-}
  is "$name" "$pid" || return 0
  kill -TERM "$pid" 2>/dev/null
  for _ in $(seq 100); do is "$name" "$pid" || { echo "stop_slurm: $name ($pid) stopped"; return 0; }; sleep 0.1; done
  echo "stop_slurm: $name ($pid) ignored SIGTERM for 10 s; killing it" >&2
  kill -KILL "$pid" 2>/dev/null
}

if [ -n "${SLURM_CONF:-}" ] && is slurmctld "${SLURMCTLD_PID:-}"; then
  export SLURM_CONF
  scancel --quiet --full --user=root 2>/dev/null || true
  # Give the job steps a moment to end before slurmd goes.
  for _ in $(seq 50); do [ -z "$(squeue -h -o %i 2>/dev/null)" ] && break; sleep 0.2; done
fi
stop slurmd "${SLURMD_PID:-}"
stop slurmctld "${SLURMCTLD_PID:-}"
stop munged "${MUNGED_PID:-}"

if [ -n "${RUN_DIR:-}" ] && [ -d "$RUN_DIR" ]; then
  mkdir -p "$state/logs"
  cp "$RUN_DIR"/*.log "$RUN_DIR/slurm.conf" "$state/logs/" 2>/dev/null
  case "$RUN_DIR" in /tmp/nbv-slurm.*) rm -rf "$RUN_DIR" ;; esac
fi
rm -f "$state/cluster.env"
exit 0
