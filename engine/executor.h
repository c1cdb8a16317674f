// Runs a validated graph on a oneTBB flow graph: one continue_node per graph node, an edge per
// producer, so independent branches (the source and target halves) run at once. An exception in a
// node cancels the run and is reported with the node's id and type.
#pragma once

#include "engine/context.h"
#include "engine/graph.h"
#include "engine/log.h"
#include "engine/node_state.h"

#include <nlohmann/json.hpp>

#include <atomic>
#include <filesystem>
#include <string>
#include <vector>

namespace isoring::engine {

struct RunOptions {
  int threads = 0;                          // 0: all cores; results never depend on it
  std::filesystem::path run_dir;            // empty: no run folder
  std::string command_line;                 // recorded in the run folder
  Log* log = nullptr;                       // nullptr: a quiet log
  const std::atomic<bool>* stop = nullptr;  // set by a signal handler to stop early
  const class DiskCache* cache = nullptr;   // nodes that persist are read from / kept in it
  double memory_budget_mib = 0;             // the whole process's budget (--memory-budget); 0: none
};

struct NodeRecord {
  std::string id;
  std::string type;
  NodeState status = NodeState::pending;
  std::string reused;  // "" when computed here, else where it came from ("disk", "memory")
  double seconds = 0.0;
  double started = 0.0;  // seconds from the run's start to the node's: with `seconds`, the run's timeline
  std::string error;
  nlohmann::json metrics = nlohmann::json::object();
  std::vector<std::string> files;
};

struct RunResult {
  bool ok = false;
  std::string error;                        // "node 'x' (type): message" when a node failed
  std::string failed_node;                  // id of the node that failed
  std::vector<NodeRecord> nodes;            // in graph order
  std::vector<std::vector<Value>> outputs;  // [node][output port]
  nlohmann::json metrics = nlohmann::json::object();
  double seconds = 0.0;

  template <class T>
  std::shared_ptr<const T> output(const Graph& graph, const std::string& node, const std::string& port) const {
    int i = graph.index_of(node);
    if (i < 0) return nullptr;
    const auto& outs = graph.nodes[i].type->outputs;
    for (size_t k = 0; k < outs.size(); ++k)
      if (outs[k].name == port && outputs[i][k].type == typeid(T))
        return std::static_pointer_cast<const T>(outputs[i][k].data);
    return nullptr;
  }
};

// Never throws for a node's failure: the result says what failed. Throws std::runtime_error only when
// the run folder cannot be written.
RunResult execute(const Graph& graph, const RunOptions& options = {});

// Top-level metrics: every node's metrics merged; a key reported by two nodes is kept as NODE.key.
nlohmann::json merge_metrics(const std::vector<NodeRecord>& nodes);

// The metrics ../shared/BENCHMARK.md names, in the order tables show them first.
const std::vector<std::string>& benchmark_metrics();

}  // namespace isoring::engine
