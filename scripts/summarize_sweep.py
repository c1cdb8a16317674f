#!/usr/bin/env python3
"""Summarizes a pairs sweep of graphs/paper.yaml (results.csv) as Markdown: the sparse and dense error
figures over all its pairs, per class, and the pairs above 0.10.

    scripts/summarize_sweep.py SWEEP_DIR [--tuned FILE]

--tuned names a pairs file (lines `A B`, `#` comments) of the pairs settings were chosen on: they and
the others (held out) are also summarized apart.
"""
import argparse
import csv
import os
import statistics

COLUMNS = [("best_error", "sparse best"), ("mean_error", "sparse direct"), ("dense_best_error", "dense best"),
           ("dense_mean_error", "dense direct")]


def figures(rows, key):
    v = [float(r[key]) for r in rows if r.get(key)]
    if not v:
        return "-"
    return "{:.3f} / {:.3f} / {} of {} / {:.2f}".format(statistics.median(v), statistics.mean(v),
                                                       sum(x <= 0.10 for x in v), len(v), max(v))


def table(title, rows):
    print("\n{} ({} pairs): median / mean / at or under 0.10 / worst\n".format(title, len(rows)))
    print("| " + " | ".join(["class"] + [c[1] for c in COLUMNS] + ["seconds (median)"]) + " |")
    print("|" + "---|" * (len(COLUMNS) + 2))
    classes = sorted({r["pairs"].split("->")[0].rstrip("0123456789") for r in rows})
    for cls in classes + ["all"]:
        part = [r for r in rows if cls == "all" or r["pairs"].split("->")[0].rstrip("0123456789") == cls]
        secs = [float(r["seconds"]) for r in part if r.get("seconds")]
        print("| " + " | ".join([cls] + [figures(part, k) for k, _ in COLUMNS] +
                                ["{:.2f}".format(statistics.median(secs)) if secs else "-"]) + " |")


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("sweep")
    ap.add_argument("--tuned")
    args = ap.parse_args()
    with open(os.path.join(args.sweep, "results.csv")) as fh:
        rows = [r for r in csv.DictReader(fh) if r.get("status") == "ok"]
    table("All pairs", rows)
    if args.tuned:
        with open(args.tuned) as fh:
            tuned = {"->".join(line.split()[:2]) for line in fh if line.strip() and not line.startswith("#")}
        table("Pairs no setting was chosen on", [r for r in rows if r["pairs"] not in tuned])
        table("Pairs the settings were chosen on", [r for r in rows if r["pairs"] in tuned])
    bad = sorted((r for r in rows if float(r.get("dense_mean_error") or 0) > 0.10),
                 key=lambda r: -float(r["dense_mean_error"]))
    print("\nPairs whose dense direct error is above 0.10 ({}):\n".format(len(bad)))
    for r in bad:
        # map_margin is absent where no run ended elsewhere (and in sweeps made before it existed).
        margin = ", map_margin {:.2f}".format(float(r["map_margin"])) if r.get("map_margin") else ""
        print("- {}: dense direct {:.3f}, dense best {:.3f}, sparse best {:.3f}, map_residual {:.2f}, "
              "map_orientation {:+.2f}{}".format(r["pairs"], float(r["dense_mean_error"]), float(r["dense_best_error"]),
                                                 float(r["best_error"]), float(r["map_residual"]),
                                                 float(r["map_orientation"]), margin))
    margins = sorted(float(r["map_margin"]) if r.get("map_margin") else float("inf") for r in rows
                     if r.get("dense_mean_error"))
    if margins and any(m != float("inf") for m in margins):
        # The quarter of pairs whose winner won least clearly (no competitor counts as the clearest win).
        bound = margins[len(margins) // 4]
        low = [r for r in rows if r.get("dense_mean_error") and r.get("map_margin") and float(r["map_margin"]) < bound]
        high = [r for r in rows if r.get("dense_mean_error") and r not in low]
        count = lambda group, t: sum(float(r["dense_mean_error"]) > t for r in group)
        print("\nmap_margin below {:.2f} (the lowest quarter, {} pairs): {} dense direct errors above 0.10 and {} "
              "above 0.06; the other {} pairs: {} and {}".format(bound, len(low), count(low, 0.10), count(low, 0.06),
                                                                len(high), count(high, 0.10), count(high, 0.06)))


if __name__ == "__main__":
    main()
