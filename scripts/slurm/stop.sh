#!/usr/bin/env bash
# Stops the cluster scripts/slurm/start.sh started (by the process ids in its pid files) and
# removes its folder ($GANGUE_SLURM_DIR, default /tmp/gangue-slurm).
set -uo pipefail
dir="${GANGUE_SLURM_DIR:-/tmp/gangue-slurm}"
[ -d "$dir" ] || exit 0
for pidfile in "$dir/slurmd.pid" "$dir/slurmctld.pid" "$dir/munge/munged.pid"; do
  [ -f "$pidfile" ] || continue
  pid="$(cat "$pidfile")"
  kill "$pid" 2>/dev/null || continue
  for _ in $(seq 1 50); do kill -0 "$pid" 2>/dev/null || break; sleep 0.1; done
  kill -9 "$pid" 2>/dev/null || true
done
rm -rf "$dir"
echo "slurm/stop: stopped"
