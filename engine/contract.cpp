#include "engine/contract.h"

#include "engine/registry.h"

#include <deque>
#include <vector>

namespace isoring::engine {

const Params* ContractView::upstream(const std::string& type_name) const {
  std::vector<char> seen(graph_.nodes.size(), 0);
  std::deque<int> queue{node_};
  seen[node_] = 1;
  while (!queue.empty()) {
    const GraphNode& node = graph_.nodes[queue.front()];
    queue.pop_front();
    for (const auto& in : node.inputs) {
      if (in.producer < 0 || seen[in.producer]) continue;
      seen[in.producer] = 1;
      const GraphNode& producer = graph_.nodes[in.producer];
      if (producer.type->name == type_name) return &producer.params;
      queue.push_back(in.producer);
    }
  }
  return nullptr;
}

}  // namespace isoring::engine
