#include "engine/sweep_union.h"

#include "engine/node_key.h"

#include <fmt/format.h>

#include <algorithm>

namespace isoring::engine {

bool writes_files(const NodeType& type) {
  return std::any_of(type.params.begin(), type.params.end(), [](const ParamSpec& p) { return p.output_file; });
}

std::filesystem::path point_folder(int index) { return std::filesystem::path("points") / fmt::format("{:04d}", index); }

std::vector<std::string> merge_keys(const SweepPlan& plan, size_t p, const SweepOptions& options) {
  const SweepPoint& point = plan.points[p];
  std::vector<std::string> keys = node_keys(point.graph);
  if (!options.cache)
    for (auto& k : keys) k += "#" + std::to_string(p);
  // A node that writes files writes them into each point's own folder, so it is not shared.
  if (options.point_folders)
    for (size_t i = 0; i < keys.size(); ++i)
      if (writes_files(*point.graph.nodes[i].type)) keys[i] += "#" + std::to_string(p);
  return keys;
}

namespace {

// Why a node is computed rather than shared with the last node of its id, for the log.
std::string computed_reason(const GraphNode& gn, const std::vector<std::string>& input_keys, const UnionGraph& graph,
                            const std::map<std::string, std::pair<int, std::vector<std::string>>>& last_of_id,
                            const SweepOptions& options) {
  auto prev = last_of_id.find(gn.id);
  if (prev == last_of_id.end()) return "first use";
  if (!options.cache) return "cache off";
  std::string reason = key_difference(gn, *graph.nodes[prev->second.first]->node, input_keys, prev->second.second);
  if (reason.empty() && options.point_folders && writes_files(*gn.type)) reason = "the point's own files";
  return reason;
}

}  // namespace

UnionGraph merge_points(const SweepPlan& plan, const std::vector<int>& points, const SweepOptions& options) {
  UnionGraph graph;
  // Per node id, the union index and input keys of its last computation.
  std::map<std::string, std::pair<int, std::vector<std::string>>> last_of_id;
  for (const int p : points) {
    const SweepPoint& point = plan.points[p];
    const std::vector<std::string> keys = merge_keys(plan, p, options);
    std::vector<int>& own = graph.point_nodes[p];
    for (size_t i = 0; i < point.graph.nodes.size(); ++i) {
      const GraphNode& gn = point.graph.nodes[i];
      auto [it, fresh] = graph.by_key.emplace(keys[i], static_cast<int>(graph.nodes.size()));
      if (fresh) {
        std::vector<std::string> input_keys;
        auto u = std::make_unique<UnionNode>();
        u->node = &gn;
        u->key = keys[i];
        for (const auto& in : gn.inputs) {
          input_keys.push_back(keys[in.producer]);
          u->producers.push_back(own[in.producer]);
          u->producer_ports.push_back(in.producer_port_index);
        }
        u->reason = computed_reason(gn, input_keys, graph, last_of_id, options);
        last_of_id[gn.id] = {it->second, std::move(input_keys)};
        graph.nodes.push_back(std::move(u));
      } else {
        ++graph.shared;
      }
      graph.nodes[it->second]->points.push_back(p);
      own.push_back(it->second);
    }
  }
  for (auto& u : graph.nodes)
    for (int prod : u->producers) graph.nodes[prod]->consumers.fetch_add(1);
  return graph;
}

}  // namespace isoring::engine
