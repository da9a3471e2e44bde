#!/usr/bin/env bash
# Configures and builds gangue into build/ (Release). Extra arguments go to cmake configure.
set -euo pipefail
cd "$(dirname "$0")/.."
jobs=$(nproc 2>/dev/null || echo 2)
cmake -S . -B "${GANGUE_BUILD_DIR:-build}" -DCMAKE_BUILD_TYPE=Release "$@" >/dev/null
cmake --build "${GANGUE_BUILD_DIR:-build}" -j"$jobs"
