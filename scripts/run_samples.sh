#!/usr/bin/env bash
# The README's main command: installs what is missing, builds, runs the shipped samples.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
bash scripts/build.sh
./build/bin/gangue dem samples/dem/drum_pour.toml --out out/dem --force
./build/bin/gangue shape samples/photos --out out/shape --force
