#include "engine/dag_run.h"

#include "engine/topo_order.h"

#include <oneapi/tbb/flow_graph.h>
#include <oneapi/tbb/task_arena.h>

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

}  // namespace

std::vector<unsigned> chain_priorities(const std::vector<std::vector<int>>& producers,
                                       const std::vector<unsigned>& weights) {
  if (!weights.empty() && weights.size() != producers.size())
    throw std::invalid_argument("chain_priorities: one weight per node, or none");
  auto weight = [&](size_t i) { return weights.empty() ? 1u : weights[i]; };
  // From the sinks up (the reverse of dependence order): a node's consumers all have their depth
  // before it gets its own. Nodes on or behind a cycle are not in the order and keep their weight.
  std::vector<unsigned> depth(producers.size());
  for (size_t i = 0; i < depth.size(); ++i) depth[i] = weight(i);
  const std::vector<int> order = topological_order(producers).order;
  for (auto it = order.rbegin(); it != order.rend(); ++it)
    for (int q : producers[static_cast<size_t>(*it)]) {
      const auto p = static_cast<size_t>(q);
      depth[p] = std::max(depth[p], depth[static_cast<size_t>(*it)] + weight(p));
    }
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
  if (!topological_order(preds).cycle.empty())
    throw std::invalid_argument("run_dag: the graph has a cycle; its nodes could never run");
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

void with_threads(int threads, const std::function<void()>& body) {
  if (threads > 0) {
    tbb::task_arena arena(threads);
    arena.execute(body);
  } else {
    body();
  }
}

}  // namespace isoring::engine
