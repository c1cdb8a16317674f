#include "engine/sweep.h"

#include "engine/json_dump.h"

#include "engine/atomic_file.h"
#include "engine/dag_run.h"
#include "engine/executor.h"
#include "engine/node_run.h"
#include "engine/sweep_folder.h"
#include "engine/sweep_union.h"

#include <fmt/format.h>

#include <chrono>
#include <fstream>
#include <iostream>
#include <map>
#include <memory>
#include <mutex>
#include <set>
#include <thread>

namespace isoring::engine {

namespace {

using Clock = std::chrono::steady_clock;

// One batch's union graph on the flow graph: each node run once its producers are done (or skipped,
// or cancelled, after them), its outputs freed after their last reader, and each point's row handed on
// as its last node finishes.
class BatchRun {
 public:
  BatchRun(const SweepPlan& plan, const SweepOptions& options, Log& log, std::atomic<bool>& halt,
           const std::function<void(nlohmann::json)>& on_row, KeptOutputs* kept, UnionGraph& graph)
      : plan_(plan), options_(options), log_(log), halt_(halt), on_row_(on_row), kept_(kept), graph_(graph) {
    for (const auto& [p, own] : graph_.point_nodes) remaining_[p] = static_cast<int>(own.size());
  }

  void run() {
    std::vector<std::vector<int>> producers;
    for (const auto& u : graph_.nodes) producers.push_back(u->producers);
    // Ready nodes of earlier points go first, so points finish in point order, a few at a time, and a
    // stop keeps a prefix of the points (oneTBB's own order finished one thread's points last first).
    std::vector<unsigned> priorities;
    for (const auto& u : graph_.nodes)
      priorities.push_back(static_cast<unsigned>(plan_.points.size() - u->points.front()));
    with_threads(options_.threads, [&] {
      run_dag(
          producers, [this](size_t i) { run_node(static_cast<int>(i)); }, priorities);
    });
  }

 private:
  void run_node(int index) {
    UnionNode& u = *graph_.nodes[index];
    const UnionNode* cause = nullptr;
    for (int prod : u.producers) {
      const UnionNode& p = *graph_.nodes[prod];
      if (p.state != NodeState::ok && (!cause || p.state == NodeState::cancelled)) cause = &p;
    }
    if (halt_.load() || (cause && cause->state == NodeState::cancelled)) {
      u.state = NodeState::cancelled;
    } else if (cause) {
      u.state = NodeState::skipped;
      u.error = cause->error;
    } else {
      compute(u);
    }
    // Outputs nobody else will read are dropped now, so memory follows the points still running.
    for (int prod : u.producers)
      if (graph_.nodes[prod]->consumers.fetch_sub(1) == 1) graph_.nodes[prod]->outputs.clear();
    if (u.consumers.load() == 0) u.outputs.clear();
    for (int p : u.points)
      if (remaining_.at(p).fetch_sub(1) == 1) finish_point(p);
  }

