#!/usr/bin/env bash
# Benchmark: the default 2 kg, n = 0.4 confined compression test to 4.5 MPa
# (samples/compress/n04.toml). Prints the wall time and key=value lines (n04_wall_s, the
# sphere count beside it, sphere-steps per second); issue 16's target is < 4 min on 2 cores.
# Usage: bench/compress_n04.sh [OUT_DIR] [extra gangue options, e.g. --threads 1]
set -euo pipefail
cd "$(dirname "$0")/.."
out="${1:-out/bench_n04}"
shift || true
bin="${GANGUE_BIN:-build/bin/gangue}"
start=$(date +%s.%N)
"$bin" compress samples/compress/n04.toml --out "$out" --force "$@"
end=$(date +%s.%N)
python3 - "$out/summary.json" "$start" "$end" <<'PY'
import json, sys
j = json.load(open(sys.argv[1]))
wall = float(sys.argv[3]) - float(sys.argv[2])
s, b, l = j["sample"], j["bed"], j["loading"]
print(f"compress_n04: {s['particles']} particles, {s['spheres']} spheres; "
      f"deposition {b['deposition_wall_s']:.0f} s, loading {l['wall_s']:.0f} s; "
      f"total wall time {wall:.0f} s ({wall / 60:.1f} min)")
steps = b["deposition_steps"] + l["steps"]
stepping = b["deposition_wall_s"] + l["wall_s"]
print(f"n04_wall_s={wall:.1f}")
print(f"n04_spheres={s['spheres']}")
print(f"n04_particles={s['particles']}")
print(f"n04_deposition_wall_s={b['deposition_wall_s']:.1f}")
print(f"n04_deposition_steps={b['deposition_steps']}")
print(f"n04_loading_wall_s={l['wall_s']:.1f}")
print(f"n04_loading_steps={l['steps']}")
print(f"n04_sphere_steps_per_s={s['spheres'] * steps / stepping:.4g}")
PY
