#!/usr/bin/env python3
"""Rate study over a seed ensemble (issue 13 item 6).

One `bench_compress_rate` run deposits one bed and loads it at the config's rate and at
FACTOR x that rate. A single pair differs by its skeleton collapses (a stress drop in one
curve and not the other) by about 0.01 in strain, twice the 0.005 the rate check allows, so
one pair cannot show whether the curve depends on the rate. This script runs the pair for
many seeds (each its own bed) and prints, per analysis stress, the mean of the paired
differences (slow - fast), their standard deviation and standard error, and a verdict:
`within` when |mean| + 2 SE <= TOL, `outside` when |mean| - 2 SE > TOL, `undecided` otherwise
(more seeds needed). The same for the strains re-zeroed at --rezero (bench_compress_rate).

  python3 bench/compress_rate_ensemble.py [CONFIG] [--seeds 16] [--first-seed 1] [--jobs 2]
      [--threads 1] [--factor 0.5] [--tol 0.005] [--set KEY=VALUE ...] [--keep DIR]
      [--bin build/bin/bench_compress_rate]

CONFIG defaults to samples/compress/ci.toml (a pair takes ~45 s on one core); the 2 kg
samples take about two hours a pair on two cores. Output: key=value lines.
"""
import argparse
import math
import os
import re
import statistics
import subprocess
import sys
from concurrent.futures import ThreadPoolExecutor

ROW = re.compile(r"^(rezeroed_)?at_([0-9.eE+-]+)MPa: strain_fast=(\S+) strain_slow=(\S+) "
                 r"difference=(\S+)$", re.M)


def parse(text):
    """Per (rezeroed, stress MPa): (fast, slow, slow - fast); NaN where a curve never reached it."""
    rows = {}
    for m in ROW.finditer(text):
        rows[(m.group(1) is not None, m.group(2))] = tuple(float(m.group(k)) for k in (3, 4, 5))
    drops = tuple(int(re.search(r"^%s_stress_drops=(\d+)" % w, text, re.M).group(1))
                  for w in ("fast", "slow"))
    walls = {k: float(v) for k, v in re.findall(r"^(deposition_wall_s|load_wall_fast_s|"
                                                r"load_wall_slow_s)=(\S+)", text, re.M)}
    return rows, drops, walls


def verdict(mean, se, tol):
    if abs(mean) + 2.0 * se <= tol:
        return "within"
    if abs(mean) - 2.0 * se > tol:
        return "outside"
    return "undecided"


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("config", nargs="?", default="samples/compress/ci.toml")
    ap.add_argument("--seeds", type=int, default=16)
    ap.add_argument("--first-seed", type=int, default=1)
    ap.add_argument("--jobs", type=int, default=2)
    ap.add_argument("--threads", type=int, default=1, help="OMP threads per run")
    ap.add_argument("--factor", default="0.5")
    ap.add_argument("--tol", type=float, default=0.005)
    ap.add_argument("--set", action="append", default=[], metavar="KEY=VALUE")
    ap.add_argument("--keep", help="directory for each seed's output (seed_N.txt)")
    ap.add_argument("--bin", default=os.path.join("build", "bin", "bench_compress_rate"))
    a = ap.parse_args()
    if a.seeds < 2:
        sys.exit("compress_rate_ensemble: --seeds %d: at least 2 (a standard error)" % a.seeds)
    if a.jobs < 1 or a.threads < 1:
        sys.exit("compress_rate_ensemble: --jobs and --threads must be >= 1")
    if not os.path.isfile(a.config):
        sys.exit("compress_rate_ensemble: %s: no such config" % a.config)
    if not os.access(a.bin, os.X_OK):
        sys.exit("compress_rate_ensemble: %s: not built (cmake --build build --target "
                 "bench_compress_rate)" % a.bin)
    if a.keep:
        os.makedirs(a.keep, exist_ok=True)
    env = dict(os.environ, OMP_NUM_THREADS=str(a.threads))

    def run(seed):
        cmd = [a.bin, a.config, "--seed", str(seed), "--factor", a.factor]
        for kv in a.set:
            cmd += ["--set", kv]
        p = subprocess.run(cmd, env=env, capture_output=True, text=True)
        if p.returncode != 0:
            raise RuntimeError("seed %d: %s exited %d: %s" % (seed, a.bin, p.returncode,
                                                             p.stderr.strip()[-400:]))
        if a.keep:
            with open(os.path.join(a.keep, "seed_%d.txt" % seed), "w") as f:
                f.write(p.stdout)
        print("  seed %d done" % seed, file=sys.stderr)
        return seed, parse(p.stdout)

    seeds = range(a.first_seed, a.first_seed + a.seeds)
    try:
        with ThreadPoolExecutor(max_workers=a.jobs) as pool:
            results = list(pool.map(run, seeds))
    except RuntimeError as e:
        sys.exit("compress_rate_ensemble: %s" % e)

    print("config=%s\nseeds=%d\nfirst_seed=%d\nfactor=%s\ntol=%g" %
          (a.config, a.seeds, a.first_seed, a.factor, a.tol))
    keys = sorted({k for _, (rows, _, _) in results for k in rows},
                  key=lambda k: (k[0], float(k[1])))
    for rezeroed, stress in keys:
        name = ("rezeroed_at_%sMPa" if rezeroed else "at_%sMPa") % stress
        triples = [rows[(rezeroed, stress)] for _, (rows, _, _) in results
                   if (rezeroed, stress) in rows]
        ok = [t for t in triples if all(math.isfinite(v) for v in t)]
        if len(ok) < 2:
            print("%s_pairs=%d (too few reached it)" % (name, len(ok)))
            continue
        d = [t[2] for t in ok]
        mean, sd = statistics.mean(d), statistics.stdev(d)
        se = sd / math.sqrt(len(d))
        print("%s_pairs=%d" % (name, len(ok)))
        print("%s_fast_mean=%.4f\n%s_slow_mean=%.4f" %
              (name, statistics.mean(t[0] for t in ok), name, statistics.mean(t[1] for t in ok)))
        print("%s_diff_mean=%+.4f\n%s_diff_sd=%.4f\n%s_diff_se=%.4f\n%s_verdict=%s" %
              (name, mean, name, sd, name, se, name, verdict(mean, se, a.tol)))
    drops = [r[1] for _, r in results]
    print("stress_drops_fast=%d\nstress_drops_slow=%d" %
          (sum(x[0] for x in drops), sum(x[1] for x in drops)))
    for k in ("deposition_wall_s", "load_wall_fast_s", "load_wall_slow_s"):
        v = [r[2][k] for _, r in results if k in r[2]]
        if v:
            print("%s_mean=%.1f" % (k, statistics.mean(v)))


if __name__ == "__main__":
    main()
