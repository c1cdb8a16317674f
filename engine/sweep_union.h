// The merge of a sweep's points: every point's graph keyed node by node (node_key.h) and the nodes
// with one key made one `UnionNode`, so two points that need the same geodesics or descriptor point at
// one computation. The result is one dependence graph over the distinct computations, run by
// run_points (sweep.h).
#pragma once

#include "engine/node_state.h"
#include "engine/sweep.h"

#include <nlohmann/json.hpp>

#include <atomic>
#include <filesystem>
#include <map>
#include <memory>
#include <string>
#include <vector>

namespace isoring::engine {

// One distinct computation: the node instances of every point that share a key.
struct UnionNode {
  const GraphNode* node = nullptr;  // the first point's instance
  std::string key;
  std::vector<int> producers;       // per input, the union index of its producer
  std::vector<int> producer_ports;  // per input, the producer's output port
  std::atomic<int> consumers{0};    // input edges that still have to read this node's outputs
  std::vector<int> points;          // the points that include it
  std::string reason;               // why it is computed rather than shared
  NodeState state = NodeState::pending;
  std::string error;  // "node 'id' (type): message", also for skipped nodes (their cause)
  double seconds = 0;
  std::string reused;  // "disk" when read from the disk cache, "batch" when kept from the last
  nlohmann::json metrics = nlohmann::json::object();
  std::vector<Value> outputs;
};

struct UnionGraph {
  std::vector<std::unique_ptr<UnionNode>> nodes;  // producers first
  std::map<std::string, int> by_key;
  std::map<int, std::vector<int>> point_nodes;  // per point, its union nodes in its graph's node order
  int shared = 0;                               // node instances served by a node made for another point
};

// Merges the points `points` (indices into plan.points) by the keys of merge_keys.
UnionGraph merge_points(const SweepPlan& plan, const std::vector<int>& points, const SweepOptions& options);

// The keys point `p`'s nodes are merged by: their node keys, made the point's own where a node must
// not be shared (no cache, or a node writing into the point's folder).
std::vector<std::string> merge_keys(const SweepPlan& plan, size_t p, const SweepOptions& options);

// Nodes with an output-file param (exports, pictures) write files; nothing else does.
bool writes_files(const NodeType& type);

// Where --point-folders puts a point's files, relative to the sweep folder.
std::filesystem::path point_folder(int index);

}  // namespace isoring::engine
