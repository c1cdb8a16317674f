// Running one node: its type's run function on given inputs, with the checks every caller needs (a
// stop request, every output produced), and through the disk cache. The single-graph executor and the
// sweep runner both use it.
#pragma once

#include "engine/context.h"

#include <nlohmann/json.hpp>

#include <atomic>
#include <filesystem>
#include <string>
#include <vector>

namespace isoring::engine {

struct NodeOutcome {
  bool ok = false;
  bool stopped = false;  // failed because a stop was requested, not because of the node
  std::string error;
  double seconds = 0.0;
  std::vector<Value> outputs;
  nlohmann::json metrics = nlohmann::json::object();
  std::vector<std::string> files;
  std::string reused;  // "" when computed; "disk" or "memory" when it came from a cache
};

// Never throws: a node's exception becomes outcome.error.
// `memory_budget_mib`: the run's --memory-budget (0: none), which NodeContext::check_memory applies.
NodeOutcome run_node(const GraphNode& node, std::vector<Value> inputs, Log& log, const std::filesystem::path& run_dir,
                     const std::atomic<bool>* stop, double memory_budget_mib = 0);

class DiskCache;  // engine/disk_cache.h

// Runs `node`, or reads it from `disk` (may be null) when its type persists and the key is there;
// saves what it computed. outcome.reused says "disk" when it was read. While it computes an entry the
// cache keeps, it holds the key's lock (engine/key_lock.h), so processes sharing the cache compute it once.
NodeOutcome run_node_cached(const GraphNode& node, const std::string& key, std::vector<Value> inputs, Log& log,
                            const std::filesystem::path& run_dir, const std::atomic<bool>* stop, const DiskCache* disk,
                            double memory_budget_mib = 0);

}  // namespace isoring::engine
