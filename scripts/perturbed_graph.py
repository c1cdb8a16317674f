#!/usr/bin/env python3
"""Writes a graph (default graphs/paper.yaml) with a perturb node after each load: every vertex of
both meshes moved by a seeded Gaussian step of `noise` mean edge lengths (rms), the source and the
target with seeds of their own. The faces and the vertex order stay, so a sweep over pairs.txt
scores the noisy shapes against the same ground truth. Prints nothing; run the written graph as any
other:

    scripts/perturbed_graph.py [--graph G] OUT.yaml
    build/isoring sweep OUT.yaml pictures=false pairs=../shared/data/tosca5k/pairs.txt noise=0.3 --out DIR -q

Vars of the written graph: noise (0.3), direction (any or normal), seed (1, the source's) and
seed_t (2, the target's).
"""
from graph_edit import insert_after_loads, write_graph_main


def perturbed_graph(text):
    """The graph with perturb nodes between its loads and everything that read them."""
    def node_of(name):
        seed = "${seed}" if name == "src" else "${seed_t}"
        return (f'{{type: perturb, in: {{mesh: raw_{name}.mesh}}, '
                f'params: {{sigma: "${{noise}}", direction: "${{direction}}", seed: "{seed}"}}}}')
    return insert_after_loads(
        text, node_of,
        ["  noise: 0.3                       # rms step of every vertex, in mean edge lengths",
         "  direction: any                   # any (isotropic) or normal",
         "  seed: 1                          # the source's noise",
         "  seed_t: 2                        # the target's noise"],
        "perturbed_graph.py")


if __name__ == "__main__":
    write_graph_main(__doc__, perturbed_graph)
