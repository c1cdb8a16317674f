// The Python module's native part, isoring._isoring: runs a graph through the library API with the GIL
// released, and turns its outputs into numpy arrays. python/isoring/__init__.py is the module users see.
#include "engine/graph.h"
#include "engine/json_dump.h"
#include "algorithms/io/mesh_io.h"
#include "isoring/isoring.h"

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <chrono>
#include <future>
#include <optional>
#include <thread>

namespace py = pybind11;

namespace {

// (n, 2) int64: source and target vertex of each match, 0-based.
py::array_t<std::int64_t> pairs_array(const isoring::Correspondences& c) {
  py::array_t<std::int64_t> out({static_cast<py::ssize_t>(c.matches.size()), py::ssize_t{2}});
  auto a = out.mutable_unchecked<2>();
  for (size_t k = 0; k < c.matches.size(); ++k) {
    a(k, 0) = c.matches[k].source_vertex;
    a(k, 1) = c.matches[k].target_vertex;
  }
  return out;
}

py::list nodes_list(const std::vector<isoring::engine::NodeRecord>& nodes) {
  py::list out;
  for (const auto& r : nodes) {
    py::dict d;
    d["id"] = r.id;
    d["type"] = r.type;
    d["status"] = isoring::engine::to_string(r.status);
    d["seconds"] = r.seconds;
    d["reused"] = r.reused;
    d["error"] = r.error;
    out.append(d);
  }
  return out;
}

// Runs on a worker thread while this (the calling) thread, GIL released, wakes every 50 ms to let
// Python look at its signals: a Ctrl-C sets the engine's stop flag, the run ends at the next check in
// a node, and the KeyboardInterrupt is raised once the worker has finished.
py::dict run(const std::string& graph_file, const std::vector<std::string>& overrides, int threads,
             const std::string& out, bool log, const std::string& cache) {
  const isoring::Experiment experiment = isoring::Experiment::from_file(graph_file, overrides);
  std::atomic<bool> stop{false};
  isoring::RunSettings settings;
  settings.threads = threads;
  settings.run_dir = out;
  settings.log = log;
  settings.stop = &stop;
  settings.cache_dir = cache;
  std::optional<isoring::Result> result;
  std::exception_ptr failure;
  bool interrupted = false;
  {
    py::gil_scoped_release release;
    std::promise<void> finished;
    auto done = finished.get_future();
    std::thread worker([&] {
      try {
        result.emplace(experiment.run(settings));
      } catch (...) {
        failure = std::current_exception();
      }
      finished.set_value();
    });
    while (done.wait_for(std::chrono::milliseconds(50)) != std::future_status::ready) {
      py::gil_scoped_acquire acquire;
      if (!interrupted && PyErr_CheckSignals() != 0) {  // leaves the KeyboardInterrupt set on this thread
        interrupted = true;
        stop = true;
      }
    }
    worker.join();
  }
  if (interrupted) throw py::error_already_set();
  if (failure) std::rethrow_exception(failure);

  py::dict d;
  d["ok"] = result->ok();
  d["error"] = result->error();
  d["metrics_json"] = isoring::engine::dump_json(result->metrics());
  d["nodes"] = nodes_list(result->nodes());
  d["seconds"] = result->seconds();
  auto corr = result->correspondences();
  d["correspondences"] = corr ? py::object(pairs_array(*corr)) : py::object(py::none());
  auto dense = result->dense_targets();
  if (dense.empty()) {
    d["dense_map"] = py::none();
  } else {
    py::array_t<std::int64_t> a(static_cast<py::ssize_t>(dense.size()));
    std::copy(dense.begin(), dense.end(), a.mutable_data());
    d["dense_map"] = a;
  }
  return d;
}

// (V, F): float64 (n, 3) positions and int64 (m, 3) triangles, as the file has them (polygons fanned).
py::tuple load_mesh(const std::string& path) {
  const auto raw = isoring::mesh_io::read_mesh(path);
  py::array_t<double> v({static_cast<py::ssize_t>(raw.positions.size()), py::ssize_t{3}});
  auto va = v.mutable_unchecked<2>();
  for (size_t i = 0; i < raw.positions.size(); ++i)
    for (int c = 0; c < 3; ++c) va(i, c) = raw.positions[i][c];
  py::array_t<std::int64_t> f({static_cast<py::ssize_t>(raw.faces.size()), py::ssize_t{3}});
  auto fa = f.mutable_unchecked<2>();
  for (size_t i = 0; i < raw.faces.size(); ++i)
    for (int c = 0; c < 3; ++c) fa(i, c) = raw.faces[i][c];
  return py::make_tuple(v, f);
}

}  // namespace

PYBIND11_MODULE(_isoring, m) {
  m.doc() = "isoring's native part; use the isoring package";
  static py::exception<isoring::engine::GraphError> graph_error(m, "GraphError", PyExc_ValueError);
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const isoring::engine::GraphError& e) {
      graph_error(e.what());
    } catch (const isoring::mesh_io::MeshError& e) {
      PyErr_SetString(PyExc_ValueError, e.what());
    }
  });
  m.attr("__version__") = ISORING_VERSION;
  m.def("run", &run, py::arg("graph"), py::arg("overrides"), py::arg("threads"), py::arg("out"), py::arg("log"),
        py::arg("cache"));
  m.def("load_mesh", &load_mesh, py::arg("path"));
  m.def("node_types", [] { return isoring::builtin_registry().names(); });
}
