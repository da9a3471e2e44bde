#!/usr/bin/env bash
# The README's main command: installs what is missing, builds, and runs the main job on the
# shipped samples: photographs -> shape library -> clump templates -> compression -> report
# (gangue run, samples/run/project.toml), then the DEM sample scenario.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
bash scripts/build.sh
./build/bin/gangue run --out out/run --force
./build/bin/gangue dem samples/dem/drum_pour.toml --out out/dem --force --quiet
echo "main job done: out/run/report.md, out/dem/summary.json"
