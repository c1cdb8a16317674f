#include "engine/sweep_batches.h"

#include "engine/node_key.h"

#include <algorithm>
#include <map>
#include <numeric>

namespace isoring::engine {

namespace {
// Union-find over the points of `todo`, by position.
struct Groups {
  std::vector<int> parent;
  explicit Groups(size_t n) : parent(n) { std::iota(parent.begin(), parent.end(), 0); }
  int find(int i) { return parent[i] == i ? i : parent[i] = find(parent[i]); }
  void join(int a, int b) {
    a = find(a), b = find(b);
    if (a != b) parent[std::max(a, b)] = std::min(a, b);  // the root is the group's first point
  }
};
}  // namespace

std::vector<SweepBatch> plan_batches(const SweepPlan& plan, const std::vector<int>& todo, const SweepOptions& options,
                                     int ranks) {
  Groups groups(todo.size());
  if (options.cache) {  // without the cache nothing is shared, so every point is its own group
    std::map<std::string, int> first_with_key;
    for (size_t i = 0; i < todo.size(); ++i) {
      const Graph& graph = plan.points[todo[i]].graph;
      const std::vector<std::string> keys = node_keys(graph);
      for (size_t n = 0; n < graph.nodes.size(); ++n)
        if (graph.nodes[n].type->persistence) {
          auto [it, fresh] = first_with_key.emplace(keys[n], static_cast<int>(i));
          if (!fresh) groups.join(it->second, static_cast<int>(i));
        }
    }
  }
  std::map<int, std::vector<int>> members;  // by root, so groups come in the order of their first point
  for (size_t i = 0; i < todo.size(); ++i) members[groups.find(static_cast<int>(i))].push_back(todo[i]);

  const size_t wanted = std::max<size_t>(1, 4 * static_cast<size_t>(std::max(ranks, 1)));
  const size_t most = std::max<size_t>(1, (todo.size() + wanted - 1) / wanted);
  std::vector<SweepBatch> batches;
  int group = 0;
  for (const auto& [root, points] : members) {
    // Cut into equal batches of at most `most` points.
    const size_t count = (points.size() + most - 1) / most;
    for (size_t b = 0; b < count; ++b) {
      const size_t from = b * points.size() / count, to = (b + 1) * points.size() / count;
      batches.push_back({group, std::vector<int>(points.begin() + from, points.begin() + to)});
    }
    ++group;
  }
  return batches;
}

BatchDispatcher::BatchDispatcher(std::vector<SweepBatch> batches, int ranks) : last_group_(std::max(ranks, 1), -1) {
  for (auto& b : batches) {
    if (b.group >= static_cast<int>(queues_.size())) queues_.resize(b.group + 1);
    queues_[b.group].push_back(std::move(b));
  }
  working_.assign(queues_.size(), 0);
}

std::optional<SweepBatch> BatchDispatcher::next(int rank) {
  std::lock_guard lock(mutex_);
  int group = last_group_.at(rank);
  if (group < 0 || queues_[group].empty()) {
    group = -1;
    for (size_t g = 0; g < queues_.size() && group < 0; ++g)
      if (!queues_[g].empty() && working_[g] == 0) group = static_cast<int>(g);
    for (size_t g = 0; g < queues_.size(); ++g)
      if (!queues_[g].empty() && (group < 0 || (working_[group] > 0 && queues_[g].size() > queues_[group].size())))
        group = static_cast<int>(g);
  }
  if (group < 0) return std::nullopt;
  SweepBatch batch = std::move(queues_[group].front());
  queues_[group].pop_front();
  if (last_group_[rank] != group) {
    if (last_group_[rank] >= 0) --working_[last_group_[rank]];
    ++working_[group];
    last_group_[rank] = group;
  }
  return batch;
}

void BatchDispatcher::give_back(SweepBatch batch) {
  std::lock_guard lock(mutex_);
  const int group = batch.group;
  queues_.at(group).push_front(std::move(batch));
}

int BatchDispatcher::left() const {
  std::lock_guard lock(mutex_);
  int n = 0;
  for (const auto& q : queues_) n += static_cast<int>(q.size());
  return n;
}

}  // namespace isoring::engine
