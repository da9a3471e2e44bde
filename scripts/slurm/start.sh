#!/usr/bin/env bash
# Starts a one-node Slurm cluster on this machine, as root, without systemd: munged with a
# generated key, slurmctld and slurmd, all state, spool, sockets and logs under
# $GANGUE_SLURM_DIR (default /tmp/gangue-slurm). Clients find it through SLURM_CONF:
#   bash scripts/slurm/start.sh && export SLURM_CONF=/tmp/gangue-slurm/slurm.conf
#   sbatch --array=0-2 --wrap 'echo $SLURM_ARRAY_TASK_ID'
# Stop it with scripts/slurm/stop.sh. Needs Debian's slurmctld, slurmd, slurm-client, munge
# (scripts/setup.sh installs them). Idempotent: a running cluster is left alone.
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
dir="${GANGUE_SLURM_DIR:-/tmp/gangue-slurm}"
export SLURM_CONF="$dir/slurm.conf"

for exe in munged mungekey slurmctld slurmd sinfo; do
  command -v "$exe" >/dev/null || [ -x "/usr/sbin/$exe" ] ||
    { echo "slurm/start: $exe not found (bash scripts/setup.sh installs munge and Slurm)" >&2; exit 1; }
done
export PATH="$PATH:/usr/sbin"
[ "$(id -u)" -eq 0 ] || { echo "slurm/start: run as root (the daemons run as root here)" >&2; exit 1; }

if [ -f "$dir/slurmctld.pid" ] && kill -0 "$(cat "$dir/slurmctld.pid")" 2>/dev/null &&
   sinfo -h -o %T 2>/dev/null | grep -Eq '^(idle|mixed|allocated)'; then
  echo "slurm/start: already running ($SLURM_CONF)"
  exit 0
fi

mkdir -p "$dir"/{state,spool,log,munge}
chmod 700 "$dir/munge"
host="$(hostname -s)"
cpus="$(nproc)"
sed -e "s|@HOST@|$host|g" -e "s|@CPUS@|$cpus|g" -e "s|@DIR@|$dir|g" \
    -e "s|@CTLD_PORT@|${GANGUE_SLURMCTLD_PORT:-6817}|g" -e "s|@SLURMD_PORT@|${GANGUE_SLURMD_PORT:-6818}|g" \
    "$here/slurm.conf.in" > "$SLURM_CONF"

# munge: a fresh key for this cluster only; --force because it runs as root.
[ -s "$dir/munge/munge.key" ] || mungekey --create --keyfile="$dir/munge/munge.key" --force
chmod 400 "$dir/munge/munge.key"
munged --force --key-file="$dir/munge/munge.key" --socket="$dir/munge/munge.socket" \
       --pid-file="$dir/munge/munged.pid" --log-file="$dir/log/munged.log" \
       --seed-file="$dir/munge/munged.seed"

slurmctld -f "$SLURM_CONF" -i      # -i: ignore (missing) saved state, a fresh cluster
slurmd -f "$SLURM_CONF"

# Wait until the node takes jobs (slurmd registers within a few seconds).
for _ in $(seq 1 60); do
  state="$(sinfo -h -n "$host" -o %T 2>/dev/null || true)"
  case "$state" in
    idle*|mixed*|allocated*) echo "slurm/start: node $host up with $cpus CPUs ($SLURM_CONF)"; exit 0 ;;
  esac
  sleep 0.5
done
echo "slurm/start: the node did not come up; logs in $dir/log" >&2
tail -n 20 "$dir/log/slurmctld.log" "$dir/log/slurmd.log" >&2 || true
exit 1
