#!/usr/bin/env python3
"""Scores a graph (default graphs/paper.yaml) on triangulations nobody tuned on: the full-resolution
TOSCA pairs of ../shared/data/tosca, each mesh decimated on its own to a vertex count (quadric edge
collapse, the decimate node), in both directions and at three pairs of counts. Decimation gives
other triangulations than tosca5k's remeshing (anisotropic, and different on the two sides), while
the identity ground truth still holds through each kept vertex's file index. Prints a Markdown table.

    scripts/decimated_pairs.py [--graph G] [--data DIR] [--out DIR] [--counts 3000x3000,...] [override ...]
    scripts/decimated_pairs.py [--graph G] --write-graph FILE   # only write the decimating graph, for a sweep

The graph's two load nodes `src` and `tgt` are renamed raw_src and raw_tgt and a decimate node takes
their place, so every other node is the graph's own.
"""
import argparse
import json
import os
import subprocess
import sys
import tempfile

from graph_edit import insert_after_loads

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
PAIRS = [("cat0", "cat2", "cat"), ("michael1", "michael2", "michael"), ("victoria0", "victoria4", "victoria")]
COUNTS = [(3000, 3000), (5000, 8000), (8000, 4000)]


def decimated_graph(text):
    """The graph with decimate nodes between its loads and everything that read them."""
    def node_of(name):
        count = "${verts}" if name == "src" else "${verts_t}"
        return f'{{type: decimate, in: {{mesh: raw_{name}.mesh}}, params: {{vertices: "{count}"}}}}'
    return insert_after_loads(text, node_of, ["  verts: 5000", "  verts_t: 5000"], "decimated_pairs.py")


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--graph", default=os.path.join(ROOT, "graphs", "paper.yaml"))
    ap.add_argument("--data", default=os.path.join(ROOT, "..", "shared", "data"))
    ap.add_argument("--out", default=None, help="keep the run folders here (default: a temporary folder)")
    ap.add_argument("--counts", default=",".join(f"{a}x{b}" for a, b in COUNTS),
                    help="source x target vertex counts, comma-separated (default %(default)s)")
    ap.add_argument("--write-graph", metavar="FILE",
                    help="write the graph with its decimate nodes (vars verts, verts_t) to FILE and stop")
    ap.add_argument("overrides", nargs="*")
    args = ap.parse_args()
    try:
        counts = [tuple(int(n) for n in c.split("x")) for c in args.counts.split(",")]
        if any(len(c) != 2 or min(c) < 4 for c in counts):
            raise ValueError
    except ValueError:
        sys.exit(f"decimated_pairs.py: --counts wants pairs such as 3000x3000,5000x8000, got {args.counts!r}")
    if args.write_graph:
        with open(args.graph) as f, open(args.write_graph, "w") as g:
            g.write(decimated_graph(f.read()))
        return
    exe = os.path.join(ROOT, "build", "isoring")
    tosca = os.path.join(args.data, "tosca")
    if not os.path.isdir(tosca):
        sys.exit(f"decimated_pairs.py: {tosca} not found (the full-resolution TOSCA meshes)")
    out = args.out or tempfile.mkdtemp(prefix="isoring-decimated-")
    graph = os.path.join(out, "decimated.yaml")
    os.makedirs(out, exist_ok=True)
    with open(args.graph) as f, open(graph, "w") as g:
        g.write(decimated_graph(f.read()))
    print("| pair | vertices | best_error | mean_error | dense direct | dense best | map_residual | map_orientation | "
          "map_margin | s |")
    print("|---|---|---|---|---|---|---|---|---|---|")
    direct = []
    for a, b, cls in PAIRS:
        for src, tgt in ((a, b), (b, a)):
            for n_src, n_tgt in counts:
                run = os.path.join(out, f"{src}-{tgt}-{n_src}-{n_tgt}")
                cmd = [exe, "run", graph, f"source={tosca}/{src}.off", f"target={tosca}/{tgt}.off", "truth=identity",
                       f"truth_sym=sym:{tosca}/{cls}.sym", f"verts={n_src}", f"verts_t={n_tgt}", "pictures=false",
                       *args.overrides, "--out", run, "-q"]
                done = subprocess.run(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
                if done.returncode != 0:
                    print(f"| {src} -> {tgt} | {n_src} -> {n_tgt} | failed: {done.stderr.strip()[:200]} |")
                    continue
                with open(os.path.join(run, "metrics.json")) as f:
                    m = json.load(f)
                direct.append(m["dense_mean_error"])
                margin = f"{m['map_margin']:.2f}" if "map_margin" in m else "none"  # absent: no run ended elsewhere
                print(f"| {src} -> {tgt} | {n_src} -> {n_tgt} | {m['best_error']:.3f} | {m['mean_error']:.3f} | "
                      f"{m['dense_mean_error']:.3f} | {m['dense_best_error']:.3f} | {m['map_residual']:.2f} | "
                      f"{m['map_orientation']:+.2f} | {margin} | {m['total_seconds']:.1f} |")
    if direct:
        direct.sort()
        median = direct[len(direct) // 2] if len(direct) % 2 else 0.5 * sum(direct[len(direct) // 2 - 1:][:2])
        print(f"\n{len(direct)} runs: dense direct median {median:.3f}, "
              f"{sum(e <= 0.10 for e in direct)} of {len(direct)} at or under 0.10, worst {direct[-1]:.3f}")


if __name__ == "__main__":
    main()
