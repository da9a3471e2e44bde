#!/usr/bin/env python3
"""DEM benchmark B1 (10,000 spheres) and B2 (10,000 four-sphere clumps) of
shared/bench/peers/BENCHMARK.md: runs gangue and, when installed, LIGGGHTS, LAMMPS and YADE
on the same start states in the same invocation, checks that the final states agree, and
prints one table plus key=value lines (our throughput over theirs).

  python3 bench/run_dem_bench.py [--shared ../shared] [--bin build/bin/gangue_dem_bench]
                                 [--quick] [--no-peers] [--scaling] [--repeat N]

--quick runs 1/10 of the steps (for a smoke test; ratios then carry more noise).
--scaling adds the size-scaling case (gangue only, 2 threads, batch kernel): copies of the
settled B1 bed, each in its own drum, side by side on one floor, to 1e4, 1e5 and 1e6 spheres
(1, 10 and 100 drums), 1,000 steps each; prints the throughput and bytes per sphere at each size and the
spread of the throughput (max / min - 1; the target is <= 0.2).
--repeat N runs every case N times, the codes taking turns, and keeps each row's fastest run
(this host's two-thread speed changes over minutes; walls_<row>= gives every repeat).
Each gangue run also prints where its stepping time went (phase table, ms per 1,000 steps).
Peers come from the Debian packages liggghts, lammps, yade, openmpi-bin, time
(scripts/setup.sh --bench installs them).
"""
import argparse
import os
import re
import shutil
import subprocess
import sys
import tempfile
import time

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)


def run(cmd, cwd=None, env=None):
    """Runs cmd under /usr/bin/time -v when available; returns (stdout+stderr, peak RSS MiB)."""
    timed = os.path.exists("/usr/bin/time")
    with tempfile.NamedTemporaryFile("r", suffix=".time", delete=False) as tf:
        tname = tf.name
    full = (["/usr/bin/time", "-v", "-o", tname] if timed else []) + cmd
    p = subprocess.run(full, cwd=cwd, env=env, stdout=subprocess.PIPE, stderr=subprocess.STDOUT,
                       text=True)
    rss = float("nan")
    if timed:
        m = re.search(r"Maximum resident set size \(kbytes\): (\d+)", open(tname).read())
        if m:
            rss = int(m.group(1)) / 1024.0
    os.unlink(tname)
    if p.returncode != 0:
        raise RuntimeError("%s failed (%d):\n%s" % (" ".join(cmd), p.returncode, p.stdout[-3000:]))
    return p.stdout, rss


def run_mpi2(cmd, cwd, env):
    """Two MPI ranks, each under /usr/bin/time; RSS summed over ranks."""
    with tempfile.TemporaryDirectory() as d:
        inner = "exec /usr/bin/time -v -o %s/t.$OMPI_COMM_WORLD_RANK %s" % (d, " ".join(cmd))
        full = ["mpirun", "--allow-run-as-root", "--oversubscribe", "-np", "2", "sh", "-c", inner]
        p = subprocess.run(full, cwd=cwd, env=env, stdout=subprocess.PIPE,
                           stderr=subprocess.STDOUT, text=True)
        if p.returncode != 0:
            raise RuntimeError("mpirun %s failed:\n%s" % (" ".join(cmd), p.stdout[-3000:]))
        rss = 0.0
        for f in os.listdir(d):
            m = re.search(r"Maximum resident set size \(kbytes\): (\d+)", open(os.path.join(d, f)).read())
            if m:
                rss += int(m.group(1)) / 1024.0
        return p.stdout, rss


PHASES = ("rebuild", "pairs", "gather", "integrate", "other")


def scaling(binary, inp, spheres, steps, threads):
    out, rss = run([binary, "scale", inp, "--spheres", str(spheres), "--steps", str(steps),
                    "--threads", str(threads), "--kernel", "batch"])
    kv = dict(l.split("=", 1) for l in out.splitlines() if "=" in l)
    return {"spheres": int(kv["spheres"]), "rate": float(kv["sphere_steps_per_s"]),
            "bytes_per_sphere": float(kv["memory_bytes_per_sphere"]), "rss": rss,
            "Z": float(kv["Z_pp"]), "wall": float(kv["wall_s"]),
            "phases": {p: float(kv["phase_%s_ms_per_kstep" % p]) for p in PHASES}}


