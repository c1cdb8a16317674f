"""ctest's graph_scripts: the scripts that write graphs (scripts/perturbed_graph.py, scripts/holed_graph.py,
scripts/decimated_pairs.py --write-graph) give graph files that load, and the perturbed one runs on the built-in procedural pair
and still finds its planted map. Run with ISORING_BINARY=BUILD/isoring, from the repository root."""
import json
import os
import subprocess
import sys
import tempfile
import unittest

BINARY = os.environ.get("ISORING_BINARY", "build/isoring")


def script(name, *args):
    subprocess.run([sys.executable, os.path.join("scripts", name), *args], check=True)


class GraphScripts(unittest.TestCase):
    def test_written_graphs_load(self):
        with tempfile.TemporaryDirectory() as d:
            perturbed, decimated = os.path.join(d, "perturbed.yaml"), os.path.join(d, "decimated.yaml")
            holed = os.path.join(d, "holed.yaml")
            script("perturbed_graph.py", perturbed)
            script("holed_graph.py", holed)
            script("decimated_pairs.py", "--write-graph", decimated)
            for graph in (perturbed, holed, decimated):
                subprocess.run([BINARY, "validate", graph], check=True, stdout=subprocess.DEVNULL)

    def test_perturbed_graph_runs_and_keeps_the_planted_map(self):
        with tempfile.TemporaryDirectory() as d:
            graph, out = os.path.join(d, "perturbed.yaml"), os.path.join(d, "run")
            script("perturbed_graph.py", graph)
            subprocess.run([BINARY, "run", graph, "noise=0.1", "direction=normal", "pictures=false", "--out", out, "-q"],
                           check=True, stdout=subprocess.DEVNULL)
            with open(os.path.join(out, "metrics.json")) as f:
                m = json.load(f)
            self.assertAlmostEqual(m["src.rms_displacement"], 0.1, delta=0.01)
            self.assertAlmostEqual(m["tgt.rms_displacement"], 0.1, delta=0.01)
            self.assertGreater(m["src.area"], m["raw_src.area"])
            self.assertLess(m["dense_mean_error"], 0.10)

    def test_holed_graph_runs_and_counts_what_it_cannot_reach(self):
        with tempfile.TemporaryDirectory() as d:
            graph, out = os.path.join(d, "holed.yaml"), os.path.join(d, "run")
            script("holed_graph.py", graph)
            subprocess.run([BINARY, "run", graph, "hole_radius=0.05", "pictures=false", "--out", out, "-q"],
                           check=True, stdout=subprocess.DEVNULL)
            with open(os.path.join(out, "metrics.json")) as f:
                m = json.load(f)
            self.assertGreater(m["src.faces_removed"], 0)
            self.assertGreater(m["tgt.faces_removed"], 0)
            self.assertIn("dense_n_unreachable", m)
            self.assertLess(m["dense_mean_error"], 0.10)

    def test_a_graph_without_two_load_lines_is_refused_by_name(self):
        with tempfile.TemporaryDirectory() as d:
            bad = os.path.join(d, "bad.yaml")
            with open(bad, "w") as f:
                f.write("graph: bad\nnodes:\n  src: {type: load, params: {path: builtin:creature}}\n")
            done = subprocess.run([sys.executable, "scripts/perturbed_graph.py", "--graph", bad, os.path.join(d, "o.yaml")],
                                  capture_output=True, text=True)
            self.assertNotEqual(done.returncode, 0)
            self.assertIn("perturbed_graph.py: the graph needs load nodes named src and tgt", done.stderr)


if __name__ == "__main__":
    unittest.main()
