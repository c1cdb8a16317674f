"""isoring from Python: run a graph, read its results as numpy arrays, read run and sweep folders.

    import isoring
    r = isoring.run("graphs/paper.yaml", source="a.off", target="b.off", truth="identity", pictures=False)
    r.metrics["best_error"], r.correspondences.shape, r.dense_map[:10]

Keyword arguments are the graph's vars; node params go in `overrides` ({"affinity.sd2": 0.08}), both
exactly as `isoring run` takes them. docs/library.md has the whole API.
"""
import csv
import json
import os

from ._isoring import GraphError, __version__, load_mesh as _load_mesh, node_types
from . import _isoring

__all__ = ["GraphError", "RunError", "Result", "run", "load_mesh", "read_run", "read_sweep", "node_types",
           "__version__"]


class RunError(RuntimeError):
    """A node failed (or the run was stopped). `result` holds what finished: metrics, nodes, outputs."""

    def __init__(self, message, result):
        super().__init__(message)
        self.result = result


class Result:
    """A run's metrics (dict), its map as numpy arrays, and each node's record.

    correspondences: int64 (n, 2) array of (source vertex, target vertex), 0-based, or None.
    dense_map: int64 array with one target vertex per source vertex, or None when the graph makes none.
    nodes: a list of dicts with id, type, status, seconds, reused and error.
    """

    def __init__(self, metrics, correspondences, dense_map, nodes, seconds=None, folder=None):
        self.metrics = metrics
        self.correspondences = correspondences
        self.dense_map = dense_map
        self.nodes = nodes
        self.seconds = seconds
        self.folder = folder

    def __repr__(self):
        n = 0 if self.correspondences is None else len(self.correspondences)
        dense = "none" if self.dense_map is None else len(self.dense_map)
        return f"<isoring.Result: {len(self.metrics)} metrics, {n} correspondences, dense map {dense}>"


def _text(value):
    """A Python value as the command line writes it: true/false, numbers as typed, lists as YAML."""
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, (list, tuple)):
        return "[" + ", ".join(_text(v) for v in value) + "]"
    return os.fspath(value) if isinstance(value, os.PathLike) else str(value)


def run(graph, *, threads=0, out=None, log=False, cache=None, overrides=None, **vars):
    """Runs a graph file. Raises GraphError (with the file:line:col message) for a bad graph or value,
    ValueError for a bad mesh given directly, RunError when a node fails, KeyboardInterrupt on Ctrl-C."""
    args = [f"{k}={_text(v)}" for k, v in vars.items()]
    args += [f"{k}={_text(v)}" for k, v in (overrides or {}).items()]
    raw = _isoring.run(os.fspath(graph), args, int(threads), os.fspath(out) if out else "", bool(log),
                       os.fspath(cache) if cache else "")
    result = Result(json.loads(raw["metrics_json"]), raw["correspondences"], raw["dense_map"], raw["nodes"],
                    raw["seconds"], os.fspath(out) if out else None)
    if not raw["ok"]:
        raise RunError(raw["error"], result)
    return result


def load_mesh(path):
    """(V, F): float64 (n, 3) vertex positions and int64 (m, 3) triangles, in the file's order."""
    return _load_mesh(os.fspath(path))


def _number(text):
    for kind in (int, float):
        try:
            return kind(text)
        except ValueError:
            pass
    return text


def _read_csv(path):
    with open(path, newline="") as f:
        return [{k: _number(v) for k, v in row.items()} for row in csv.DictReader(f)]


def _columns(path, names):
    import numpy as np
    rows = _read_csv(path)
    return np.array([[row[n] for n in names] for row in rows], dtype=np.int64).reshape(len(rows), len(names))


def read_run(folder):
    """A run folder (`isoring run --out DIR`) as a Result: the nodes' metrics from metrics.json (its
    total_seconds as .seconds), nodes.json, and the maps its export nodes wrote (correspondences.csv,
    dense_map.csv), None where absent."""
    folder = os.fspath(folder)
    if not os.path.isfile(os.path.join(folder, "nodes.json")):
        raise FileNotFoundError(f"{folder}: not a run folder (no nodes.json)")
    with open(os.path.join(folder, "nodes.json")) as f:
        nodes = json.load(f)
    nodes = nodes.get("nodes", nodes) if isinstance(nodes, dict) else nodes
    metrics, seconds = {}, None
    if os.path.isfile(os.path.join(folder, "metrics.json")):
        with open(os.path.join(folder, "metrics.json")) as f:
            metrics = json.load(f)
        # The run's bookkeeping, beside the nodes' metrics: as run() gives them.
        for key in ("ok", "error", "timings"):
            metrics.pop(key, None)
        seconds = metrics.pop("total_seconds", None)
    corr_path = os.path.join(folder, "correspondences.csv")
    dense_path = os.path.join(folder, "dense_map.csv")
    corr = _columns(corr_path, ["source_vertex", "target_vertex"]) if os.path.isfile(corr_path) else None
    dense = None
    if os.path.isfile(dense_path):
        pairs = _columns(dense_path, ["source", "target"])
        dense = pairs[:, 1].copy()
    return Result(metrics, corr, dense, nodes, seconds, folder)


def read_sweep(folder, dataframe=True):
    """A sweep folder's results.csv: a pandas DataFrame when pandas is installed (and `dataframe`),
    else a list of dicts, one per point, numbers as numbers."""
    path = os.path.join(os.fspath(folder), "results.csv")
    if not os.path.isfile(path):
        raise FileNotFoundError(f"{os.fspath(folder)}: not a sweep folder (no results.csv)")
    if dataframe:
        try:
            import pandas
        except ImportError:
            pandas = None
        if pandas is not None:
            return pandas.read_csv(path)
    return _read_csv(path)
