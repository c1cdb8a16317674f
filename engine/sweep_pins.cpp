#include "engine/sweep_pins.h"

#include "engine/file_hash.h"
#include "engine/input_files.h"
#include "engine/sha256.h"

#include <fmt/format.h>

#include <stdexcept>

namespace isoring::engine {

nlohmann::json sweep_pins(const SweepPlan& plan) {
  std::vector<const Graph*> graphs;
  for (const auto& p : plan.points) graphs.push_back(&p.graph);
  nlohmann::json inputs = nlohmann::json::array();
  for (const auto& f : input_files(graphs))
    inputs.push_back({{"path", f.path}, {"absolute", f.absolute}, {"sha256", f.sha256}, {"used_by", f.used_by}});
  return {{"graph_sha256", sha256_hex(plan.text)}, {"inputs", inputs}};
}

void check_pins(const nlohmann::json& recorded, const nlohmann::json& now, const SweepPlan& plan,
                const std::vector<const SweepPoint*>& kept, const std::filesystem::path& dir) {
  const std::string how =
      "resuming would mix rows computed from both in one table. Restore it, or start the sweep "
      "again with --force";
  if (recorded.contains("graph_sha256") && recorded["graph_sha256"] != now["graph_sha256"])
    throw std::runtime_error(
        fmt::format("the graph file {} changed since the sweep in {} started (the version it ran is {}); {}", plan.file,
                    dir.string(), (dir / "graph.yaml").string(), how));
  if (!recorded.contains("inputs") || !recorded["inputs"].is_array()) return;
  std::vector<const Graph*> graphs;
  for (const auto* p : kept) graphs.push_back(&p->graph);
  const std::set<std::string> read_by_kept = input_names(graphs);
  for (const auto& f : recorded["inputs"]) {
    if (!f.is_object() || !f.contains("path") || !f["path"].is_string() || !f.contains("sha256") ||
        !f["sha256"].is_string())
      continue;  // a hand-edited record: nothing to compare
    const std::string path = f.value("path", ""), before = f.value("sha256", "");
    if (path.empty() || !read_by_kept.count(path)) continue;
    const std::string digest = file_content_hash(path);
    if (digest == before) continue;
    throw std::runtime_error(fmt::format(
        "the input file {} ({}) {} since the sweep in {} started; {}", path, f.value("used_by", "an input"),
        digest.empty() ? "is gone or unreadable"
                       : fmt::format("changed (sha256 {} then, {} now)", before.substr(0, 12), digest.substr(0, 12)),
        dir.string(), how));
  }
}

}  // namespace isoring::engine
