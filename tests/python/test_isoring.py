"""ctest's python_module: the Python module against the command line, on the built-in procedural pair.
Run with PYTHONPATH=BUILD/python and ISORING_BINARY=BUILD/isoring, from the repository root."""
import csv
import json
import os
import re
import signal
import subprocess
import sys
import tempfile
import time
import unittest

import numpy as np

import isoring

BINARY = os.environ.get("ISORING_BINARY", "build/isoring")
# A small graph: fast, with sparse and dense outputs, on the identity-truth built-in pair.
SMALL = """
graph: small
vars: {source: builtin:creature, target: builtin:creature-bent, rings: 3}
nodes:
  src:      {type: load, params: {path: "${source}"}}
  tgt:      {type: load, params: {path: "${target}"}}
  geo_src:  {type: geodesic, in: {mesh: src.mesh}, params: {radius: 0.08, centres: sample, spacing: 0.03}}
  geo_tgt:  {type: geodesic, in: {mesh: tgt.mesh}, params: {radius: 0.08, centres: sample, spacing: 0.03}}
  desc_src: {type: descriptor, in: {geodesics: geo_src.geodesics}, params: {radius: 0.05, rings: "${rings}"}}
  desc_tgt: {type: descriptor, in: {geodesics: geo_tgt.geodesics}, params: {radius: 0.05, rings: "${rings}"}}
  feat_src: {type: nms, in: {descriptor: desc_src.descriptor}, params: {max_features: 20}}
  feat_tgt: {type: nms, in: {descriptor: desc_tgt.descriptor}, params: {max_features: 20}}
  affinity: {type: affinity, in: {source: feat_src.features, target: feat_tgt.features}}
  spectral: {type: spectral, in: {affinity: affinity.affinity}}
  match:    {type: discretize, in: {scores: spectral.scores}}
  error:    {type: error, in: {correspondences: match.correspondences, geodesics: geo_tgt.geodesics}, params: {truth: identity}}
  export:   {type: export_correspondences, in: {correspondences: match.correspondences, metrics: error.metrics}}
"""


def cli(*args):
    return subprocess.run([BINARY, *args], capture_output=True, text=True)


