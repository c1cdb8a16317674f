// isoring as a library: load a graph, run it, read what it made. The whole public API is this header;
// node authors add engine/context.h (NodeContext, ports, params) and nodes/types.h (the port types).
//
//   isoring::Experiment e = isoring::Experiment::from_file("graphs/paper.yaml", {"pictures=false"});
//   isoring::Result r = e.run({.threads = 2});
//   if (!r.ok()) throw std::runtime_error(r.error());
//   double best = r.metrics()["best_error"];
//   std::vector<int> map = r.dense_targets();   // map[v]: the target vertex of source vertex v
//
// docs/library.md has the complete examples (C++ and Python).
#pragma once

#include "engine/executor.h"
#include "engine/graph.h"
#include "engine/registry.h"
#include "nodes/types.h"

#include <nlohmann/json.hpp>

#include <atomic>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

namespace isoring {

// isoring's own node types (load, geodesic, descriptor, ..., zoomout, error, the exports), as a copy:
// add one's own node types to it, and only the graphs loaded against it see them.
engine::Registry builtin_registry();

struct RunSettings {
  int threads = 0;                          // worker threads, 0: all cores; results do not depend on it
  std::filesystem::path run_dir;            // the run folder to write; empty: none (outputs stay in memory)
  bool log = false;                         // the progress log on stderr
  const std::atomic<bool>* stop = nullptr;  // set it from another thread (or a signal handler) to stop
  std::filesystem::path cache_dir;          // keep expensive node outputs here across runs; empty: none
};

class Result;

// A graph file (or text), loaded and validated against a registry. Loading throws engine::GraphError,
// whose what() is the command line's message (file:line:col: error: key.path: problem). An Experiment
// keeps its own copy of the registry, so it outlives the one it was loaded with.
class Experiment {
 public:
  // `overrides` are the command line's NAME=VALUE (a var) and NODE.PARAM=VALUE (a node param).
  static Experiment from_file(const std::string& path, const std::vector<std::string>& overrides = {},
                              const engine::Registry& registry = engine::Registry::global());
  // `name` stands for the file in messages.
  static Experiment from_text(const std::string& yaml, const std::string& name,
                              const std::vector<std::string>& overrides = {},
                              const engine::Registry& registry = engine::Registry::global());

  const engine::Graph& graph() const { return *graph_; }
  std::vector<std::string> node_ids() const;

  // Never throws for a failing node: the Result says what failed. Throws std::runtime_error when the
  // run folder or the cache cannot be written.
  Result run(const RunSettings& settings = {}) const;

 private:
  std::shared_ptr<const engine::Registry> registry_;  // the graph's node types point into it
  std::shared_ptr<const engine::Graph> graph_;
};

// A finished (or failed, or stopped) run: its metrics, each node's record, and every output in memory.
class Result {
 public:
  bool ok() const { return run_.ok; }
  // "node 'x' (type): message" when a node failed; "stopped" when the stop flag ended the run.
  const std::string& error() const { return run_.error; }
  const nlohmann::json& metrics() const { return run_.metrics; }
  const std::vector<engine::NodeRecord>& nodes() const { return run_.nodes; }
  double seconds() const { return run_.seconds; }

  // The map the graph reports: what its export_correspondences node writes, else the last node output
  // named "correspondences". nullptr when there is none (or it did not run).
  std::shared_ptr<const Correspondences> correspondences() const;
  // The dense map (every source vertex matched, in vertex order): what export_dense_map writes, else the
  // last output named "dense_map". nullptr when the graph makes none.
  std::shared_ptr<const Correspondences> dense_map() const;
  // dense_map() as one target vertex per source vertex (0-based); empty when there is no dense map.
  std::vector<int> dense_targets() const;

  // Any node's output by node id and port name; nullptr when absent, of another type, or not run.
  template <class T>
  std::shared_ptr<const T> output(const std::string& node, const std::string& port) const {
    return run_.output<T>(*graph_, node, port);
  }
  const engine::RunResult& run_result() const { return run_; }

 private:
  friend class Experiment;
  Result(std::shared_ptr<const engine::Registry> registry, std::shared_ptr<const engine::Graph> graph,
         engine::RunResult run)
      : registry_(std::move(registry)), graph_(std::move(graph)), run_(std::move(run)) {}
  // The correspondences bound to `consumer_type`'s input, else the last output port named `port`.
  std::shared_ptr<const Correspondences> reported(const std::string& consumer_type, const std::string& port) const;

  std::shared_ptr<const engine::Registry> registry_;
  std::shared_ptr<const engine::Graph> graph_;
  engine::RunResult run_;
};

}  // namespace isoring
