#!/usr/bin/env python3
"""Speed and memory of the feature and paper graphs on the full-resolution TOSCA pairs, as tables.

    scripts/benchmark.py [--repeat N] [--threads T] [--data DIR]

Each configuration runs N times (default 3) as its own `isoring run`; the tables give medians of the
wall time, of each node's time (from metrics.json) and of the peak resident memory.
"""
import argparse
import json
import os
import statistics
import subprocess
import sys

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))

PROBE = ("import json,resource,subprocess,sys,time;t=time.time();"
         "r=subprocess.run(sys.argv[1:],stdout=subprocess.DEVNULL,stderr=subprocess.DEVNULL);"
         "print(json.dumps({'wall':time.time()-t,'rss':resource.getrusage(resource.RUSAGE_CHILDREN).ru_maxrss,"
         "'rc':r.returncode}))")


def measure(cmd, out):
    info = json.loads(subprocess.run([sys.executable, "-c", PROBE] + cmd, capture_output=True, text=True).stdout)
    with open(os.path.join(out, "metrics.json")) as fh:
        return info, json.load(fh)


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--repeat", type=int, default=3)
    ap.add_argument("--threads", type=int, default=0)
    ap.add_argument("--data", default=os.path.join(ROOT, "..", "shared", "data"))
    ap.add_argument("--binary", default=os.path.join(ROOT, "build", "isoring"))
    args = ap.parse_args()
    t = os.path.join(args.data, "tosca")
    if not os.path.isdir(t):
        sys.exit("benchmark: no TOSCA meshes at {}".format(t))
    cat = ["source=" + os.path.join(t, "cat0.off"), "target=" + os.path.join(t, "cat2.off"), "truth=identity",
           "truth_sym=sym:" + os.path.join(t, "cat.sym")]
    michael = ["source=" + os.path.join(t, "michael1.off"), "target=" + os.path.join(t, "michael2.off"),
               "truth=identity", "truth_sym=sym:" + os.path.join(t, "michael.sym")]
    # The paper graph with its pictures (the default) and without them (pictures=false).
    configs = [
        ("features", "cat0", ["source=" + os.path.join(t, "cat0.off")]),
        ("features", "michael1", ["source=" + os.path.join(t, "michael1.off")]),
        ("paper", "cat0 -> cat2", cat),
        ("paper", "cat0 -> cat2, pictures=false", cat + ["pictures=false"]),
        ("paper", "michael1 -> michael2", michael),
        ("paper", "michael1 -> michael2, pictures=false", michael + ["pictures=false"]),
    ]
    print("{} runs each, --threads {} ({} cores here); medians\n".format(args.repeat, args.threads or "all",
                                                                       os.cpu_count()))
    print("| graph | mesh | vertices | wall s | peak MiB | slowest nodes (s) |\n|---|---|---|---|---|---|")
    for graph, name, overrides in configs:
        out = os.path.join(ROOT, "runs", "benchmark", graph + "-" + name.split()[0] + ("-nopic" if "pictures" in name else ""))
        walls, rss, nodes, m = [], [], {}, {}
        for _ in range(args.repeat):
            cmd = [args.binary, "run", os.path.join(ROOT, "graphs", graph + ".yaml"), "--out", out, "-q",
                   "--threads", str(args.threads)] + overrides
            info, m = measure(cmd, out)
            if info["rc"] != 0:
                sys.exit("benchmark: {} failed: {}".format(" ".join(cmd), m.get("error")))
            walls.append(info["wall"])
            rss.append(info["rss"] / 1024.0)
            for k, v in m["timings"].items():
                nodes.setdefault(k, []).append(v)
        med = {k: statistics.median(v) for k, v in nodes.items()}
        top = sorted(med.items(), key=lambda kv: -kv[1])[:5]
        vertices = m.get("src.vertices", m.get("vertices", ""))
        print("| {} | {} | {} | {:.2f} | {:.0f} | {} |".format(
            graph, name, vertices, statistics.median(walls), statistics.median(rss),
            ", ".join("{} {:.2f}".format(k, v) for k, v in top)))
        sys.stdout.flush()


if __name__ == "__main__":
    main()
