#!/usr/bin/env bash
# Trains the packed-bed pixel classifier (shape/grain_classifier.hpp) on the training split of
# samples/shape/packed_bed (tiles 1, 2, 3, 5; tiles 6 and 7 are held out for scoring) and
# writes shape/models/packed_bed_rf.txt, which the shape library compiles in. Deterministic:
# the same tiles give the same file. Usage: bash scripts/train_packed_model.sh [BUILD_DIR]
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
build="${1:-$root/build}"
cmake --build "$build" --target shape_train_packed -j2
tiles="$root/samples/shape/packed_bed"
args=()
for t in 1_P1060330_1 2_P1060338_0 3_P1060343_3 5_P1060351_2; do
  args+=("$tiles/$t.jpg" "$tiles/${t}_mask.png")
done
mkdir -p "$root/shape/models"
"$build/bin/shape_train_packed" "$root/shape/models/packed_bed_rf.txt" "${args[@]}"
echo "rebuild to compile the new model in: cmake --build $build"