  // Runs a node whose producers all succeeded: kept from the previous batch, read from the disk cache,
  // or computed.
  void compute(UnionNode& u) {
    std::vector<Value> inputs;
    for (size_t k = 0; k < u.producers.size(); ++k)
      inputs.push_back(graph_.nodes[u.producers[k]]->outputs[u.producer_ports[k]]);
    // The node's lines name the point it serves, the first of them when points share it.
    const std::string tag = u.points.size() == 1
                                ? fmt::format("[point {}] ", u.points[0])
                                : fmt::format("[point {} and {} more] ", u.points[0], u.points.size() - 1);
    Log tagged(log_, tag);
    std::filesystem::path run_dir;
    if (options_.point_folders && writes_files(*u.node->type)) {
      run_dir = options_.out_dir / point_folder(u.points.front());
      create_folder(run_dir, "point folder");
    }
    std::optional<NodeOutcome> earlier;
    if (kept_) {
      std::lock_guard lock(kept_->mutex);
      if (auto it = kept_->by_key.find(u.key); it != kept_->by_key.end()) earlier = it->second;
    }
    NodeOutcome outcome;
    if (earlier) {
      outcome = std::move(*earlier);
      outcome.reused = "batch";
    } else {
      outcome = run_node_cached(*u.node, u.key, std::move(inputs), tagged, run_dir, &halt_, options_.disk,
                                options_.memory_budget_mib);
      if (kept_ && outcome.ok && (u.points.size() > 1 || u.node->type->persistence)) {
        std::lock_guard lock(kept_->mutex);
        kept_->by_key[u.key] = outcome;
      }
    }
    u.seconds = outcome.seconds;
    u.reused = outcome.reused;
    if (outcome.ok) {
      u.state = NodeState::ok;
      u.metrics = std::move(outcome.metrics);
      u.outputs = std::move(outcome.outputs);
      if (u.reused.empty())
        tagged.info("[{}] {} computed in {:.3f} s ({})", u.node->id, u.node->type->name, u.seconds, u.reason);
      else if (u.reused == "batch")
        tagged.info("[{}] {} kept from this process's previous batch", u.node->id, u.node->type->name);
      else
        tagged.info("[{}] {} read from the {} cache in {:.3f} s", u.node->id, u.node->type->name, u.reused, u.seconds);
    } else if (outcome.stopped) {
      u.state = NodeState::cancelled;
    } else {
      u.state = NodeState::failed;
      u.error = "node '" + u.node->id + "' (" + u.node->type->name + "): " + outcome.error;
    }
  }

  // Point p's row, once each of its nodes has ended; none when one was cancelled, so --resume runs it again.
  void finish_point(int p) {
    const SweepPoint& point = plan_.points[p];
    std::vector<NodeRecord> records;
    std::string status = "ok", error;
    double seconds = 0;
    nlohmann::json node_seconds = nlohmann::json::object();
    const std::vector<int>& own = graph_.point_nodes.at(p);
    for (size_t i = 0; i < own.size(); ++i) {
      const UnionNode& u = *graph_.nodes[own[i]];
      if (u.state == NodeState::cancelled) return;
      if (u.state != NodeState::ok && status == "ok") status = "failed", error = u.error;
      NodeRecord r;
      r.id = point.graph.nodes[i].id;
      r.type = u.node->type->name;
      r.metrics = u.metrics;
      node_seconds[r.id] = u.seconds;
      records.push_back(std::move(r));
      seconds += u.seconds;
    }
    nlohmann::json row{{"point", point.index},
                       {"id", point.id},
                       {"values", nlohmann::json::object()},
                       {"overrides", point.overrides},
                       {"status", status},
                       {"error", error},
                       {"seconds", seconds},
                       {"node_seconds", node_seconds},
                       {"metrics", status == "ok" ? merge_metrics(records) : nlohmann::json::object()}};
    for (const auto& [name, label] : point.values) row["values"][name] = label;
    if (options_.point_folders) row["folder"] = point_folder(point.index).string();
    on_row_(std::move(row));
    if (status != "ok" && options_.fail_fast) halt_.store(true);
  }

