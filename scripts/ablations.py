#!/usr/bin/env python3
"""Runs the thesis's experiments as isoring sweeps on the shared tosca5k pairs and writes docs/ablations.md.

    scripts/ablations.py [--data DIR] [--out DIR] [--binary B] [--skip-exact] [--resume]

Every experiment is one `isoring sweep` command, printed in the page so it can be rerun alone:
  - the thesis grid (section 6.2, Table 6.1): graphs/sweeps/thesis_grid.yaml, 729 points per pair, Hungarian
    and greedy;
  - rings 1..9, linear vs exponential isorings (Table 6.2), Hungarian and greedy;
  - first, second and double order affinity; whole vs partial triangles;
  - fast marching vs exact vs Dijkstra (Table 6.3);
each on the thesis pipeline (graphs/sweeps/thesis_grid.yaml at a pinned point) and, except the grid and the
geodesic methods, on isoring's default pipeline (graphs/paper.yaml).
"""
import argparse
import csv
import json
import shutil
import os
import statistics
import subprocess
import sys
import time

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
PAIRS = "graphs/sweeps/ablation-pairs.txt"
GRID = "graphs/sweeps/thesis_grid.yaml"
PAPER = "graphs/paper.yaml"
# The thesis's Table 6.1 errors over sqrt(area) (../shared/BENCHMARK.md); TOSCA "human" stands for david and michael.
THESIS = {"cat": 0.24, "centaur": 0.19, "david": 0.25, "michael": 0.25}
# The thesis's cat settings in scale-free units: rho_B 10.68 and sd2 6.88 over sqrt(area) 140.
THESIS_POINT = ["radius=0.075", "affinity.sd1=0.1", "affinity.sd2=0.05"]


def both(key):
    """An axis name that sets the source and target halves together."""
    return "{0}_src.{1},{0}_tgt.{1}".format(*key.split("."))


RESUME = False


def run_sweep(binary, graph, args, out, threads=0):
    if not RESUME and os.path.isdir(os.path.join(ROOT, out)):
        shutil.rmtree(os.path.join(ROOT, out))
    if os.path.exists(os.path.join(ROOT, out, "results.jsonl")):
        cmd = [binary, "sweep", graph] + args + ["--resume", out, "-q"]
    else:
        cmd = [binary, "sweep", graph] + args + ["--out", out, "-q"]
    if threads:
        cmd += ["--threads", str(threads)]
    shown = " ".join(("'" + a + "'") if any(c in a for c in "[{ ,") else a for a in cmd[1:])
    print("running: isoring " + shown, file=sys.stderr)
    t = time.time()
    r = subprocess.run(cmd, cwd=ROOT, capture_output=True, text=True)
    wall = time.time() - t
    results = os.path.join(ROOT, out, "results.jsonl")
    if r.returncode not in (0, 1) or not os.path.exists(results):
        sys.exit("ablations: the sweep failed:\n" + r.stderr)
    rows = [json.loads(line) for line in open(results) if line.strip()]
    return rows, wall, "isoring " + shown.replace(" --resume " + out, " --out " + out)


def pair_of(row):
    return row["values"]["pairs"]


def cls(pair):
    return pair.split("->")[0].rstrip("0123456789")


def fmt(x, digits=3):
    return "-" if x is None else "{:.{}f}".format(x, digits)


def best(rows):
    ok = [r for r in rows if r["status"] == "ok" and "best_error" in r["metrics"]]
    return min(ok, key=lambda r: r["metrics"]["best_error"]) if ok else None


def table(header, lines):
    out = ["| " + " | ".join(header) + " |", "|" + "---|" * len(header)]
    out += ["| " + " | ".join(str(c) for c in line) + " |" for line in lines]
    return "\n".join(out)


def by(rows, *keys):
    groups = {}
    for r in rows:
        groups.setdefault(tuple(r["values"].get(k) for k in keys), []).append(r)
    return groups


