#!/usr/bin/env python3
"""What the on-disk cache (--cache) saves on a repeated sweep, as a table.

    scripts/bench_cache.py [--rounds N] [--data DIR] [--workloads thesis,ablation]

Workloads: the thesis grid (graphs/sweeps/thesis_grid.yaml, 729 points on tosca5k cat0 -> cat2) and
an ablation of the paper graph over the 8 pairs of graphs/sweeps/ablation-pairs.txt x
affinity.order=[first, double]. Each round runs every variant once, one after the other, so that the
machine's drift falls on all of them alike:

    none      no --cache folder (points still share nodes in memory)
    cold      --cache into an empty folder
    warm      --cache again, into the folder the cold run filled
    cold-all  --cache --cache-all (the affinity matrices too) into an empty folder
    warm-all  the same again

The table gives the median wall time over rounds, its ratio to `none` in the same rounds, the node
computations the sweep made and the cache folder's size afterwards.
"""
import argparse
import os
import re
import shutil
import statistics
import subprocess
import sys
import tempfile
import time

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
VARIANTS = ["none", "cold", "warm", "cold-all", "warm-all"]


def workloads(data):
    t = os.path.join(data, "tosca5k")
    return {
        "thesis": ["sweep", os.path.join(ROOT, "graphs/sweeps/thesis_grid.yaml"), "source=" + os.path.join(t, "cat0.off"),
                   "target=" + os.path.join(t, "cat2.off"), "truth=identity"],
        "ablation": ["sweep", os.path.join(ROOT, "graphs/paper.yaml"),
                     "pairs={file: %s, dir: %s}" % (os.path.join(ROOT, "graphs/sweeps/ablation-pairs.txt"), t),
                     "affinity.order=[first, double]"],
    }


def run(binary, args, out, cache, keep_all):
    cmd = [binary] + args + ["--out", out, "-q"]
    if cache:
        cmd += ["--cache", cache] + (["--cache-all"] if keep_all else [])
    start = time.time()
    r = subprocess.run(cmd, capture_output=True, text=True)
    wall = time.time() - start
    if r.returncode != 0:
        sys.exit("bench_cache: {} failed:\n{}".format(" ".join(cmd), r.stderr[-2000:] + r.stdout[-2000:]))
    m = re.search(r"\((\d+) node computations, (\d+) shared\)", r.stdout + r.stderr)
    return wall, int(m.group(1)) if m else -1


def folder_mib(path):
    total = 0
    for name in os.listdir(path):
        total += os.path.getsize(os.path.join(path, name))
    return total / (1024 * 1024)


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--rounds", type=int, default=2)
    ap.add_argument("--data", default=os.path.join(ROOT, "..", "shared", "data"))
    ap.add_argument("--binary", default=os.path.join(ROOT, "build", "isoring"))
    ap.add_argument("--workloads", default="thesis,ablation")
    args = ap.parse_args()
    if not os.path.isdir(os.path.join(args.data, "tosca5k")):
        sys.exit("bench_cache: no tosca5k meshes at {}".format(os.path.join(args.data, "tosca5k")))
    chosen = args.workloads.split(",")
    all_workloads = workloads(args.data)
    for w in chosen:
        if w not in all_workloads:
            sys.exit("bench_cache: no workload {} (there are {})".format(w, ", ".join(all_workloads)))
    scratch = tempfile.mkdtemp(prefix="isoring-bench-cache-")
    rows = []
    try:
        for w in chosen:
            walls = {v: [] for v in VARIANTS}
            computed, mib = {}, {}
            for r in range(args.rounds):
                caches = {"plain": os.path.join(scratch, "%s-%d-cache" % (w, r)),
                          "all": os.path.join(scratch, "%s-%d-cache-all" % (w, r))}
                for v in VARIANTS:
                    cache = None if v == "none" else caches["all" if v.endswith("all") else "plain"]
                    out = os.path.join(scratch, "%s-%d-%s" % (w, r, v))
                    wall, n = run(args.binary, all_workloads[w], out, cache, v.endswith("all"))
                    walls[v].append(wall)
                    computed[v] = n
                    mib[v] = folder_mib(cache) if cache else 0.0
                    print("  {} round {} {}: {:.1f} s, {} computations".format(w, r + 1, v, wall, n), file=sys.stderr)
                    shutil.rmtree(out)
                shutil.rmtree(caches["plain"])
                shutil.rmtree(caches["all"])
            none = statistics.median(walls["none"])
            for v in VARIANTS:
                wall = statistics.median(walls[v])
                rows.append((w, v, wall, wall / none, computed[v], mib[v]))
    finally:
        shutil.rmtree(scratch, ignore_errors=True)
    print("| workload | variant | wall (s, median of {}) | x none | node computations | cache MiB |".format(args.rounds))
    print("|---|---|---:|---:|---:|---:|")
    for w, v, wall, ratio, n, size in rows:
        print("| {} | {} | {:.1f} | {:.2f} | {} | {:.1f} |".format(w, v, wall, ratio, n, size))


if __name__ == "__main__":
    main()
