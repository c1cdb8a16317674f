"""Rewrites a graph file's text so that a node sits between each of its two load nodes (src, tgt) and
everything that read them: the loads are renamed raw_src and raw_tgt, the new node takes their name,
so every other node is the graph's own. Used by decimated_pairs.py, perturbed_graph.py and holed_graph.py."""
import argparse
import os
import re
import sys

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


def insert_after_loads(text, node_of, new_vars, script):
    """`node_of(name)` gives the new node's flow mapping (e.g. '{type: decimate, in: {mesh: raw_src.mesh}}');
    `new_vars` are lines added under `vars:`. Exits naming `script` if the loads are not one per line."""
    out, found = [], 0
    for line in text.splitlines():
        m = re.match(r"^  (src|tgt):(\s+)\{type: load,(.*)$", line)
        if m:
            name = m.group(1)
            out.append(f"  raw_{name}:{m.group(2)[:-4] or ' '}{{type: load,{m.group(3)}")
            out.append(f"  {name}: {node_of(name)}")
            found += 1
        elif line == "vars:":
            out += [line, *new_vars]
        else:
            out.append(line)
    if found != 2:
        sys.exit(f"{script}: the graph needs load nodes named src and tgt, one per line")
    return "\n".join(out) + "\n"


def write_graph_main(doc, rewrite):
    """The command line of a script that writes `rewrite(text)` of a graph (default graphs/paper.yaml)."""
    ap = argparse.ArgumentParser(description=doc, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--graph", default=os.path.join(ROOT, "graphs", "paper.yaml"))
    ap.add_argument("out", help="the graph file to write")
    args = ap.parse_args()
    with open(args.graph) as f, open(args.out, "w") as g:
        g.write(rewrite(f.read()))
