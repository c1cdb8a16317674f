// The run folder: the resolved graph, the command line, each node's status and timing (rewritten as
// nodes finish, so a stopped run keeps what finished), and metrics.json and report.html at the end.
#pragma once

#include "engine/folder_lock.h"
#include "engine/graph.h"

#include <chrono>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

namespace isoring::engine {

struct NodeRecord;
struct RunResult;

class RunFolder {
 public:
  // Creates and locks the folder (FolderLock: a second writer is refused); throws naming it on failure.
  RunFolder(std::filesystem::path dir, const std::string& command_line);
  // graph.yaml, command.txt and provenance.json (provenance.h); `threads` as given to the run.
  void start(const Graph& graph, const std::string& command_line, int threads = 0);
  // nodes.json. Each write costs time in proportion to the graph, so a write is skipped when the last
  // one ended less than 9 times its own duration ago: at most a tenth of the run goes to them, and a
  // graph of n nodes costs O(n) writes' worth in all, not O(n^2) (4,000 nodes once took 119 s). A
  // small graph's writes take microseconds, so in practice every node is still recorded as it ends.
  void update(const std::vector<NodeRecord>& nodes);
  void finish(const RunResult& result);  // nodes.json, metrics.json and report.html
  const std::filesystem::path& dir() const { return dir_; }

 private:
  std::filesystem::path dir_;
  std::unique_ptr<FolderLock> lock_;
  std::chrono::steady_clock::time_point next_update_{};
  std::string graph_name_, description_, command_line_;
};

// The files a run folder holds besides the nodes' own: no export may be given one of these names.
const std::vector<std::string>& run_folder_files();

// Why `name` cannot be a node's file in the run folder ("" when it can): absolute, "..", hidden
// ('.' first in a part: the temporary files and the lock), empty parts, or one of run_folder_files().
std::string output_file_problem(const std::string& name);

// runs/GRAPH-YYYYmmdd-HHMMSS, made unique with a suffix when it exists already.
std::filesystem::path default_run_dir(const std::string& graph_name);

}  // namespace isoring::engine
