#include "engine/sweep.h"

#include "engine/json_dump.h"

#include "engine/atomic_file.h"
#include "engine/dag_run.h"
#include "engine/executor.h"
#include "engine/node_key.h"
#include "engine/node_run.h"
#include "engine/sweep_folder.h"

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

// One distinct computation: the node instances of every point that share a key.
struct UnionNode {
  const GraphNode* node = nullptr;  // the first point's instance
  std::string key;
  std::vector<int> producers;       // per input, the union index of its producer
  std::vector<int> producer_ports;  // per input, the producer's output port
  std::atomic<int> consumers{0};    // input edges that still have to read this node's outputs
  std::vector<int> points;          // the points that include it
  std::string reason;               // why it is computed rather than shared
  NodeState state = NodeState::pending;
  std::string error;                // "node 'id' (type): message", also for skipped nodes (their cause)
  double seconds = 0;
  std::string reused;               // "disk" when read from the disk cache
  nlohmann::json metrics = nlohmann::json::object();
  std::vector<Value> outputs;
};

// Nodes with an output-file param (exports, pictures) write files; nothing else does.
bool writes_files(const NodeType& type) {
  return std::any_of(type.params.begin(), type.params.end(), [](const ParamSpec& p) { return p.output_file; });
}

// Where --point-folders puts a point's files, relative to the sweep folder.
std::filesystem::path point_folder(int index) { return std::filesystem::path("points") / fmt::format("{:04d}", index); }

// The keys point `p`'s nodes are merged by: their node keys, made the point's own where a node must
// not be shared (no cache, or a node writing into the point's folder).
std::vector<std::string> merge_keys(const SweepPlan& plan, size_t p, const SweepOptions& options) {
  const SweepPoint& point = plan.points[p];
  std::vector<std::string> keys = node_keys(point.graph);
  if (!options.cache)
    for (auto& k : keys) k += "#" + std::to_string(p);
  // A node that writes files writes them into each point's own folder, so it is not shared.
  if (options.point_folders)
    for (size_t i = 0; i < keys.size(); ++i)
      if (writes_files(*point.graph.nodes[i].type)) keys[i] += "#" + std::to_string(p);
  return keys;
}

}  // namespace

