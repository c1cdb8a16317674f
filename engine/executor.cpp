#include "engine/executor.h"

#include "engine/dag_run.h"
#include "engine/disk_cache.h"
#include "engine/node_key.h"
#include "engine/node_run.h"
#include "engine/registry.h"
#include "engine/run_folder.h"

#include <algorithm>
#include <chrono>
#include <map>
#include <memory>
#include <mutex>

namespace isoring::engine {

namespace {
using Clock = std::chrono::steady_clock;
double seconds_since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }
// Thrown out of a failed node's task to cancel the flow graph; the node has recorded why already.
struct NodeFailed {};
}  // namespace

const std::vector<std::string>& benchmark_metrics() {
  // The node types declare them (the error node, from its evaluation's list), read once the types are in.
  static const std::vector<std::string> names = [] {
    std::vector<std::string> columns;
    const Registry& registry = Registry::global();
    for (const auto& type : registry.names())
      for (const auto& m : registry.find(type)->benchmark_columns)
        if (std::find(columns.begin(), columns.end(), m) == columns.end()) columns.push_back(m);
    return columns;
  }();
  return names;
}

nlohmann::json merge_metrics(const std::vector<NodeRecord>& nodes) {
  std::map<std::string, int> count;
  for (const auto& n : nodes)
    for (const auto& [key, _] : n.metrics.items()) ++count[key];
  nlohmann::json merged = nlohmann::json::object();
  for (const auto& n : nodes)
    for (const auto& [key, value] : n.metrics.items()) merged[count[key] > 1 ? n.id + "." + key : key] = value;
  return merged;
}

RunResult execute(const Graph& graph, const RunOptions& options) {
  Log quiet(false);
  Log& log = options.log ? *options.log : quiet;
  const size_t n = graph.nodes.size();

  RunResult result;
  result.nodes.resize(n);
  result.outputs.resize(n);
  for (size_t i = 0; i < n; ++i) {
    result.nodes[i].id = graph.nodes[i].id;
    result.nodes[i].type = graph.nodes[i].type->name;
    result.outputs[i].resize(graph.nodes[i].type->outputs.size());
  }

  std::unique_ptr<RunFolder> folder;
  if (!options.run_dir.empty()) {
    folder = std::make_unique<RunFolder>(options.run_dir, options.command_line);
    folder->start(graph, options.command_line, options.threads);
    log.open_file(options.run_dir / "run.log");
  }

  std::mutex mutex;  // guards result.nodes, result.error and the folder's status file
  const auto t0 = Clock::now();

  const std::vector<std::string> keys = options.cache ? node_keys(graph) : std::vector<std::string>();
  auto run_one = [&](size_t i) {
    const GraphNode& node = graph.nodes[i];
    const double started = seconds_since(t0);
    std::vector<Value> inputs;
    for (const auto& in : node.inputs) inputs.push_back(result.outputs[in.producer][in.producer_port_index]);
    NodeOutcome outcome = run_node_cached(node, options.cache ? keys[i] : std::string(), std::move(inputs), log,
                                          options.run_dir, options.stop, options.cache, options.memory_budget_mib);
    std::lock_guard lock(mutex);
    NodeRecord& r = result.nodes[i];
    r.seconds = outcome.seconds;
    r.started = started;
    r.files = outcome.files;
    if (!outcome.ok) {
      r.status = NodeState::failed;
      r.error = outcome.error;
      if (result.failed_node.empty()) {
        result.failed_node = node.id;
        result.error = "node '" + node.id + "' (" + node.type->name + "): " + outcome.error;
      }
      if (folder) folder->update(result.nodes);
      throw NodeFailed();  // cancels the flow graph; caught at wait_for_all
    }
    result.outputs[i] = std::move(outcome.outputs);
    r.status = NodeState::ok;
    r.reused = outcome.reused;
    r.metrics = std::move(outcome.metrics);
    if (outcome.reused.empty())
      log.info("[{}] {} done in {:.3f} s", node.id, node.type->name, r.seconds);
    else
      log.info("[{}] {} reused from the {} cache (same key) in {:.3f} s", node.id, node.type->name, outcome.reused,
               r.seconds);
    if (folder) folder->update(result.nodes);
  };

  std::vector<std::vector<int>> producers(n);
  for (size_t i = 0; i < n; ++i)
    for (const auto& in : graph.nodes[i].inputs) producers[i].push_back(static_cast<int>(in.producer));
  auto body = [&] {
    try {
      std::vector<unsigned> weights;
      for (const auto& node : graph.nodes) weights.push_back(node.type->chain_weight);
      run_dag(producers, run_one, chain_priorities(producers, weights));
    } catch (const NodeFailed&) {
      // The failing node recorded itself; the graph is cancelled and the rest does not run.
    } catch (const std::exception& e) {
      // Not a node's failure (the scheduler's own, or memory): the run still must not look ok.
      std::lock_guard lock(mutex);
      if (result.failed_node.empty()) {
        result.failed_node = "(engine)";
        result.error = std::string("the engine stopped: ") + e.what();
      }
    }
  };

  with_threads(options.threads, body);

  result.seconds = seconds_since(t0);
  for (auto& r : result.nodes)
    if (r.status == NodeState::pending) r.status = NodeState::cancelled;
  result.ok = result.failed_node.empty();
  result.metrics = merge_metrics(result.nodes);
  if (folder) folder->finish(result);
  return result;
}

}  // namespace isoring::engine
