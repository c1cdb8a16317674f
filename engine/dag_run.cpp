#include "engine/dag_run.h"

#include <oneapi/tbb/flow_graph.h>

#include <algorithm>
#include <memory>
#include <stdexcept>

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
