#include "engine/sweep.h"

#include "engine/json_dump.h"

#include "engine/atomic_file.h"
#include "engine/dag_run.h"
#include "engine/executor.h"
#include "engine/folder_lock.h"
#include "engine/node_key.h"
#include "engine/node_run.h"
#include "engine/provenance.h"
#include "engine/sweep_pins.h"
#include "engine/sweep_report.h"
#include "engine/sweep_tables.h"

#include <fmt/format.h>
#include <oneapi/tbb/task_arena.h>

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

enum class State { pending, ok, failed, skipped, cancelled };

// One distinct computation: the node instances of every point that share a key.
struct UnionNode {
  const GraphNode* node = nullptr;  // the first point's instance
  std::string key;
  std::vector<int> producers;       // per input, the union index of its producer
  std::vector<int> producer_ports;  // per input, the producer's output port
  std::atomic<int> consumers{0};    // input edges that still have to read this node's outputs
  std::vector<int> points;          // the points that include it
  std::string reason;               // why it is computed rather than shared
  State state = State::pending;
  std::string error;                // "node 'id' (type): message", also for skipped nodes (their cause)
  double seconds = 0;
  std::string reused;               // "disk" when read from the disk cache
  nlohmann::json metrics = nlohmann::json::object();
  std::vector<Value> outputs;
};

std::string csv_field(const std::string& s) {
  if (s.find_first_of(",\"\n") == std::string::npos) return s;
  std::string q = "\"";
  for (char c : s) q += c == '"' ? std::string("\"\"") : std::string(1, c);
  return q + "\"";
}

std::string json_text(const nlohmann::json& v) {
  if (v.is_string()) return v.get<std::string>();
  if (v.is_number_float()) return fmt::format("{:.6g}", v.get<double>());
  return dump_json(v);
}

std::string csv_of(const std::vector<nlohmann::json>& rows, const std::vector<SweepAxis>& axes) {
  std::set<std::string> seen;
  std::vector<std::string> metrics;
  for (const auto& m : benchmark_metrics())  // first, in this order
    for (const auto& r : rows)
      if (r["metrics"].contains(m)) {
        metrics.push_back(m), seen.insert(m);
        break;
      }
  std::set<std::string> rest;
  for (const auto& r : rows)
    for (const auto& [k, v] : r["metrics"].items())
      if (!seen.count(k) && !v.is_structured()) rest.insert(k);
  metrics.insert(metrics.end(), rest.begin(), rest.end());

  // Appended piece by piece: GCC 12 warns (-Wrestrict, falsely) on `"," + std::string&&`.
  std::string out = "point";
  auto cell = [&out](const std::string& s) {
    out += ',';
    out += csv_field(s);
  };
  for (const auto& a : axes) cell(a.name);
  out += ",status";
  for (const auto& m : metrics) cell(m);
  out += ",seconds,error\n";
  for (const auto& r : rows) {
    out += std::to_string(r["point"].get<int>());
    for (const auto& a : axes) cell(r["values"].contains(a.name) ? json_text(r["values"][a.name]) : "");
    cell(r["status"].get<std::string>());
    for (const auto& m : metrics) cell(r["metrics"].contains(m) ? json_text(r["metrics"][m]) : "");
    out += fmt::format(",{:.4f},{}\n", r["seconds"].get<double>(), csv_field(r["error"].get<std::string>()));
  }
  return out;
}

// Nodes with an output-file param (exports, pictures) write files; nothing else does.
bool writes_files(const NodeType& type) {
  return std::any_of(type.params.begin(), type.params.end(), [](const ParamSpec& p) { return p.output_file; });
}

// Where --point-folders puts a point's files, relative to the sweep folder.
std::filesystem::path point_folder(int index) { return std::filesystem::path("points") / fmt::format("{:04d}", index); }

// "12/600 points done (1 failed), 3.1 points/s, about 3 min left"
std::string progress_text(int done, int failed, int total, double elapsed) {
  std::string s = fmt::format("{}/{} points done", done, total);
  if (failed > 0) s += fmt::format(" ({} failed)", failed);
  if (done == 0) return s + fmt::format(", {:.0f} s so far", elapsed);
  const double rate = done / std::max(elapsed, 1e-9), left = (total - done) / rate;
  s += fmt::format(", {:.3g} points/s", rate);
  if (done < total)
    s += left < 120 ? fmt::format(", about {:.0f} s left", left) : fmt::format(", about {:.0f} min left", left / 60);
  return s;
}