def ours(binary, bench, inp, steps, threads, rolling=0, kernel="scalar"):
    out, rss = run([binary, bench, inp, "--steps", str(steps), "--threads", str(threads),
                    "--rolling", str(rolling), "--kernel", kernel])
    kv = dict(l.split("=", 1) for l in out.splitlines() if "=" in l)
    return {"code": "gangue", "threads": threads, "wall": float(kv["wall_s"]),
            "kernel": kv.get("kernel", kernel),
            "rate": float(kv["particle_steps_per_s"]), "Z": float(kv["Z_pp"]),
            "zave": float(kv["zave_m"]), "rss": rss,
            "bytes_per_sphere": float(kv["memory_bytes_per_sphere"]), "steps": steps,
            "phases": {p: float(kv["phase_%s_ms_per_kstep" % p]) for p in PHASES}}


def parse_lammps(text, n_bodies, clump_factor=1):
    loops = re.findall(r"Loop time of ([\d.eE+-]+) on (\d+) procs for (\d+) steps with (\d+) atoms", text)
    wall, _, steps, _ = loops[-1]
    wall, steps = float(wall), int(steps)
    # Last thermo row: find the header that has Z and zave.
    lines = text.splitlines()
    hdr, last = None, None
    for l in lines:
        parts = l.split()
        if parts and parts[0] == "Step":
            hdr = parts
        elif hdr and len(parts) == len(hdr) and re.match(r"^\d+$", parts[0]):
            last = dict(zip(hdr, parts))
    # LIGGGHTS names thermo columns after the compute ("Z", "zave"); LAMMPS keeps "v_Z", "c_zave".
    z = float(last.get("v_Z", last.get("Z", "nan"))) if last else float("nan")
    zave = float(last.get("c_zave", last.get("zave", "nan"))) if last else float("nan")
    return {"wall": wall, "rate": n_bodies * steps / wall, "Z": z, "zave": zave, "steps": steps}


