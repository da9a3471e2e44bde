#!/usr/bin/env bash
# Builds the libFuzzer targets with clang (address + UB sanitizers) and runs each for
# FUZZ_SECONDS (default 60) from its seed corpus, with a fixed seed (FUZZ_SEED). Exits non-zero
# on any crash, leak or hang.
set -euo pipefail
cd "$(dirname "$0")/.."
seconds=${FUZZ_SECONDS:-60}
# A fixed seed makes CI's bounded run the same mutation sequence on every machine (a finding
# is reproducible, and a pass does not depend on luck); FUZZ_SEED=0 lets libFuzzer pick one,
# for longer campaigns.
seed=${FUZZ_SEED:-20261219}
dir=build-fuzz
# -O1 -g1, as libFuzzer's documentation suggests: the build (CGAL under ASan) is most of the cost.
cmake -S . -B "$dir" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_CXX_COMPILER=clang++ \
  -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O1 -g1 -DNDEBUG" -DGANGUE_BUILD_BENCH=OFF \
  -DGANGUE_FUZZ=ON -DGANGUE_BUILD_TESTS=OFF -DGANGUE_WITH_OPENMP=OFF >/dev/null
# OpenCV allocates the size an image header declares before reading any pixels, up to its own
# cap of 2^30 px (3 GB in colour; OPENCV_IO_MAX_IMAGE_PIXELS sets it, read once at start-up): a
# 20-byte PGM claiming 30000 x 30000 px would exceed the 2 GB limit below. Fuzz inputs are at
# most 64 KB, so 16 Mpx is plenty.
export OPENCV_IO_MAX_IMAGE_PIXELS=${OPENCV_IO_MAX_IMAGE_PIXELS:-16777216}
targets=$(ls tests/fuzz/fuzz_*.cpp | xargs -n1 basename | sed 's/\.cpp$//')
cmake --build "$dir" -j"$(nproc 2>/dev/null || echo 2)" --target $targets
export UBSAN_OPTIONS=${UBSAN_OPTIONS:-print_stacktrace=1}
# Leaks inside third-party libraries are suppressed by library name only (.ci/lsan.supp says
# which and why); a leak with none of them on its allocation stack still fails the run.
export LSAN_OPTIONS=${LSAN_OPTIONS:-suppressions=$(pwd)/.ci/lsan.supp}
for t in $targets; do
  corpus_seed="tests/fuzz/corpus/${t#fuzz_}"
  work=$(mktemp -d)
  cp -r "$corpus_seed"/. "$work"/ 2>/dev/null || true
  echo "fuzz: $t for ${seconds}s"
  status=0
  "$dir/bin/$t" -seed="$seed" -max_total_time="$seconds" -timeout=60 -rss_limit_mb=2048 -max_len=65536 \
    -artifact_prefix="$dir/" -print_final_stats=1 "$work" >"$work.log" 2>&1 || status=$?
  # The statistics on success; the report and stack (the input is in $dir/) on a finding.
  if [ "$status" -eq 0 ]; then tail -5 "$work.log"; else tail -80 "$work.log"; fi
  rm -rf "$work" "$work.log"
  [ "$status" -eq 0 ] || { echo "fuzz: $t found a problem (exit $status)"; exit "$status"; }
done
