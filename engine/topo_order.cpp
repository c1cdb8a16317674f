#include "engine/topo_order.h"

#include <algorithm>
#include <functional>
#include <queue>

namespace isoring::engine {

TopoOrder topological_order(const std::vector<std::vector<int>>& producers) {
  const size_t n = producers.size();
  std::vector<std::vector<int>> consumers(n);
  std::vector<int> waiting(n, 0);  // producer edges not yet placed
  for (size_t i = 0; i < n; ++i)
    for (int p : producers[i]) {
      consumers[static_cast<size_t>(p)].push_back(static_cast<int>(i));
      ++waiting[i];
    }
  // Kahn's algorithm; a min-heap keeps the smallest ready index first in O(n log n).
  TopoOrder result;
  std::vector<bool> placed(n, false);
  std::priority_queue<int, std::vector<int>, std::greater<int>> ready;
  for (size_t i = 0; i < n; ++i)
    if (waiting[i] == 0) ready.push(static_cast<int>(i));
  while (!ready.empty()) {
    const int next = ready.top();
    ready.pop();
    placed[static_cast<size_t>(next)] = true;
    result.order.push_back(next);
    for (int c : consumers[static_cast<size_t>(next)])
      if (--waiting[static_cast<size_t>(c)] == 0) ready.push(c);
  }
  if (result.order.size() == n) return result;

  // Every unplaced node has an unplaced producer, so walking producers from one must repeat a node; the
  // walk from that repeat on is a cycle, in consumer-to-producer order.
  int cur = 0;
  while (placed[static_cast<size_t>(cur)]) ++cur;
  std::vector<int> walk;
  std::vector<bool> on_walk(n, false);
  while (!on_walk[static_cast<size_t>(cur)]) {
    on_walk[static_cast<size_t>(cur)] = true;
    walk.push_back(cur);
    for (int p : producers[static_cast<size_t>(cur)])
      if (!placed[static_cast<size_t>(p)]) {
        cur = p;
        break;
      }
  }
  const auto from = std::find(walk.begin(), walk.end(), cur);
  result.cycle.assign(std::make_reverse_iterator(walk.end()), std::make_reverse_iterator(from));
  return result;
}

}  // namespace isoring::engine
