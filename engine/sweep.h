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

#include <nlohmann/json.hpp>

#include <atomic>
#include <filesystem>
#include <functional>
#include <map>
#include <mutex>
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
  bool progress = false;      // a progress line on stderr, rewritten in place (a terminal)
  double progress_every = 0;  // seconds between progress lines on stderr (no terminal); 0: none
  std::string command_line;
  std::vector<std::string> arguments;  // as given, kept in sweep.json so --resume can reuse them
  Log* log = nullptr;                  // node-level lines; sweep.log gets them too
  const std::atomic<bool>* stop = nullptr;
  double memory_budget_mib = 0;  // the whole process's budget (--memory-budget); 0: none
  SweepReportChoices report;
};

// One rank's share of an MPI sweep, for the report.
struct RankShare {
  int rank = 0;
  std::string host;
  int points = 0;      // rows it finished
  int batches = 0;     // batches of points it was handed
  double seconds = 0;  // wall time spent running its batches
  int computed = 0;    // node computations
  int reused = 0;      // node instances served by a shared computation, the disk or an earlier batch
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
  std::vector<RankShare> ranks;      // an MPI sweep's ranks; empty for one process
  int one_process_computations = 0;  // an MPI sweep: what one process would compute for the same points
};

SweepSummary run_sweep(const SweepPlan& plan, const SweepOptions& options);

// Outputs a process keeps from one batch of points to the next: those of nodes that several points of a
// batch shared, or of a type that persists (geodesics, bases). A rank of an MPI sweep, handed the batches
// of one group in turn, then computes a shared node once rather than once per batch. At the start of
// each batch the outputs it does not need are dropped, so at most one batch's shared nodes are held.
struct KeptOutputs {
  std::mutex mutex;
  std::map<std::string, NodeOutcome> by_key;
};

struct BatchStats {
  int computed = 0;  // node computations
  int reused = 0;    // node instances served by another point's computation, the disk or `kept`
};

// Runs the points `points` (indices into plan.points) of a sweep: their graphs merged by node key into
// one dependence graph, run on oneTBB (options.threads). `on_row` is called, from a worker thread, with
// each finished point's row (what results.jsonl holds); points cut short by `halt` get none. With
// options.fail_fast a failed row raises `halt`. Node lines go to `log`.
BatchStats run_points(const SweepPlan& plan, const std::vector<int>& points, const SweepOptions& options, Log& log,
                      std::atomic<bool>& halt, const std::function<void(nlohmann::json)>& on_row,
                      KeptOutputs* kept = nullptr);

// The node computations a one-process sweep of `points` would make (the distinct node keys): what an
// MPI sweep's split is measured against.
int distinct_computations(const SweepPlan& plan, const std::vector<int>& points, const SweepOptions& options);

}  // namespace isoring::engine
