#!/usr/bin/env python3
"""Writes a graph (default graphs/paper.yaml) with a cut_holes node after each load: `holes` holes of
radius `hole_radius` (relative to sqrt(area)) cut in both meshes, the source and the target with seeds
of their own. The vertices stay, so a sweep over pairs.txt scores the partial shapes against the same
ground truth. Prints nothing; run the written graph as any other:

    scripts/holed_graph.py [--graph G] OUT.yaml
    build/isoring sweep OUT.yaml pictures=false pairs=../shared/data/tosca5k/pairs.txt --out DIR -q

Vars of the written graph: holes (1), hole_radius (0.08), seed (1, the source's) and seed_t (2, the
target's).
"""
from graph_edit import insert_after_loads, write_graph_main


def holed_graph(text):
    """The graph with cut_holes nodes between its loads and everything that read them."""
    def node_of(name):
        seed = "${seed}" if name == "src" else "${seed_t}"
        return (f'{{type: cut_holes, in: {{mesh: raw_{name}.mesh}}, '
                f'params: {{holes: "${{holes}}", radius: "${{hole_radius}}", seed: "{seed}"}}}}')
    return insert_after_loads(
        text, node_of,
        ["  holes: 1                         # holes cut in each mesh",
         "  hole_radius: 0.08                # each hole's radius / sqrt(area)",
         "  seed: 1                          # the source's holes",
         "  seed_t: 2                        # the target's holes"],
        "holed_graph.py")


if __name__ == "__main__":
    write_graph_main(__doc__, holed_graph)
