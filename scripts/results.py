#!/usr/bin/env python3
"""Runs a graph (default graphs/paper.yaml) on the shared TOSCA and cactus pairs and prints a Markdown
table of the ../shared/BENCHMARK.md metrics, wall time and peak memory per pair.

    scripts/results.py [--graph G] [--data DIR] [--out DIR] [--quick] [override ...]

DIR defaults to ../shared/data beside the repository. Every pair runs as its own `isoring run`, so the
peak memory is that process's. --quick runs one pair per class.
"""
import argparse
import json
import os
import subprocess
import sys

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))

# The thesis's Table 6.1 errors over sqrt(area) (../shared/BENCHMARK.md), for comparison.
THESIS = {"cat": 0.24, "michael": 0.25, "david": 0.25, "centaur": 0.19, "victoria": 0.25}


def pairs(data, quick):
    out = []
    t = os.path.join(data, "tosca")
    for a, b, sym in [("cat0", "cat2", "cat"), ("michael1", "michael2", "michael"), ("victoria0", "victoria4", "victoria")]:
        out.append(("tosca", a, b, os.path.join(t, a + ".off"), os.path.join(t, b + ".off"), "identity",
                    "sym:" + os.path.join(t, sym + ".sym")))
    f = os.path.join(data, "tosca5k")
    with open(os.path.join(f, "pairs.txt")) as fh:
        listed = [line.split() for line in fh if line.strip()]
    # A fixed sample: every 7th pair of the protocol's list, which covers all four classes.
    step = 7
    chosen = listed[::step]
    if quick:
        seen, chosen = set(), []
        for a, b in listed:
            cls = a.rstrip("0123456789")
            if cls not in seen:
                seen.add(cls)
                chosen.append((a, b))
    for a, b in chosen:
        c = os.path.join(f, "corres")
        out.append(("tosca5k", a, b, os.path.join(f, a + ".off"), os.path.join(f, b + ".off"),
                    "vts:{},{}".format(os.path.join(c, a + ".vts"), os.path.join(c, b + ".vts")),
                    "vts:{},{}".format(os.path.join(c, a + ".vts"), os.path.join(c, b + ".sym.vts"))))
    c = os.path.join(data, "cactus")
    out.append(("cactus", "cactus0", "cactus9", os.path.join(c, "cactus0.ply"), os.path.join(c, "cactus9.ply"),
                "identity", ""))
    return out


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--graph", default=os.path.join(ROOT, "graphs", "paper.yaml"))
    ap.add_argument("--data", default=os.path.join(ROOT, "..", "shared", "data"))
    ap.add_argument("--out", default=os.path.join(ROOT, "runs", "results"))
    ap.add_argument("--binary", default=os.path.join(ROOT, "build", "isoring"))
    ap.add_argument("--quick", action="store_true")
    ap.add_argument("--sets", default="tosca,tosca5k,cactus", help="comma-separated sets to run (tosca, tosca5k, cactus)")
    ap.add_argument("overrides", nargs="*")
    args = ap.parse_args()
    if not os.path.isdir(args.data):
        sys.exit("results: no data folder at {} (the shared TOSCA meshes)".format(args.data))

    print("graph `{}` {}\n".format(os.path.relpath(args.graph, ROOT), " ".join(args.overrides)))
    print("| set | pair | n_matches | best_error | mean_error | hit_0.05 | hit_0.10 | hit_0.25 | error (units) "
          "| dense direct | dense best | dense hit_0.10 | thesis / sqrt(area) | wall s | peak MiB |")
    print("|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|")
    best = []
    for pair in [p for p in pairs(args.data, args.quick) if p[0] in args.sets.split(",")]:
        # Peak memory per pair: each run is measured alone by a fresh interpreter child.
        probe = [sys.executable, "-c",
                 "import json,os,resource,subprocess,sys,time;t=time.time();"
                 "r=subprocess.run(sys.argv[1:],stdout=subprocess.DEVNULL,stderr=subprocess.PIPE,text=True);"
                 "print(json.dumps({'wall':time.time()-t,'rss':resource.getrusage(resource.RUSAGE_CHILDREN).ru_maxrss,"
                 "'rc':r.returncode,'err':r.stderr[-400:]}))"]
        kind, a, b, src, tgt, truth, truth_sym = pair
        out = os.path.join(args.out, "{}-{}-{}".format(kind, a, b))
        cmd = [args.binary, "run", args.graph, "source=" + src, "target=" + tgt, "truth=" + truth,
               "truth_sym=" + truth_sym, "--out", out, "-q"] + args.overrides
        info = json.loads(subprocess.run(probe + cmd, capture_output=True, text=True).stdout)
        try:
            with open(os.path.join(out, "metrics.json")) as fh:
                m = json.load(fh)
        except OSError:
            m = {"ok": False}
        if not m.get("ok"):
            print("| {} | {} -> {} | failed: {} |".format(kind, a, b, m.get("error", info["err"].strip()[-200:])))
            continue
        cls = a.rstrip("0123456789")
        best.append(m["best_error"])
        dense = lambda k, f: f.format(m[k]) if k in m else ""  # graphs without a dense map leave these empty
        print("| {} | {} -> {} | {} | {:.3f} | {:.3f} | {:.2f} | {:.2f} | {:.2f} | {:.3g} | {} | {} | {} | {} | {:.2f} | {:.0f} |".format(
            kind, a, b, m["n_matches"], m["best_error"], m["mean_error"], m["hit_0.05"], m["hit_0.10"],
            m["hit_0.25"], m["mean_error_units"] * m["best_error"] / m["mean_error"] if m["mean_error"] else 0.0,
            dense("dense_mean_error", "{:.3f}"), dense("dense_best_error", "{:.3f}"), dense("dense_hit_0.10", "{:.2f}"),
            THESIS.get(cls, "") if kind != "cactus" else "", info["wall"], info["rss"] / 1024.0))
        sys.stdout.flush()
    if best:
        print("\n{} pairs: best_error median {:.3f}, mean {:.3f}, worst {:.3f}; {} of {} at or under 0.10".format(
            len(best), sorted(best)[len(best) // 2], sum(best) / len(best), max(best),
            sum(1 for x in best if x <= 0.10), len(best)))


if __name__ == "__main__":
    main()
