#!/usr/bin/env bash
# The README's test command: installs what is missing, builds, runs every test suite.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
bash scripts/build.sh
cd "${GANGUE_BUILD_DIR:-build}"
# ctest runs two suites at once on two cores: one OpenMP thread each, or threads of both
# processes would spin against each other (tests that need threads set them themselves).
export OMP_NUM_THREADS=${OMP_NUM_THREADS:-1}
ctest --output-on-failure -j"$(nproc 2>/dev/null || echo 2)" "$@"
