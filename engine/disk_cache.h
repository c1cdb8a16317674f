// The on-disk cache: outputs of node types that declare Persistence (every node that computes
// something, save loading a file and writing one), one file per key in a folder, written atomically, so a later run or
// sweep with the same key reads them instead of recomputing. An unreadable or stale entry is a miss with a warning,
// never an error. The folder can be bounded: past the bound, the least recently used entries are removed.
#pragma once

#include "engine/log.h"
#include "engine/node_run.h"

#include <filesystem>
#include <optional>
#include <string>

namespace isoring::engine {

class DiskCache {
 public:
  // Creates the folder; throws naming it on failure. `max_bytes` 0: no bound. `keep_all`: also the node
  // types whose Persistence is not by_default.
  explicit DiskCache(std::filesystem::path dir, std::uintmax_t max_bytes = 0, bool keep_all = false);
  const std::filesystem::path& dir() const { return dir_; }
  // Whether this cache reads and writes the outputs of `node`.
  bool keeps(const GraphNode& node) const;

  struct Usage {
    int entries = 0;
    std::uintmax_t bytes = 0;
  };
  Usage usage() const;
  // Removes the least recently used entries (read or written) until the rest fit in `max_bytes`; only
  // the cache's own entry files are touched. Returns how many were removed.
  int prune(std::uintmax_t max_bytes) const;
  int clear() const { return prune(0); }

  // The cached outcome of `node` under `key`, or nothing.
  std::optional<NodeOutcome> load(const GraphNode& node, const std::string& key, const std::vector<Value>& inputs,
                                  Log& log) const;
  // Keeps a successful outcome; a failure to write is a warning.
  void save(const GraphNode& node, const std::string& key, const NodeOutcome& outcome, Log& log) const;

 private:
  std::filesystem::path path_of(const std::string& key) const { return dir_ / (key + ".bin"); }
  std::filesystem::path dir_;
  std::uintmax_t max_bytes_;
  bool keep_all_;
};

}  // namespace isoring::engine
