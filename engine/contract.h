// What a node type's contract check (NodeType::check) sees at load time: the node's resolved params
// and the params of the nodes upstream of it, so that a check can say "consensus needs second-order
// distances" before anything runs, at the param that asks for it.
#pragma once

#include "engine/graph.h"

#include <string>

namespace isoring::engine {

class ContractView {
 public:
  ContractView(const Graph& graph, int node) : graph_(graph), node_(node) {}
  const Params& params() const { return graph_.nodes[node_].params; }
  // The params of the nearest node of `type_name` upstream of this one (breadth first through the
  // inputs), or nullptr when there is none.
  const Params* upstream(const std::string& type_name) const;

 private:
  const Graph& graph_;
  int node_;
};

}  // namespace isoring::engine
