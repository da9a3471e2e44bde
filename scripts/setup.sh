#!/usr/bin/env bash
# Installs every Debian package gangue needs to build, test and benchmark.
# Run as root (or with sudo available). Idempotent: skips apt when all are present.
set -euo pipefail

packages=(
  build-essential cmake pkg-config git
  libopencv-dev libcgal-dev libeigen3-dev libfftw3-dev libassimp-dev
  libgtest-dev libgmock-dev libcli11-dev libtomlplusplus-dev nlohmann-json3-dev
  libgmp-dev libmpfr-dev libboost-dev
  python3 python3-vtk9 xvfb xauth   # scripts/render.py renders VTK frames off screen
  libplplot-dev plplot-driver-cairo   # the compression plots (PNG and SVG)
  liggghts                 # LIGGGHTS-PUBLIC 3.8: the exported template set is run in a test
  clang libclang-rt-14-dev
  slurmctld slurmd slurm-client munge   # scripts/slurm/start.sh: the local cluster of the Slurm tests
  libdlib-dev                           # gangue calibrate's optimizer (docs/calibration.md)
  libhwy-dev                            # dem's batch contact kernel: SIMD with run-time dispatch
)

# --bench adds the peer DEM codes the benchmark compares against (bench/run_dem_bench.py).
if [ "${1:-}" = "--bench" ]; then
  packages+=(lammps yade openmpi-bin time)
fi

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done

if [ ${#missing[@]} -eq 0 ]; then
  echo "setup: all ${#packages[@]} packages present"
  exit 0
fi

echo "setup: installing ${missing[*]}"
SUDO=""
[ "$(id -u)" -ne 0 ] && SUDO="sudo"
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -q
$SUDO apt-get install -y -q --no-install-recommends "${missing[@]}"
