// Runs a sweep's points at once on the TBB scheduler, computing each distinct node once: the points'
// graphs are merged by node key (node_key.h) into one dependence graph, so every point that needs the
// same geodesics, descriptor or features shares one computation. An output is dropped as soon as no
// remaining node needs it. A failing node fails only the points that depend on it (--fail-fast stops
// the sweep instead). Each finished point is appended to results.jsonl at once, and results.csv is
// rewritten from it, so a stopped sweep keeps every finished row and --resume skips them.
#pragma once

#include "engine/disk_cache.h"
#include "engine/log.h"
#include "engine/sweep_plan.h"

#include <atomic>
#include <filesystem>
#include <string>

namespace isoring::engine {

// What report.html and settings.csv show (sweep_report.h, sweep_tables.h).
struct SweepReportChoices {
  std::string metric;                     // empty: best_error, else mean_error, else the first numeric metric
  std::string cross_rows, cross_columns;  // empty: the first two axes other than pairs
};

struct SweepOptions {
  std::filesystem::path out_dir;  // required: results.csv, results.jsonl, report.html, sweep.log, sweep.json
  int threads = 0;                // 0: all cores
  bool resume = false;            // skip the points results.jsonl in out_dir holds as ok; failed ones run again
  bool force = false;             // discard the results out_dir holds and start again
  bool fail_fast = false;         // stop at the first failing point
  bool cache = true;              // false: every point computes every node itself
  bool point_folders = false;     // exports and pictures write into points/NNNN/, one folder per point
  const DiskCache* disk = nullptr;
  bool progress = false;          // a progress line on stderr, rewritten in place (a terminal)
  double progress_every = 0;      // seconds between progress lines on stderr (no terminal); 0: none
  std::string command_line;
  std::vector<std::string> arguments;  // as given, kept in sweep.json so --resume can reuse them
  Log* log = nullptr;             // node-level lines; sweep.log gets them too
  const std::atomic<bool>* stop = nullptr;
  double memory_budget_mib = 0;   // the whole process's budget (--memory-budget); 0: none
  SweepReportChoices report;
};

struct SweepSummary {
  int points = 0;
  int ok = 0;
  int failed = 0;
  int resumed = 0;     // finished in an earlier run
  int retried = 0;     // failed in an earlier run, so run again
  int unfinished = 0;  // stopped before they finished
  int computed = 0;    // node computations
  int reused = 0;      // node instances served by another point's computation or the disk
  double seconds = 0;
  std::string first_error;
};

SweepSummary run_sweep(const SweepPlan& plan, const SweepOptions& options);

}  // namespace isoring::engine