class PythonModule(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.tmp = tempfile.TemporaryDirectory()
        cls.graph = os.path.join(cls.tmp.name, "small.yaml")
        with open(cls.graph, "w") as f:
            f.write(SMALL)

    @classmethod
    def tearDownClass(cls):
        cls.tmp.cleanup()

    def test_result_equals_the_command_line(self):
        out = os.path.join(self.tmp.name, "cli-run")
        done = cli("run", self.graph, "rings=4", "--out", out, "--quiet")
        self.assertEqual(done.returncode, 0, done.stderr)
        r = isoring.run(self.graph, rings=4, threads=2)
        with open(os.path.join(out, "metrics.json")) as f:
            expected = json.load(f)
        # metrics.json adds the run's own bookkeeping to the nodes' metrics.
        for key in ("ok", "timings", "total_seconds"):
            expected.pop(key)
        self.assertEqual(set(r.metrics), set(expected))
        for key, value in expected.items():
            self.assertEqual(r.metrics[key], value, key)
        self.assertIn("best_error", r.metrics)
        folder = isoring.read_run(out)
        np.testing.assert_array_equal(folder.correspondences, r.correspondences)
        self.assertEqual(folder.metrics, r.metrics)

    def test_arrays_shapes_and_dtypes(self):
        r = isoring.run(self.graph)
        self.assertEqual(r.correspondences.dtype, np.int64)
        self.assertEqual(r.correspondences.ndim, 2)
        self.assertEqual(r.correspondences.shape[1], 2)
        self.assertGreater(len(r.correspondences), 5)
        self.assertIsNone(r.dense_map)  # this graph makes no dense map
        self.assertEqual([n["id"] for n in r.nodes][:2], ["src", "tgt"])
        self.assertTrue(all(n["status"] == "ok" and n["seconds"] >= 0 for n in r.nodes))
        path = os.path.join(self.tmp.name, "tri.off")
        with open(path, "w") as f:
            f.write("OFF\n3 1 0\n0 0 0\n1.5 0 0\n0 1 0\n3 0 1 2\n")
        v, f = isoring.load_mesh(path)
        self.assertEqual((v.shape, v.dtype, f.shape, f.dtype), ((3, 3), np.float64, (1, 3), np.int64))
        np.testing.assert_array_equal(f, [[0, 1, 2]])
        self.assertEqual(v[1, 0], 1.5)

    def test_dense_map_of_the_paper_graph(self):
        r = isoring.run("graphs/paper.yaml", pictures=False, threads=2)
        self.assertEqual(r.dense_map.dtype, np.int64)
        self.assertEqual(r.dense_map.ndim, 1)
        sources = r.correspondences[:, 0]
        self.assertGreater(len(r.dense_map), sources.max())  # one row per source vertex
        self.assertTrue((r.dense_map >= 0).all())
        self.assertLessEqual(r.metrics["dense_mean_error"], 0.05)

    def test_broken_graph_raises_with_the_command_lines_message(self):
        bad = os.path.join(self.tmp.name, "bad.yaml")
        with open(bad, "w") as f:
            f.write(SMALL.replace("max_features: 20}", "max_featurs: 20}", 1))
        done = cli("validate", bad)
        self.assertEqual(done.returncode, 1)
        with self.assertRaises(isoring.GraphError) as caught:
            isoring.run(bad)
        self.assertEqual(str(caught.exception), done.stderr.strip())
        self.assertIn("bad.yaml:", str(caught.exception))
        with self.assertRaises(isoring.GraphError):
            isoring.run(self.graph, overrides={"affinity.sd1": -1})
        with self.assertRaises(isoring.RunError) as failed:
            isoring.run(self.graph, source=os.path.join(self.tmp.name, "missing.off"))
        self.assertIn("missing.off", str(failed.exception))
        with self.assertRaises(ValueError):
            isoring.load_mesh(os.path.join(self.tmp.name, "missing.off"))

    def test_ctrl_c_stops_a_run(self):
        # SIGINT once the first node has finished: the run ends with a KeyboardInterrupt before the
        # graph's other nodes have all run (the whole graph takes seconds).
        code = "import isoring; isoring.run('graphs/paper.yaml', pictures=False, threads=1, log=True)"
        child = subprocess.Popen([sys.executable, "-c", code], stderr=subprocess.PIPE, text=True)
        lines = []
        for line in child.stderr:
            lines.append(line)
            if " done in " in line:
                break
        child.send_signal(signal.SIGINT)
        rest = child.stderr.read()
        child.stderr.close()
        child.wait(timeout=60)
        log = "".join(lines) + rest
        self.assertNotEqual(child.returncode, 0)
        self.assertIn("KeyboardInterrupt", log)
        with open("graphs/paper.yaml") as f:
            nodes = len(re.findall(r"^  \w+: *\{type:", f.read(), re.MULTILINE))
        self.assertGreater(nodes, 10)
        self.assertLess(log.count(" done in "), nodes, log)

    def test_read_sweep_matches_results_csv(self):
        out = os.path.join(self.tmp.name, "sweep")
        done = cli("sweep", self.graph, "rings=[2, 3]", "--out", out, "--quiet")
        self.assertEqual(done.returncode, 0, done.stderr)
        with open(os.path.join(out, "results.csv"), newline="") as f:
            rows = list(csv.DictReader(f))
        plain = isoring.read_sweep(out, dataframe=False)
        self.assertEqual(len(plain), 2)
        for row, got in zip(rows, plain):
            self.assertEqual(set(row), set(got))
            for key, text in row.items():
                if isinstance(got[key], float):
                    self.assertAlmostEqual(got[key], float(text))
                else:
                    self.assertEqual(str(got[key]), text)
        try:
            import pandas  # noqa: F401
        except ImportError:
            return
        frame = isoring.read_sweep(out)
        self.assertEqual(list(frame.columns), list(rows[0].keys()))
        self.assertEqual(len(frame), 2)
        np.testing.assert_allclose(frame["best_error"].to_numpy(), [float(r["best_error"]) for r in rows])


if __name__ == "__main__":
    unittest.main()
