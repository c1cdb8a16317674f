#include "engine/disk_cache.h"

#include "engine/json_dump.h"

#include "engine/atomic_file.h"

#include <fmt/format.h>

#include <chrono>
#include <fstream>
#include <sstream>

namespace isoring::engine {

namespace {
// The first line of an entry; a different format, type, version or key is a miss.
std::string header(const GraphNode& node, const std::string& key) {
  return fmt::format("isoring-cache 1 {} {} {}", node.type->name, node.type->version, key);
}
}  // namespace

DiskCache::DiskCache(std::filesystem::path dir) : dir_(std::move(dir)) {
  create_folder(dir_, "cache folder");
}

std::optional<NodeOutcome> DiskCache::load(const GraphNode& node, const std::string& key,
                                           const std::vector<Value>& inputs, Log& log) const {
  if (!node.type->persistence) return std::nullopt;
  const auto path = path_of(key);
  std::ifstream in(path, std::ios::binary);
  if (!in) return std::nullopt;
  const auto start = std::chrono::steady_clock::now();
  try {
    std::string first, metrics;
    std::getline(in, first);
    if (first != header(node, key)) throw std::runtime_error("written for another node or version");
    std::getline(in, metrics);
    NodeOutcome outcome;
    outcome.metrics = nlohmann::json::parse(metrics);
    outcome.outputs = node.type->persistence->load(in, inputs, node.params);
    if (outcome.outputs.size() != node.type->outputs.size()) throw std::runtime_error("wrong number of outputs");
    outcome.ok = true;
    outcome.reused = "disk";
    outcome.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    return outcome;
  } catch (const std::exception& e) {
    log.line(fmt::format("[{}] warning: ignoring cache entry {}: {}", node.id, path.string(), e.what()));
    return std::nullopt;
  }
}

void DiskCache::save(const GraphNode& node, const std::string& key, const NodeOutcome& outcome, Log& log) const {
  if (!node.type->persistence || !outcome.ok) return;
  try {
    AtomicFile file(path_of(key));
    file.stream() << header(node, key) << "\n" << dump_json(outcome.metrics) << "\n";
    node.type->persistence->save(outcome.outputs, file.stream());
    file.commit();
  } catch (const std::exception& e) {
    log.line(fmt::format("[{}] warning: cannot keep it in the cache: {}", node.id, e.what()));
  }
}

NodeOutcome run_node_cached(const GraphNode& node, const std::string& key, std::vector<Value> inputs, Log& log,
                            const std::filesystem::path& run_dir, const std::atomic<bool>* stop,
                            const DiskCache* disk) {
  if (disk)
    if (auto cached = disk->load(node, key, inputs, log)) return std::move(*cached);
  NodeOutcome outcome = run_node(node, std::move(inputs), log, run_dir, stop);
  if (disk) disk->save(node, key, outcome, log);
  return outcome;
}

}  // namespace isoring::engine
