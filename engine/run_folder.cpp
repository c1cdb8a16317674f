#include "engine/run_folder.h"

#include "engine/json_dump.h"

#include "engine/atomic_file.h"
#include "engine/executor.h"
#include "engine/provenance.h"
#include "engine/folder_reports.h"

#include <ctime>
#include <stdexcept>

namespace isoring::engine {

namespace {
nlohmann::json nodes_json(const std::vector<NodeRecord>& nodes) {
  nlohmann::json out = nlohmann::json::array();
  for (const auto& r : nodes) {
    nlohmann::json j{{"id", r.id}, {"type", r.type}, {"status", to_string(r.status)}, {"seconds", r.seconds}};
    if (r.status == NodeState::ok || r.status == NodeState::failed) j["started"] = r.started;
    if (!r.reused.empty()) j["reused"] = r.reused;
    if (!r.error.empty()) j["error"] = r.error;
    if (!r.files.empty()) j["files"] = r.files;
    out.push_back(std::move(j));
  }
  return out;
}
}  // namespace

RunFolder::RunFolder(std::filesystem::path dir, const std::string& command_line) : dir_(std::move(dir)) {
  create_folder(dir_, "run folder");
  lock_ = std::make_unique<FolderLock>(dir_, command_line);
}

void RunFolder::start(const Graph& graph, const std::string& command_line, int threads) {
  // A folder reused for a new run must not show the previous run's results as this one's.
  std::error_code ec;
  std::filesystem::remove(dir_ / "metrics.json", ec);
  std::filesystem::remove(dir_ / "report.html", ec);
  graph_name_ = graph.name;
  description_ = graph.description;
  command_line_ = command_line;
  write_file_atomically(dir_ / "graph.yaml", graph.resolved_yaml());
  write_file_atomically(dir_ / "command.txt", command_line + "\n");
  write_file_atomically(dir_ / "provenance.json",
                        dump_json(provenance({&graph}, graph.file, command_line, threads), 2) + "\n");
}

void RunFolder::update(const std::vector<NodeRecord>& nodes) {
  const auto start = std::chrono::steady_clock::now();
  if (start < next_update_) return;
  write_file_atomically(dir_ / "nodes.json", dump_json(nodes_json(nodes), 2) + "\n");
  const auto end = std::chrono::steady_clock::now();
  next_update_ = end + 9 * (end - start);
}

void RunFolder::finish(const RunResult& result) {
  next_update_ = {};  // the final statuses are always written
  update(result.nodes);
  nlohmann::json metrics = result.metrics;
  metrics["ok"] = result.ok;
  if (!result.ok) metrics["error"] = result.error;
  nlohmann::json timings = nlohmann::json::object();
  for (const auto& r : result.nodes) timings[r.id] = r.seconds;
  metrics["timings"] = timings;
  metrics["total_seconds"] = result.seconds;
  write_file_atomically(dir_ / "metrics.json", dump_json(metrics, 2) + "\n");
  if (const auto& write_report = folder_reports().run)
    write_report(RunReport{graph_name_, description_, command_line_, dir_, &result});
}

const std::vector<std::string>& run_folder_files() {
  static const std::vector<std::string> names = {"graph.yaml",  "command.txt", "nodes.json",      "metrics.json",
                                                 "report.html", "run.log",     "provenance.json", ".lock"};
  return names;
}

std::string output_file_problem(const std::string& name) {
  if (name.empty()) return "an empty file name";
  if (name.front() == '/') return "must be a plain name inside the run folder, not an absolute path";
  for (size_t start = 0;;) {
    const size_t slash = name.find('/', start);
    const std::string part = name.substr(start, slash == std::string::npos ? std::string::npos : slash - start);
    if (part.empty()) return "has an empty part (\"//\" or a trailing \"/\")";
    if (part == "..") return "must be a plain name inside the run folder (no \"..\")";
    if (part.front() == '.') return "a part starting with '.' is kept for the run folder's temporary files and lock";
    if (slash == std::string::npos) break;
    start = slash + 1;
  }
  for (const auto& own : run_folder_files())
    if (name == own) return "is one of the run folder's own files (" + own + "); give the export another name";
  return "";
}

std::filesystem::path default_run_dir(const std::string& graph_name) {
  std::time_t now = std::time(nullptr);
  std::tm tm{};
  localtime_r(&now, &tm);
  char stamp[32];
  std::strftime(stamp, sizeof stamp, "%Y%m%d-%H%M%S", &tm);
  std::filesystem::path base = std::filesystem::path("runs") / (graph_name + "-" + stamp);
  std::filesystem::path dir = base;
  for (int k = 2; std::filesystem::exists(dir); ++k) dir = base.string() + "-" + std::to_string(k);
  return dir;
}

}  // namespace isoring::engine
