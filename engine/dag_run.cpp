#include "engine/dag_run.h"

#include <oneapi/tbb/flow_graph.h>

#include <algorithm>
#include <memory>
#include <stdexcept>
#include <string>

namespace isoring::engine {

namespace {

std::vector<std::vector<int>> distinct(const std::vector<std::vector<int>>& producers) {
  std::vector<std::vector<int>> out = producers;
  for (auto& p : out) {
    std::sort(p.begin(), p.end());
    p.erase(std::unique(p.begin(), p.end()), p.end());
  }
  return out;
}

// Kahn's algorithm from the sources: every node is reached exactly when there is no cycle.
bool acyclic(const std::vector<std::vector<int>>& preds) {
  std::vector<int> waiting(preds.size());
  std::vector<std::vector<size_t>> consumers(preds.size());
  for (size_t i = 0; i < preds.size(); ++i) {
    waiting[i] = static_cast<int>(preds[i].size());
    for (int p : preds[i]) consumers[static_cast<size_t>(p)].push_back(i);
  }
  std::vector<size_t> ready;
  for (size_t i = 0; i < preds.size(); ++i)
    if (waiting[i] == 0) ready.push_back(i);
  size_t reached = 0;
  while (!ready.empty()) {
    const size_t i = ready.back();
    ready.pop_back();
    ++reached;
    for (size_t c : consumers[i])
      if (--waiting[c] == 0) ready.push_back(c);
  }
  return reached == preds.size();
}

}  // namespace

std::vector<unsigned> chain_priorities(const std::vector<std::vector<int>>& producers) {
  const size_t n = producers.size();
  const std::vector<std::vector<int>> preds = distinct(producers);
  std::vector<int> pending(n, 0);  // consumers not yet given their depth
  for (const auto& p : preds)
    for (int q : p) ++pending[static_cast<size_t>(q)];
  // Kahn's order from the sinks up: a node's depth is final once all its consumers have theirs.
  std::vector<unsigned> depth(n, 1);
  std::vector<size_t> ready;
  for (size_t i = 0; i < n; ++i)
    if (pending[i] == 0) ready.push_back(i);
  while (!ready.empty()) {
    const size_t i = ready.back();
    ready.pop_back();
    for (int q : preds[i]) {
      const auto u = static_cast<size_t>(q);
      depth[u] = std::max(depth[u], depth[i] + 1);
      if (--pending[u] == 0) ready.push_back(u);
    }
  }
  for (size_t i = 0; i < n; ++i)
    if (pending[i] > 0) depth[i] = 1;
  return depth;
}

void run_dag(const std::vector<std::vector<int>>& producers, const std::function<void(size_t)>& task,
             const std::vector<unsigned>& priorities) {
  const std::vector<std::vector<int>> preds = distinct(producers);
  if (!priorities.empty() && priorities.size() != preds.size())
    throw std::invalid_argument("run_dag: one priority per node, or none");
  for (size_t i = 0; i < preds.size(); ++i)
    for (int p : preds[i])
      if (p < 0 || static_cast<size_t>(p) >= preds.size() || static_cast<size_t>(p) == i)
        throw std::invalid_argument("run_dag: node " + std::to_string(i) + " has producer " + std::to_string(p) +
                                    ", not another node of the graph");
  if (!acyclic(preds)) throw std::invalid_argument("run_dag: the graph has a cycle; its nodes could never run");
  using Node = tbb::flow::continue_node<tbb::flow::continue_msg>;
  tbb::flow::graph g;
  std::vector<std::unique_ptr<Node>> nodes;
  nodes.reserve(preds.size());
  for (size_t i = 0; i < preds.size(); ++i)
    nodes.push_back(std::make_unique<Node>(
        g, [&task, i](const tbb::flow::continue_msg&) { task(i); },
        priorities.empty() ? tbb::flow::no_priority : priorities[i]));
  for (size_t i = 0; i < preds.size(); ++i)
    for (int p : preds[i]) tbb::flow::make_edge(*nodes[static_cast<size_t>(p)], *nodes[i]);
  for (size_t i = 0; i < preds.size(); ++i)
    if (preds[i].empty()) nodes[i]->try_put(tbb::flow::continue_msg());
  g.wait_for_all();
}

}  // namespace isoring::engine