  const SweepPlan& plan_;
  const SweepOptions& options_;
  Log& log_;
  std::atomic<bool>& halt_;
  const std::function<void(nlohmann::json)>& on_row_;
  KeptOutputs* kept_;
  UnionGraph& graph_;
  std::map<int, std::atomic<int>> remaining_;  // per point, its nodes not yet ended
};

// How many computations and reuses a batch made, and per node id how often it was computed for how
// many points, for the log.
BatchStats summarize(const SweepPlan& plan, const UnionGraph& graph, Log& log) {
  BatchStats stats;
  stats.reused = graph.shared;
  std::map<std::string, std::pair<int, int>> per_id;
  for (const auto& [p, own] : graph.point_nodes)
    for (size_t i = 0; i < own.size(); ++i) ++per_id[plan.points[p].graph.nodes[i].id].second;
  for (const auto& u : graph.nodes) {
    if (u->state != NodeState::ok) continue;
    if (!u->reused.empty()) {
      ++stats.reused;
      continue;
    }
    ++stats.computed;
    ++per_id[u->node->id].first;
  }
  for (const auto& [id, counts] : per_id)
    log.info("sweep: {} computed {} time{} for {} point{}", id, counts.first, counts.first == 1 ? "" : "s",
             counts.second, counts.second == 1 ? "" : "s");
  return stats;
}

// Raises `halt` on a stop request from outside and, without a terminal (nohup, a job scheduler, CI),
// writes a progress line at a steady interval, from its own thread until it is destroyed.
class SweepWatcher {
 public:
  SweepWatcher(const SweepOptions& options, const SweepFolder& folder, std::atomic<bool>& halt)
      : thread_([this, &options, &folder, &halt] {
          const auto every =
              std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(options.progress_every));
          auto next_line = Clock::now() + every;
          while (!done_.load()) {
            if (options.stop && options.stop->load()) halt.store(true);
            if (options.progress_every > 0 && Clock::now() >= next_line) {
              std::cerr << "isoring: sweep: " + folder.progress() + "\n" << std::flush;
              next_line += every;
            }
            std::this_thread::sleep_for(std::chrono::milliseconds(20));
          }
        }) {}
  ~SweepWatcher() {
    done_.store(true);
    thread_.join();
  }
  SweepWatcher(const SweepWatcher&) = delete;
  SweepWatcher& operator=(const SweepWatcher&) = delete;

 private:
  std::atomic<bool> done_{false};
  std::thread thread_;
};

}  // namespace

BatchStats run_points(const SweepPlan& plan, const std::vector<int>& points, const SweepOptions& options, Log& log,
                      std::atomic<bool>& halt, const std::function<void(nlohmann::json)>& on_row, KeptOutputs* kept) {
  UnionGraph graph = merge_points(plan, points, options);
  if (kept) {  // what the previous batch left that this one does not need goes now
    std::lock_guard lock(kept->mutex);
    std::erase_if(kept->by_key, [&](const auto& entry) { return !graph.by_key.count(entry.first); });
  }
  log.info("sweep: {} points, {} node instances share {} computations", points.size(),
           graph.shared + static_cast<int>(graph.nodes.size()), graph.nodes.size());
  BatchRun(plan, options, log, halt, on_row, kept, graph).run();
  return summarize(plan, graph, log);
}

int distinct_computations(const SweepPlan& plan, const std::vector<int>& points, const SweepOptions& options) {
  std::set<std::string> keys;
  for (const int p : points)
    for (auto& k : merge_keys(plan, p, options)) keys.insert(std::move(k));
  return static_cast<int>(keys.size());
}

SweepSummary run_sweep(const SweepPlan& plan, const SweepOptions& options) {
  Log quiet(false);
  Log& log = options.log ? *options.log : quiet;
  const auto t0 = Clock::now();
  SweepSummary summary;
  summary.points = static_cast<int>(plan.points.size());
  SweepFolder folder(plan, options, summary);
  const std::vector<int> todo = folder.todo();
  log.info("sweep: {} points ({} finished before, {} failed before and run again)", plan.points.size(), summary.resumed,
           summary.retried);

  // Nodes poll one flag; it is raised by a stop request from outside or by --fail-fast.
  std::atomic<bool> halt{false};
  BatchStats stats;
  {
    SweepWatcher watcher(options, folder, halt);
    stats =
        run_points(plan, todo, options, log, halt, [&folder](nlohmann::json row) { folder.add_row(std::move(row)); });
  }
  if (options.progress && !todo.empty()) std::cerr << "\n";
  if (options.progress_every > 0) std::cerr << "isoring: sweep: " + folder.progress() + "\n";

  summary.computed = stats.computed;
  summary.reused = stats.reused;
  summary.unfinished = summary.points - summary.resumed - summary.ok - summary.failed;
  summary.seconds = std::chrono::duration<double>(Clock::now() - t0).count();
  folder.finish();
  return summary;
}

}  // namespace isoring::engine
