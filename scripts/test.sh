#!/usr/bin/env bash
# The README's test command: installs what is missing, builds, runs every test suite.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
bash scripts/build.sh
cd "${GANGUE_BUILD_DIR:-build}"
ctest --output-on-failure -j"$(nproc 2>/dev/null || echo 2)"
