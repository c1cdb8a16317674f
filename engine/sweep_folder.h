// The folder of one sweep, and its only writer: made, locked and pinned before any point runs (a
// resume checks the pins and keeps the ok rows), then each finished point's row appended to
// results.jsonl (flushed at once) with results.csv rewritten at most once a second, and at the end
// results.csv, report.html and settings.csv over every row. A one-process sweep and rank 0 of an MPI
// sweep both write through it, so the two give the same folder.
#pragma once

#include "engine/folder_lock.h"
#include "engine/sweep.h"

#include <nlohmann/json.hpp>

#include <chrono>
#include <fstream>
#include <memory>
#include <mutex>
#include <set>
#include <string>
#include <vector>

namespace isoring::engine {

class SweepFolder {
 public:
  // Throws std::runtime_error naming the folder when it holds another sweep's results, is in use, or a
  // resume would mix rows of two graphs or inputs. `summary` gets the resumed and retried counts.
  SweepFolder(const SweepPlan& plan, const SweepOptions& options, SweepSummary& summary);

  bool finished_before(const std::string& id) const { return finished_.count(id) > 0; }
  // The points still to run, in point order.
  std::vector<int> todo() const;

  // Appends a finished point's row and counts it into the summary; safe from any thread.
  void add_row(nlohmann::json row);
  // "212/729 points done (3 failed), 4.1 points/s, about 2 min left" over the points of this run.
  std::string progress() const;
  // Writes results.csv, report.html and settings.csv over every row, rows in point order.
  void finish();

 private:
  const SweepPlan& plan_;
  const SweepOptions& options_;
  SweepSummary& summary_;
  std::string progress_locked() const;

  std::chrono::steady_clock::time_point start_;
  int to_run_ = 0;
  std::unique_ptr<FolderLock> lock_;
  std::set<std::string> finished_;
  mutable std::mutex mutex_;  // guards rows_, the summary's counts and the files
  std::vector<nlohmann::json> rows_;
  std::ofstream jsonl_;
  std::chrono::steady_clock::time_point last_csv_;
};

}  // namespace isoring::engine
