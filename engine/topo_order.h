// A DAG's nodes in dependence order: the one topological sort and cycle finder of the engine, used by
// the graph loader (to sort a graph's nodes and name a cycle), by run_dag (to refuse a cycle) and by
// chain_priorities (to walk from the sinks up).
#pragma once

#include <vector>

namespace isoring::engine {

struct TopoOrder {
  // Every node whose producers all come before it, each after its producers; among the ready ones the
  // smallest index first, so that a graph already in order keeps it.
  std::vector<int> order;
  // Empty when there is no cycle. Otherwise one cycle, each node a producer of the next and the last a
  // producer of the first; `order` then lacks the nodes on a cycle or downstream of one.
  std::vector<int> cycle;
};

// `producers[i]`: the nodes node i takes inputs from (repeats allowed), each in [0, producers.size()).
TopoOrder topological_order(const std::vector<std::vector<int>>& producers);

}  // namespace isoring::engine