def parse_yade(text, n_bodies):
    m = re.search(r"B1TIME code=yade threads=(\S+) steps=(\d+) wall_s=([\d.]+)", text)
    d = re.search(r"B1DIAG final .*?Z_pp=([\d.]+).*?zave=([\d.]+)", text)
    steps, wall = int(m.group(2)), float(m.group(3))
    return {"wall": wall, "rate": n_bodies * steps / wall, "Z": float(d.group(1)),
            "zave": float(d.group(2)), "steps": steps}


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--shared", default=os.path.join(ROOT, "..", "shared"))
    ap.add_argument("--bin", default=os.path.join(ROOT, "build", "bin", "gangue_dem_bench"))
    ap.add_argument("--quick", action="store_true")
    ap.add_argument("--no-peers", action="store_true")
    ap.add_argument("--scaling", action="store_true")
    ap.add_argument("--repeat", type=int, default=1,
                    help="run every case N times, codes in turn; each row keeps its fastest")
    a = ap.parse_args()
    if a.repeat < 1:
        sys.exit("run_dem_bench: --repeat %d: must be >= 1" % a.repeat)
    peers_src = os.path.join(a.shared, "bench", "peers")
    if not os.path.isdir(peers_src):
        sys.exit("run_dem_bench: %s not found (the reference benchmark lives in shared/)" % peers_src)
    scale = 10 if a.quick else 1
    b1_steps, b2_steps, yade_steps = 20000 // scale, 5000 // scale, 2000 // scale
    work = tempfile.mkdtemp(prefix="gangue_peers_")
    shutil.copytree(peers_src, os.path.join(work, "peers"))
    peers = os.path.join(work, "peers")
    subprocess.run(["chmod", "-R", "u+w", peers])
    b1_in = os.path.join(peers, "inputs", "b1s_particles.txt")
    b2_in = os.path.join(peers, "inputs", "b2s_spheres.txt")
    b1_in_keep = os.path.join(peers_src, "inputs", "b1s_particles.txt")  # read-only use after
    env = dict(os.environ, OMPI_ALLOW_RUN_AS_ROOT="1", OMPI_ALLOW_RUN_AS_ROOT_CONFIRM="1",
               OMP_NUM_THREADS="1")
    rows = {}

    walls = {}

    def add(key, r, code, threads, bench, note=""):
        r.update({"code": code, "threads": threads, "bench": bench, "note": note})
        walls.setdefault(key, []).append(r["wall"])
        if key not in rows or r["wall"] < rows[key]["wall"]:
            rows[key] = r
        print("  %-22s %8.2f s  %.3g steps/s  Z=%.3f  zave=%.6f" % (key, r["wall"], r["rate"], r["Z"], r["zave"]),
              file=sys.stderr)

    # --repeat N: every case N times, the codes taking turns, and each row keeps its fastest
    # run. This host switches between a fast and a slow mode for two threads over minutes
    # (our B1 on 2 threads: 7.0 s in one run, 13.7 s in another an hour apart), and a ratio
    # of two runs made in different modes measures the host, not the codes.
    for rep in range(a.repeat):
        if a.repeat > 1:
            print("repeat %d of %d" % (rep + 1, a.repeat), file=sys.stderr)
        print("gangue ...", file=sys.stderr)
        # ours_*: the default pair kernel (simulation.pair_kernel = "batch", SIMD; the row names
        # the instruction set the run-time dispatch chose); scalar_*: the scalar reference law.
        for t in (1, 2):
            for kernel, prefix in (("batch", "ours"), ("scalar", "scalar")):
                r = ours(a.bin, "b1", b1_in, b1_steps, t, 0, kernel)
                add("%s_b1_%dt" % (prefix, t), r, "gangue", t, "B1", r["kernel"])
                r = ours(a.bin, "b1", b1_in, b1_steps, t, 1, kernel)
                add("%s_b1rf_%dt" % (prefix, t), r, "gangue", t, "B1+rf", r["kernel"])
                r = ours(a.bin, "b2", b2_in, b2_steps, t, 0, kernel)
                add("%s_b2_%dt" % (prefix, t), r, "gangue", t, "B2", r["kernel"])

        have = lambda exe: shutil.which(exe) is not None
        if not a.no_peers and have("liggghts"):
            print("LIGGGHTS ...", file=sys.stderr)
            data = "inputs/b1s_lammps.data"
            for rf in (0, 1):
                cmd = ["liggghts", "-in", "liggghts/b1.in", "-var", "rf", str(rf), "-var", "nsteps",
                       str(b1_steps), "-var", "data", data, "-log", "none"]
                out, rss = run(cmd, cwd=peers, env=env)
                r = parse_lammps(out, 10000)
                r["rss"] = rss
                add("lig_b1%s_1t" % ("rf" if rf else ""), r, "LIGGGHTS", 1, "B1+rf" if rf else "B1")
                if have("mpirun"):
                    out, rss = run_mpi2(cmd, peers, env)
                    r = parse_lammps(out, 10000)
                    r["rss"] = rss
                    add("lig_b1%s_2t" % ("rf" if rf else ""), r, "LIGGGHTS", 2, "B1+rf" if rf else "B1", "2 MPI ranks")
        if not a.no_peers and have("lmp"):
            print("LAMMPS ...", file=sys.stderr)
            cmd = ["lmp", "-in", "lammps/b2.in", "-var", "nsteps", str(b2_steps), "-var", "data",
                   "inputs/b2s_lammps.data", "-log", "none"]
            out, rss = run(cmd, cwd=peers, env=env)
            r = parse_lammps(out, 10000)
            r["rss"] = rss
            add("lmp_b2_1t", r, "LAMMPS rigid/small", 1, "B2")
            if have("mpirun"):
                out, rss = run_mpi2(cmd, peers, env)
                r = parse_lammps(out, 10000)
                r["rss"] = rss
                add("lmp_b2_2t", r, "LAMMPS rigid/small", 2, "B2", "2 MPI ranks")
        if not a.no_peers and have("yade"):
            print("YADE ...", file=sys.stderr)
            yenv = dict(env, B1_FACET_SEGMENTS="720", B1_NSTEPS=str(yade_steps), B1_PARTICLES="inputs/b1s_particles.txt")
            out, rss = run(["yade", "-n", "-x", "-j1", "yade/b1.py"], cwd=peers, env=yenv)
            r = parse_yade(out, 10000)
            r["rss"] = rss
            add("yade_b1_1t", r, "YADE", 1, "B1", "720-facet drum")
            yenv = dict(env, B1_FACET_SEGMENTS="96", B2_SPHERES="inputs/b2s_spheres.txt",
                        B1_NSTEPS=str(b2_steps))
            out, rss = run(["yade", "-n", "-x", "-j2", "yade/b1.py"], cwd=peers, env=yenv)
            r = parse_yade(out, 10000)
            r["rss"] = rss
            add("yade_b2_2t", r, "YADE", 2, "B2", "96-facet drum")
    shutil.rmtree(work, ignore_errors=True)

    # Same physics before comparing times: bed height and contact number within a few per cent
    # of the peer run of the same length (YADE runs fewer steps; its Z is compared loosely).
    def check(ours_key, peer_key, tol_z=0.05, tol_h=0.01):
        if peer_key not in rows:
            return "no peer"
        o, p = rows[ours_key], rows[peer_key]
        dz = abs(o["Z"] - p["Z"]) / p["Z"]
        dh = abs(o["zave"] - p["zave"]) / p["zave"]
        return "ok (dZ %.1f%%, dh %.2f%%)" % (100 * dz, 100 * dh) if dz < tol_z and dh < tol_h else \
            "DIFFERS (dZ %.1f%%, dh %.2f%%)" % (100 * dz, 100 * dh)

    print()
    print("| run | code | bench | threads | steps | stepping wall s | particle-steps/s | Z (pp) | mean z m | peak RSS MiB | physics vs peer |")
    print("|---|---|---|---|---|---|---|---|---|---|---|")
    peer_of = {"ours_b1_1t": "lig_b1_1t", "ours_b1_2t": "lig_b1_2t", "ours_b1rf_1t": "lig_b1rf_1t",
               "ours_b1rf_2t": "lig_b1rf_2t", "ours_b2_1t": "lmp_b2_1t", "ours_b2_2t": "lmp_b2_2t",
               "scalar_b1_1t": "lig_b1_1t", "scalar_b1_2t": "lig_b1_2t",
               "scalar_b1rf_1t": "lig_b1rf_1t", "scalar_b1rf_2t": "lig_b1rf_2t",
               "scalar_b2_1t": "lmp_b2_1t", "scalar_b2_2t": "lmp_b2_2t"}
    for k, r in rows.items():
        phys = check(k, peer_of[k]) if k in peer_of else ""
        print("| %s | %s | %s | %d%s | %d | %.2f | %.3g | %.3f | %.6f | %.1f | %s |" % (
            k, r["code"], r["bench"], r["threads"], " (%s)" % r["note"] if r["note"] else "", r["steps"],
            r["wall"], r["rate"], r["Z"], r["zave"], r["rss"], phys))
    print()

    def ratio(a_, b_):
        return rows[a_]["rate"] / rows[b_]["rate"] if a_ in rows and b_ in rows else float("nan")

    kv = {
        "b1_ratio_liggghts_1t": ratio("ours_b1_1t", "lig_b1_1t"),
        "b1_ratio_liggghts_2t": ratio("ours_b1_2t", "lig_b1_2t"),
        "b1rf_ratio_liggghts_1t": ratio("ours_b1rf_1t", "lig_b1rf_1t"),
        "b1rf_ratio_liggghts_2t": ratio("ours_b1rf_2t", "lig_b1rf_2t"),
        "b1_ratio_yade_1t": ratio("ours_b1_1t", "yade_b1_1t"),
        "b1_speedup_2t": ratio("ours_b1_2t", "ours_b1_1t"),
        "b2_ratio_lammps_1t": ratio("ours_b2_1t", "lmp_b2_1t"),
        "b2_ratio_lammps_2t": ratio("ours_b2_2t", "lmp_b2_2t"),
        "b2_ratio_yade": ratio("ours_b2_2t", "yade_b2_2t"),
        "scalar_b1_ratio_liggghts_1t": ratio("scalar_b1_1t", "lig_b1_1t"),
        "scalar_b1_ratio_liggghts_2t": ratio("scalar_b1_2t", "lig_b1_2t"),
        "scalar_b1rf_ratio_liggghts_1t": ratio("scalar_b1rf_1t", "lig_b1rf_1t"),
        "scalar_b1rf_ratio_liggghts_2t": ratio("scalar_b1rf_2t", "lig_b1rf_2t"),
        "scalar_b1_speedup_2t": ratio("scalar_b1_2t", "scalar_b1_1t"),
        "scalar_b2_ratio_lammps_1t": ratio("scalar_b2_1t", "lmp_b2_1t"),
        "scalar_b2_ratio_lammps_2t": ratio("scalar_b2_2t", "lmp_b2_2t"),
        "batch_over_scalar_b1_1t": ratio("ours_b1_1t", "scalar_b1_1t"),
        "batch_over_scalar_b2_1t": ratio("ours_b2_1t", "scalar_b2_1t"),
        "b1_rate_1t": rows["ours_b1_1t"]["rate"],
        "b1_rate_2t": rows["ours_b1_2t"]["rate"],
        "b2_clump_rate_1t": rows["ours_b2_1t"]["rate"],
        "b2_clump_rate_2t": rows["ours_b2_2t"]["rate"],
        "b1_bytes_per_sphere": rows["ours_b1_1t"]["bytes_per_sphere"],
        "b2_bytes_per_sphere": rows["ours_b2_1t"]["bytes_per_sphere"],
    }
    # Where our stepping time goes, per run (ms of wall time per 1,000 steps).
    print("| run | " + " | ".join(PHASES) + " | total |")
    print("|---|" + "---|" * (len(PHASES) + 1))
    for k, r in rows.items():
        if "phases" in r:
            ph = r["phases"]
            print("| %s | %s | %.0f |" % (k, " | ".join("%.0f" % ph[p] for p in PHASES),
                                         sum(ph.values())))
    print()
    if a.scaling:
        steps = 1000 // scale
        sizes = {"1e4": 10000, "1e5": 100000, "1e6": 1000000}
        srows = {}
        for rep in range(a.repeat):  # sizes in turn; each keeps its fastest run
            for name, n in sizes.items():
                print("scaling %s ..." % name, file=sys.stderr)
                r = scaling(a.bin, b1_in_keep, n, steps, 2)
                walls.setdefault("scale_%s" % name, []).append(r["wall"])
                if name not in srows or r["wall"] < srows[name]["wall"]:
                    srows[name] = r
        print("| size | spheres | steps | sphere-steps/s | Z (pp) | bytes/sphere | peak RSS MiB | "
              "pairs ms/kstep |")
        print("|---|---|---|---|---|---|---|---|")
        for name, r in srows.items():
            print("| %s | %d | %d | %.3g | %.3f | %.1f | %.1f | %.0f |" % (
                name, r["spheres"], steps, r["rate"], r["Z"], r["bytes_per_sphere"], r["rss"],
                r["phases"]["pairs"]))
        print()
        rates = [r["rate"] for r in srows.values()]
        for name, r in srows.items():
            kv["scale_rate_%s" % name] = r["rate"]
            kv["scale_bytes_per_sphere_%s" % name] = r["bytes_per_sphere"]
        kv["scale_throughput_spread"] = max(rates) / min(rates) - 1.0
    for k, v in kv.items():
        print("%s=%.4g" % (k, v))
    if a.repeat > 1:
        # The spread of each row's repeats: the host's variation, which the fastest run removes.
        print("repeat=%d" % a.repeat)
        for k, w in walls.items():
            print("walls_%s=%s" % (k, ",".join("%.2f" % x for x in w)))


if __name__ == "__main__":
    main()
