#!/usr/bin/env bash
# Benchmark (issue 12): clump templates for a whole shape library. Runs gangue shape on the
# shipped renders (samples/photos/renders: 48 particles, 4 plan + side views, disc marker),
# then gangue clump --library twice (12 spheres each; an IoU target of 0.75 with at most 60,
# as samples/run/project.toml), each with its quality metrics, and prints key=value lines:
# the library's particles and cells, the templates written, and the wall time of each fill.
# The target is under 30 s for a 50-particle library on 2 cores.
# Usage: bench/clump_library.sh [OUT_DIR] [--threads N]
set -euo pipefail
cd "$(dirname "$0")/.."
out="${1:-out/bench_clump_library}"
shift || true
bin="${GANGUE_BIN:-build/bin/gangue}"
"$bin" shape samples/photos/renders --marker disc:25 --out "$out/shape" --force --quiet "$@"
run() {
  local name="$1"
  shift
  local start end
  start=$(date +%s.%N)
  "$bin" clump --library "$out/shape/library.json" --out "$out/$name" --force --quiet "$@"
  end=$(date +%s.%N)
  python3 - "$out" "$name" "$start" "$end" <<'PY'
import json, sys
out, name, t0, t1 = sys.argv[1], sys.argv[2], float(sys.argv[3]), float(sys.argv[4])
lib = json.load(open(f"{out}/shape/library.json"))
tl = json.load(open(f"{out}/{name}/templates.json"))
ts = [t for c in tl["cells"] for t in c["templates"]]
n = [t["metrics"]["n_spheres"] for t in ts]
iou = [t["metrics"]["iou"] for t in ts]
print(f"{name}_library_particles={lib['n_particles']} {name}_cells={len(tl['cells'])} "
      f"{name}_templates={len(ts)} {name}_outline_templates={sum(t['source']['kind'] == 'outline' for t in ts)}")
print(f"{name}_spheres_min={min(n)} {name}_spheres_mean={sum(n) / len(n):.1f} {name}_spheres_max={max(n)} "
      f"{name}_iou_min={min(iou):.3f} {name}_iou_mean={sum(iou) / len(iou):.3f}")
print(f"{name}_wall_s={t1 - t0:.2f}")
PY
}
run fixed12 --spheres 12 "$@"
run accuracy075 --accuracy 0.75 --spheres 60 "$@"