BatchStats run_points(const SweepPlan& plan, const std::vector<int>& points, const SweepOptions& options, Log& log,
                      std::atomic<bool>& halt, const std::function<void(nlohmann::json)>& on_row, KeptOutputs* kept) {
  BatchStats stats;
  const auto& dir = options.out_dir;
  // Merge the points' graphs by node key.
  std::vector<std::unique_ptr<UnionNode>> nodes;
  std::map<std::string, int> by_key;
  struct Previous {
    int index;
    std::vector<std::string> input_keys;
  };
  std::map<std::string, Previous> last_of_id;
  std::map<int, std::vector<int>> point_nodes;  // per point of the batch, its union nodes in graph order
  for (const int p : points) {
    const SweepPoint& point = plan.points[p];
    const std::vector<std::string> keys = merge_keys(plan, p, options);
    std::vector<int>& own = point_nodes[p];
    for (size_t i = 0; i < point.graph.nodes.size(); ++i) {
      const GraphNode& gn = point.graph.nodes[i];
      std::vector<std::string> input_keys;
      for (const auto& in : gn.inputs) input_keys.push_back(keys[in.producer]);
      auto [it, fresh] = by_key.emplace(keys[i], static_cast<int>(nodes.size()));
      if (fresh) {
        auto u = std::make_unique<UnionNode>();
        u->node = &gn;
        u->key = keys[i];
        for (const auto& in : gn.inputs) {
          u->producers.push_back(own[in.producer]);
          u->producer_ports.push_back(in.producer_port_index);
        }
        auto prev = last_of_id.find(gn.id);
        if (prev == last_of_id.end())
          u->reason = "first use";
        else if (!options.cache)
          u->reason = "cache off";
        else
          u->reason = key_difference(gn, *nodes[prev->second.index]->node, input_keys, prev->second.input_keys);
        if (u->reason.empty() && options.point_folders && writes_files(*gn.type)) u->reason = "the point's own files";
        last_of_id[gn.id] = Previous{it->second, input_keys};
        nodes.push_back(std::move(u));
      } else {
        ++stats.reused;
      }
      nodes[it->second]->points.push_back(p);
      own.push_back(it->second);
    }
  }
  for (auto& u : nodes)
    for (int prod : u->producers) nodes[prod]->consumers.fetch_add(1);
  if (kept) {  // what the previous batch left that this one does not need goes now
    std::lock_guard lock(kept->mutex);
    std::erase_if(kept->by_key, [&](const auto& entry) { return !by_key.count(entry.first); });
  }
  log.info("sweep: {} points, {} node instances share {} computations", points.size(),
           stats.reused + static_cast<int>(nodes.size()), nodes.size());

  std::map<int, std::atomic<int>> remaining;
  for (const auto& [p, own] : point_nodes) remaining[p] = static_cast<int>(own.size());

  auto finish_point = [&](int p) {
    const SweepPoint& point = plan.points[p];
    std::vector<NodeRecord> records;
    std::string status = "ok", error;
    double seconds = 0;
    nlohmann::json node_seconds = nlohmann::json::object();
    const std::vector<int>& own = point_nodes.at(p);
    for (size_t i = 0; i < own.size(); ++i) {
      const UnionNode& u = *nodes[own[i]];
      if (u.state == NodeState::cancelled) return;  // unfinished: no row, so --resume runs it again
      if (u.state != NodeState::ok && status == "ok") status = "failed", error = u.error;
      NodeRecord r;
      r.id = point.graph.nodes[i].id;
      r.type = u.node->type->name;
      r.metrics = u.metrics;
      node_seconds[r.id] = u.seconds;
      records.push_back(std::move(r));
      seconds += u.seconds;
    }
    nlohmann::json row{{"point", point.index}, {"id", point.id},       {"values", nlohmann::json::object()},
                       {"overrides", point.overrides}, {"status", status}, {"error", error},
                       {"seconds", seconds}, {"node_seconds", node_seconds}, {"metrics", status == "ok" ? merge_metrics(records) : nlohmann::json::object()}};
    for (const auto& [name, label] : point.values) row["values"][name] = label;
    if (options.point_folders) row["folder"] = point_folder(point.index).string();
    on_row(std::move(row));
    if (status != "ok" && options.fail_fast) halt.store(true);
  };

  auto run_union = [&](int index) {
    UnionNode& u = *nodes[index];
    const UnionNode* cause = nullptr;
    for (int prod : u.producers)
      if (nodes[prod]->state != NodeState::ok && (!cause || nodes[prod]->state == NodeState::cancelled)) cause = nodes[prod].get();
    if (halt.load() || (cause && cause->state == NodeState::cancelled)) {
      u.state = NodeState::cancelled;
    } else if (cause) {
      u.state = NodeState::skipped;
      u.error = cause->error;
    } else {
      std::vector<Value> inputs;
      for (size_t k = 0; k < u.producers.size(); ++k) inputs.push_back(nodes[u.producers[k]]->outputs[u.producer_ports[k]]);
      // The node's lines name the point it serves, the first of them when points share it.
      const std::string tag = u.points.size() == 1 ? fmt::format("[point {}] ", u.points[0])
                                                   : fmt::format("[point {} and {} more] ", u.points[0], u.points.size() - 1);
      Log tagged(log, tag);
      std::filesystem::path run_dir;
      if (options.point_folders && writes_files(*u.node->type)) {
        run_dir = dir / point_folder(u.points.front());
        create_folder(run_dir, "point folder");
      }
      std::optional<NodeOutcome> earlier;
      if (kept) {
        std::lock_guard lock(kept->mutex);
        if (auto it = kept->by_key.find(u.key); it != kept->by_key.end()) earlier = it->second;
      }
      NodeOutcome outcome;
      if (earlier) {
        outcome = std::move(*earlier);
        outcome.reused = "batch";
      } else {
        outcome = run_node_cached(*u.node, u.key, std::move(inputs), tagged, run_dir, &halt, options.disk,
                                  options.memory_budget_mib);
        if (kept && outcome.ok && (u.points.size() > 1 || u.node->type->persistence)) {
          std::lock_guard lock(kept->mutex);
          kept->by_key[u.key] = outcome;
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
    // Outputs nobody else will read are dropped now, so memory follows the points still running.
    for (int prod : u.producers)
      if (nodes[prod]->consumers.fetch_sub(1) == 1) nodes[prod]->outputs.clear();
    if (u.consumers.load() == 0) u.outputs.clear();
    for (int p : u.points)
      if (remaining.at(p).fetch_sub(1) == 1) finish_point(p);
  };

  std::vector<std::vector<int>> producers;
  for (const auto& u : nodes) producers.push_back(u->producers);
  // Ready nodes of earlier points go first, so points finish in point order, a few at a time, and a
  // stop keeps a prefix of the points (oneTBB's own order finished one thread's points last first).
  std::vector<unsigned> priorities;
  for (const auto& u : nodes) priorities.push_back(static_cast<unsigned>(plan.points.size() - u->points.front()));
  auto body = [&] {
    run_dag(producers, [&run_union](size_t i) { run_union(static_cast<int>(i)); }, priorities);
  };
  with_threads(options.threads, body);

  for (const auto& u : nodes)
    if (u->state == NodeState::ok && u->reused.empty()) ++stats.computed;
    else if (u->state == NodeState::ok) ++stats.reused;
  // Per node id: how often it was computed and how often shared, for the log.
  std::map<std::string, std::pair<int, int>> per_id;
  for (const auto& [p, own] : point_nodes)
    for (size_t i = 0; i < own.size(); ++i) ++per_id[plan.points[p].graph.nodes[i].id].second;
  for (const auto& u : nodes)
    if (u->state == NodeState::ok && u->reused.empty()) ++per_id[u->node->id].first;
  for (const auto& [id, counts] : per_id)
    log.info("sweep: {} computed {} time{} for {} point{}", id, counts.first, counts.first == 1 ? "" : "s",
             counts.second, counts.second == 1 ? "" : "s");
  return stats;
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
  log.info("sweep: {} points ({} finished before, {} failed before and run again)", plan.points.size(),
           summary.resumed, summary.retried);

  // Nodes poll one flag; it is raised by a stop request from outside or by --fail-fast. Without a
  // terminal (nohup, a job scheduler, CI) the same thread writes a progress line at a steady interval.
  std::atomic<bool> halt{false}, done{false};
  std::thread watcher([&] {
    auto next_line = Clock::now() + std::chrono::duration_cast<Clock::duration>(
                                        std::chrono::duration<double>(options.progress_every));
    while (!done.load()) {
      if (options.stop && options.stop->load()) halt.store(true);
      if (options.progress_every > 0 && Clock::now() >= next_line) {
        std::cerr << "isoring: sweep: " + folder.progress() + "\n" << std::flush;
        next_line += std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(options.progress_every));
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
  });
  BatchStats stats;
  try {
    stats = run_points(plan, todo, options, log, halt, [&folder](nlohmann::json row) { folder.add_row(std::move(row)); });
  } catch (...) {
    done.store(true);
    watcher.join();
    throw;
  }
  done.store(true);
  watcher.join();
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