// Rows of an earlier run of this sweep; a torn last line (a run killed mid-write) is dropped.
std::vector<nlohmann::json> read_rows(const std::filesystem::path& path) {
  std::vector<nlohmann::json> rows;
  std::ifstream in(path);
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty()) continue;
    try {
      auto j = nlohmann::json::parse(line);
      if (j.contains("id") && j.contains("status")) rows.push_back(std::move(j));
    } catch (const nlohmann::json::exception&) {
    }
  }
  return rows;
}

}  // namespace

SweepSummary run_sweep(const SweepPlan& plan, const SweepOptions& options) {
  Log quiet(false);
  Log& log = options.log ? *options.log : quiet;
  const auto t0 = Clock::now();
  SweepSummary summary;
  summary.points = static_cast<int>(plan.points.size());

  // The sweep folder; results of an earlier run are kept and their points skipped only on --resume.
  const auto& dir = options.out_dir;
  create_folder(dir, "sweep folder");
  const FolderLock lock(dir, options.command_line);  // one writer: a second sweep or --resume is refused
  const auto jsonl_path = dir / "results.jsonl", csv_path = dir / "results.csv";
  refuse_links_below(dir, "results.jsonl");  // appended to in place, so never through a planted link
  if (options.force)
    for (const char* name : {"results.jsonl", "results.csv", "report.html", "settings.csv"})
      std::filesystem::remove(dir / name);
  std::vector<nlohmann::json> rows;
  if (std::filesystem::exists(jsonl_path)) {
    if (!options.resume)
      throw std::runtime_error(dir.string() + " holds a sweep's results already; resume it with --resume " +
                               dir.string() + ", start it again with --force, or give another --out");
    rows = read_rows(jsonl_path);
  }
  // Finished points are skipped; failed ones run again, as their cause (a missing mesh) may be fixed.
  std::set<std::string> finished, failed_before;
  {
    std::vector<nlohmann::json> kept_rows;
    for (auto& r : rows) {
      const std::string id = r["id"].get<std::string>();
      if (r["status"] != "ok")
        failed_before.insert(id);
      else if (finished.insert(id).second)
        kept_rows.push_back(std::move(r));
    }
    rows = std::move(kept_rows);
    for (const auto& id : failed_before) summary.retried += !finished.count(id);
  }
  // What the sweep is: a resume must be the same sweep, from the same graph text and, for the rows it
  // keeps, the same input files, or the folder would mix two.
  nlohmann::json identity{{"file", plan.file}, {"base_overrides", plan.base_overrides}, {"axes", nlohmann::json::array()}};
  for (const auto& a : plan.axes) identity["axes"].push_back({{"name", a.name}, {"values", a.labels}});
  const nlohmann::json pins = sweep_pins(plan);
  const auto identity_path = dir / "sweep.json";
  if (options.resume && !options.force && std::filesystem::exists(identity_path)) {
    nlohmann::json before;
    try {
      before = nlohmann::json::parse(std::ifstream(identity_path));
    } catch (const nlohmann::json::exception&) {
    }
    nlohmann::json same = before;
    for (const char* key : {"arguments", "graph_sha256", "inputs"}) same.erase(key);
    if (same != identity)
      throw std::runtime_error(dir.string() + " holds another sweep (other graph, axes or values); resume it with the "
                               "arguments recorded in " + (dir / "command.txt").string());
    std::vector<const SweepPoint*> kept;
    for (const auto& p : plan.points)
      if (finished.count(p.id)) kept.push_back(&p);
    check_pins(before, pins, plan, kept, dir);
  }
  if (std::filesystem::exists(jsonl_path)) {
    std::string kept;
    for (const auto& r : rows) kept += dump_json(r) + "\n";
    write_file_atomically(jsonl_path, kept);
  }
  nlohmann::json recorded = identity;
  recorded["arguments"] = options.arguments;
  recorded.update(pins);
  write_file_atomically(identity_path, dump_json(recorded, 2) + "\n");
  write_file_atomically(dir / "graph.yaml", plan.text);
  {
    std::vector<const Graph*> graphs;
    for (const auto& p : plan.points) graphs.push_back(&p.graph);
    write_file_atomically(dir / "provenance.json",
                          dump_json(provenance(graphs, plan.file, options.command_line, options.threads), 2) + "\n");
  }
  write_file_atomically(dir / "command.txt", options.command_line + "\n");
  log.open_file(dir / "sweep.log");

  // Merge the points' graphs by node key.
  std::vector<std::unique_ptr<UnionNode>> nodes;
  std::map<std::string, int> by_key;
  struct Previous {
    int index;
    std::vector<std::string> input_keys;
  };
  std::map<std::string, Previous> last_of_id;
  std::vector<std::vector<int>> point_nodes(plan.points.size());
  std::vector<char> todo(plan.points.size(), 0);
  for (size_t p = 0; p < plan.points.size(); ++p) {
    const SweepPoint& point = plan.points[p];
    if (finished.count(point.id)) {
      ++summary.resumed;
      continue;
    }
    todo[p] = 1;
    std::vector<std::string> keys = node_keys(point.graph);
    if (!options.cache)
      for (auto& k : keys) k += "#" + std::to_string(p);
    // A node that writes files writes them into each point's own folder, so it is not shared.
    if (options.point_folders)
      for (size_t i = 0; i < keys.size(); ++i)
        if (writes_files(*point.graph.nodes[i].type)) keys[i] += "#" + std::to_string(p);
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
          u->producers.push_back(point_nodes[p][in.producer]);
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
        ++summary.reused;
      }
      nodes[it->second]->points.push_back(static_cast<int>(p));
      point_nodes[p].push_back(it->second);
    }
  }
  for (auto& u : nodes)
    for (int prod : u->producers) nodes[prod]->consumers.fetch_add(1);

  const int to_run = static_cast<int>(std::count(todo.begin(), todo.end(), 1));
  log.info("sweep: {} points ({} finished before, {} failed before and run again), {} node instances share {} "
           "computations", plan.points.size(), summary.resumed, summary.retried, summary.reused + static_cast<int>(nodes.size()), nodes.size());

  std::vector<std::atomic<int>> remaining(plan.points.size());
  for (size_t p = 0; p < plan.points.size(); ++p) remaining[p] = static_cast<int>(point_nodes[p].size());

  std::atomic<int> done_now{0}, failed_now{0};
  auto progress = [&] {
    const double elapsed = std::chrono::duration<double>(Clock::now() - t0).count();
    return progress_text(done_now.load(), failed_now.load(), to_run, elapsed);
  };

  // Nodes poll one flag; it is raised by a stop request from outside or by --fail-fast. Without a
  // terminal (nohup, a job scheduler, CI) the same thread writes a progress line at a steady interval.
  std::atomic<bool> halt{false}, done{false};
  std::thread watcher([&] {
    auto next_line = Clock::now() + std::chrono::duration_cast<Clock::duration>(
                                        std::chrono::duration<double>(options.progress_every));
    while (!done.load()) {
      if (options.stop && options.stop->load()) halt.store(true);
      if (options.progress_every > 0 && Clock::now() >= next_line) {
        std::cerr << "isoring: sweep: " + progress() + "\n" << std::flush;
        next_line += std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(options.progress_every));
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
  });

  std::mutex mutex;  // guards rows, summary, the result files and the progress line
  auto last_csv = Clock::now();
  auto write_csv = [&] { write_file_atomically(csv_path, csv_of(rows, plan.axes)); };
  std::ofstream jsonl(jsonl_path, std::ios::app);
  if (!jsonl) throw std::runtime_error("cannot write " + jsonl_path.string());

  auto finish_point = [&](size_t p) {
    const SweepPoint& point = plan.points[p];
    std::vector<NodeRecord> records;
    std::string status = "ok", error;
    double seconds = 0;
    nlohmann::json node_seconds = nlohmann::json::object();
    for (size_t i = 0; i < point_nodes[p].size(); ++i) {
      const UnionNode& u = *nodes[point_nodes[p][i]];
      if (u.state == State::cancelled) return;  // unfinished: no row, so --resume runs it again
      if (u.state != State::ok && status == "ok") status = "failed", error = u.error;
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
    std::lock_guard lock(mutex);
    jsonl << dump_json(row) << "\n" << std::flush;
    rows.push_back(std::move(row));
    ++done_now;
    if (status == "ok") {
      ++summary.ok;
    } else {
      ++failed_now;
      ++summary.failed;
      if (summary.first_error.empty()) summary.first_error = "point " + point.id + ": " + error;
      log.line(fmt::format("[point {}] failed ({}): {}", point.index, point.id, error));
      if (options.fail_fast) halt.store(true);
    }
    if (Clock::now() - last_csv > std::chrono::seconds(1)) {
      write_csv();
      last_csv = Clock::now();
    }
    if (options.progress) std::cerr << "\r  " + progress() + "   " << std::flush;
  };

  auto run_union = [&](int index) {
    UnionNode& u = *nodes[index];
    const UnionNode* cause = nullptr;
    for (int prod : u.producers)
      if (nodes[prod]->state != State::ok && (!cause || nodes[prod]->state == State::cancelled)) cause = nodes[prod].get();
    if (halt.load() || (cause && cause->state == State::cancelled)) {
      u.state = State::cancelled;
    } else if (cause) {
      u.state = State::skipped;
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
      NodeOutcome outcome = run_node_cached(*u.node, u.key, std::move(inputs), tagged, run_dir, &halt, options.disk,
                                            options.memory_budget_mib);
      u.seconds = outcome.seconds;
      u.reused = outcome.reused;
      if (outcome.ok) {
        u.state = State::ok;
        u.metrics = std::move(outcome.metrics);
        u.outputs = std::move(outcome.outputs);
        if (u.reused.empty())
          tagged.info("[{}] {} computed in {:.3f} s ({})", u.node->id, u.node->type->name, u.seconds, u.reason);
        else
          tagged.info("[{}] {} read from the {} cache in {:.3f} s", u.node->id, u.node->type->name, u.reused, u.seconds);
      } else if (outcome.stopped) {
        u.state = State::cancelled;
      } else {
        u.state = State::failed;
        u.error = "node '" + u.node->id + "' (" + u.node->type->name + "): " + outcome.error;
      }
    }
    // Outputs nobody else will read are dropped now, so memory follows the points still running.
    for (int prod : u.producers)
      if (nodes[prod]->consumers.fetch_sub(1) == 1) nodes[prod]->outputs.clear();
    if (u.consumers.load() == 0) u.outputs.clear();
    for (int p : u.points)
      if (remaining[p].fetch_sub(1) == 1) finish_point(static_cast<size_t>(p));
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
  try {
    if (options.threads > 0) {
      tbb::task_arena arena(options.threads);
      arena.execute(body);
    } else {
      body();
    }
  } catch (...) {
    done.store(true);
    watcher.join();
    throw;
  }
  done.store(true);
  watcher.join();
  if (options.progress && to_run > 0) std::cerr << "\n";
  if (options.progress_every > 0) std::cerr << "isoring: sweep: " + progress() + "\n";

  for (const auto& u : nodes)
    if (u->state == State::ok && u->reused.empty()) ++summary.computed;
    else if (u->state == State::ok) ++summary.reused;
  // Per node id: how often it was computed and how often shared, for the log.
  std::map<std::string, std::pair<int, int>> per_id;
  for (size_t p = 0; p < plan.points.size(); ++p)
    for (size_t i = 0; i < point_nodes[p].size(); ++i) ++per_id[plan.points[p].graph.nodes[i].id].second;
  for (const auto& u : nodes)
    if (u->state == State::ok && u->reused.empty()) ++per_id[u->node->id].first;
  for (const auto& [id, counts] : per_id)
    log.info("sweep: {} computed {} time{} for {} point{}", id, counts.first, counts.first == 1 ? "" : "s",
             counts.second, counts.second == 1 ? "" : "s");

  summary.unfinished = summary.points - summary.resumed - summary.ok - summary.failed;
  summary.seconds = std::chrono::duration<double>(Clock::now() - t0).count();
  std::sort(rows.begin(), rows.end(), [](const auto& a, const auto& b) { return a["point"] < b["point"]; });
  write_csv();
  write_file_atomically(options.out_dir / "report.html",
                        sweep_report_html(plan, rows, summary, options.command_line, options.report));
  if (const std::string metric = report_metric(rows, options.report.metric); !metric.empty())
    write_file_atomically(options.out_dir / "settings.csv", settings_csv(settings_table(plan, rows, metric)));
  return summary;
}

}  // namespace isoring::engine
