#!/usr/bin/env bash
# Builds the libFuzzer targets with clang (address + UB sanitizers) and runs each for
# FUZZ_SECONDS (default 60) from its seed corpus. Exits non-zero on any crash, leak or hang.
set -euo pipefail
cd "$(dirname "$0")/.."
seconds=${FUZZ_SECONDS:-60}
dir=build-fuzz
cmake -S . -B "$dir" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_CXX_COMPILER=clang++ \
  -DGANGUE_FUZZ=ON -DGANGUE_BUILD_TESTS=OFF -DGANGUE_WITH_OPENMP=OFF >/dev/null
targets=$(ls tests/fuzz/fuzz_*.cpp | xargs -n1 basename | sed 's/\.cpp$//')
cmake --build "$dir" -j"$(nproc 2>/dev/null || echo 2)" --target $targets
for t in $targets; do
  corpus_seed="tests/fuzz/corpus/${t#fuzz_}"
  work=$(mktemp -d)
  cp -r "$corpus_seed"/. "$work"/ 2>/dev/null || true
  echo "fuzz: $t for ${seconds}s"
  "$dir/bin/$t" -max_total_time="$seconds" -timeout=60 -rss_limit_mb=2048 -max_len=65536 \
    -print_final_stats=1 "$work" 2>&1 | tail -5
  rm -rf "$work"
done
