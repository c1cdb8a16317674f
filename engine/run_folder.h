// The run folder: the resolved graph, the command line, each node's status and timing (rewritten as
// nodes finish, so a stopped run keeps what finished), and metrics.json and report.html at the end.
#pragma once

#include "engine/graph.h"

#include <filesystem>
#include <string>
#include <vector>

namespace isoring::engine {

struct NodeRecord;
struct RunResult;

class RunFolder {
 public:
  explicit RunFolder(std::filesystem::path dir);  // creates the folder; throws naming it on failure
  void start(const Graph& graph, const std::string& command_line);
  void update(const std::vector<NodeRecord>& nodes);  // nodes.json
  void finish(const RunResult& result);               // nodes.json, metrics.json and report.html
  const std::filesystem::path& dir() const { return dir_; }

 private:
  std::filesystem::path dir_;
  std::string graph_name_, description_, command_line_;
};

// runs/GRAPH-YYYYmmdd-HHMMSS, made unique with a suffix when it exists already.
std::filesystem::path default_run_dir(const std::string& graph_name);

}  // namespace isoring::engine