def summary_table(rows, axis, label):
    """Median and mean best_error over the pairs for each value of `axis` (and the matcher)."""
    lines = []
    groups = by(rows, axis, "match.method")
    for (value, method), rs in sorted(groups.items(), key=lambda kv: (str(kv[0][1]), kv[0][0])):
        errs = [r["metrics"]["best_error"] for r in rs if r["status"] == "ok"]
        direct = [r["metrics"]["mean_error"] for r in rs if r["status"] == "ok"]
        hits = [r["metrics"]["hit_0.10"] for r in rs if r["status"] == "ok"]
        if not errs:
            continue
        lines.append([value, method or "", len(errs), fmt(statistics.median(errs)), fmt(statistics.mean(errs)),
                      fmt(statistics.mean(direct)), fmt(statistics.mean(hits), 2)])
    return table([label, "matching", "pairs", "median best_error", "mean best_error", "mean mean_error",
                  "mean hit_0.10"], lines)


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--data", default=os.path.join("..", "shared", "data", "tosca5k"),
                    help="the tosca5k folder, relative to the repository root or absolute")
    ap.add_argument("--out", default=os.path.join("runs", "ablations"))
    ap.add_argument("--binary", default=os.path.join(ROOT, "build", "isoring"))
    ap.add_argument("--skip-exact", action="store_true", help="leave out the exact geodesics (minutes per mesh)")
    ap.add_argument("--resume", action="store_true",
                    help="finish the sweeps already in --out instead of starting afresh (their wall times then "
                         "count only this run's share)")
    args = ap.parse_args()
    global RESUME
    RESUME = args.resume
    if not os.path.isdir(os.path.join(ROOT, args.data)):
        sys.exit("ablations: no tosca5k folder at {} (the shared data)".format(args.data))
    pairs = "pairs={{file: {}, dir: {}}}".format(PAIRS, args.data)
    matchers = "match.method=[hungarian, greedy]"
    out = lambda name: os.path.join(args.out, name)
    md = []
    commands = []

    # 1. The grid, per pair, Hungarian and greedy (Table 6.1).
    grid, grid_wall, cmd = run_sweep(args.binary, GRID, [pairs, matchers], out("grid"))
    commands.append(cmd)
    lines = []
    for pair, rs in sorted(by(grid, "pairs").items()):
        h = best([r for r in rs if r["values"]["match.method"] == "hungarian"])
        g = best([r for r in rs if r["values"]["match.method"] == "greedy"])
        m = h["metrics"]
        lines.append([pair[0], h["values"]["radius"], h["values"]["affinity.sd1"], h["values"]["affinity.sd2"],
                      m["feat_src.n_features"], m["feat_tgt.n_features"], fmt(m["best_error"]),
                      fmt(g["metrics"]["best_error"]), fmt(m["mean_error"]), fmt(m["hit_0.10"], 2),
                      THESIS[cls(pair[0])]])
    per_pair = len(grid) / max(1, len(by(grid, "pairs")))
    md.append("## The thesis grid (section 6.2, Table 6.1)\n\n"
              "9 base radii x 9 sd1 x 9 sd2 with the 1-isoring descriptor, for each pair and for Hungarian and "
              "greedy matching ({} points in all, {:.0f} per pair); the best point of each pair by best_error with "
              "Hungarian, and greedy's best. Errors over sqrt(target area); the thesis's column is its Table 6.1 error "
              "for the class (TOSCA decimated to 6-8k vertices, mesh units over sqrt(area)).\n\n"
              .format(len(grid), per_pair))
    md.append(table(["pair", "radius", "sd1", "sd2", "|f_S|", "|f_T|", "e_H best", "e_G best", "mean_error (H)",
                     "hit_0.10 (H)", "thesis e / sqrt(area)"], lines))
    all_best = [r["metrics"]["best_error"] for r in grid if r["status"] == "ok"]
    md.append("\n\nOver all {} grid points: median best_error {:.3f}, quartiles {:.3f} .. {:.3f}.\n".format(
        len(all_best), statistics.median(all_best), *statistics.quantiles(all_best, n=4)[::2]))

    # 2-4. One-axis experiments on both pipelines.
    experiments = [
        ("Rings 1..9, linear vs exponential (Table 6.2)",
         [both("desc.rings") + "={linspace: [1, 9, 9]}", both("desc.spacing") + "=[linear, exponential]"],
         both("desc.rings"), "rings", both("desc.spacing")),
        ("First, second and double order affinity", ["affinity.order=[first, second, double]"], "affinity.order",
         "order", None),
        ("Whole vs partial triangles", [both("desc.area") + "=[whole, partial]"], both("desc.area"), "area", None),
    ]
    for title, axes, axis, label, second in experiments:
        md.append("\n## {}\n".format(title))
        for name, graph, extra in [("thesis pipeline", GRID, THESIS_POINT + ([both("desc.rings") + "=9"] if "rings" not in axis else [])),
                                   ("isoring default pipeline", PAPER, [])]:
            tag = "{}-{}".format(label, "thesis" if graph == GRID else "paper")
            rows, wall, cmd = run_sweep(args.binary, graph, extra + axes + [pairs, matchers], out(tag))
            commands.append(cmd)
            md.append("\n**{}** ({} points)\n\n".format(name, len(rows)))
            if second:
                for value, rs in sorted(by(rows, second).items()):
                    md.append("{}: {}\n\n".format(second.split(",")[0].split(".")[1], value[0]))
                    md.append(summary_table(rs, axis, label) + "\n\n")
            else:
                md.append(summary_table(rows, axis, label) + "\n")

    # 5. Geodesic methods (Table 6.3): the thesis pipeline on two pairs, one thread so the times are clean.
    methods = "[fmm, dijkstra]" if args.skip_exact else "[fmm, dijkstra, exact]"
    geo_pairs = "pairs={{file: graphs/sweeps/geodesic-pairs.txt, dir: {}}}".format(args.data)
    rows, wall, cmd = run_sweep(args.binary, GRID, THESIS_POINT + [
        both("geo.method") + "=" + methods, both("geo.centres") + "=sample", both("geo.spacing") + "=0.08",
        "match.method=hungarian", geo_pairs], out("geodesic"), threads=1)
    commands.append(cmd)
    lines = []
    for r in sorted(rows, key=lambda r: (pair_of(r), r["values"][both("geo.method")])):
        if r["status"] != "ok":
            lines.append([pair_of(r), r["values"][both("geo.method")], "-", "-", "-", "failed: " + r["error"][:60]])
            continue
        s = r["node_seconds"]
        feature = sum(s[k] for k in ("src", "tgt", "geo_src", "geo_tgt", "desc_src", "desc_tgt", "feat_src", "feat_tgt"))
        lines.append([pair_of(r), r["values"][both("geo.method")], r["metrics"]["feat_src.n_features"],
                      fmt(feature, 2), fmt(r["seconds"], 2), fmt(r["metrics"]["best_error"])])
    md.append("\n## Fast marching vs exact vs Dijkstra (Table 6.3)\n\n"
              "The thesis pipeline at its cat point, vicinities around a sample of centres 0.08 apart (exact costs "
              "one full propagation, about 0.27 s here, per centre), one thread. Feature time is load, geodesics, "
              "descriptor and NMS for both meshes, the sum of those nodes' own times; the error distances use each "
              "method's own target geodesics.\n\n")
    md.append(table(["pair", "method", "|f_S|", "feature phase s", "whole point s", "best_error"], lines) + "\n")
    md.append("\nWith centres this sparse, NMS keeps about 90 to 145 features (each centre has few neighbours to "
              "beat), so the affinity over them dominates the point's time; the feature phase is the comparison "
              "the thesis makes.\n")

    md.append("\n## Commands\n\nEach table above came from one of these (run from the repository root):\n\n```\n" +
              "\n".join(commands) + "\n```\n")
    page = os.path.join(ROOT, "docs", "ablations.md")
    # The hand-written findings survive regeneration: they sit between the markers.
    findings = "<!-- findings -->\n## Findings\n\n(none written yet)\n<!-- /findings -->\n"
    if os.path.exists(page):
        text = open(page).read()
        a, b = text.find("<!-- findings -->"), text.find("<!-- /findings -->")
        if a >= 0 and b > a:
            findings = text[a:b + len("<!-- /findings -->")] + "\n"
    with open(page, "w") as f:
        f.write(HEADER + findings + "\n" + "".join(md))
    print("ablations: wrote " + os.path.relpath(page, ROOT))


HEADER = """# Ablations: the thesis's experiments, rerun

Generated by `scripts/ablations.py` (do not edit by hand; rerun it). Pairs: `graphs/sweeps/ablation-pairs.txt`,
the first two pairs of each class in the tosca5k protocol list, with its ground truth; errors are the protocol's
geodesic error over sqrt(target area), best_error taking the better of the direct and the flipped ground
truth per map, mean_error the direct one. Sweep timings are in docs/performance.md.

"""

if __name__ == "__main__":
    main()
