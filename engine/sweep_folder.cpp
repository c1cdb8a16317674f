#include "engine/sweep_folder.h"

#include "engine/atomic_file.h"
#include "engine/executor.h"
#include "engine/folder_reports.h"
#include "engine/json_dump.h"
#include "engine/provenance.h"
#include "engine/sweep_pins.h"

#include <fmt/format.h>

#include <algorithm>
#include <iostream>

namespace isoring::engine {

namespace {

using Clock = std::chrono::steady_clock;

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

SweepFolder::SweepFolder(const SweepPlan& plan, const SweepOptions& options, SweepSummary& summary)
    : plan_(plan), options_(options), summary_(summary), start_(Clock::now()), last_csv_(Clock::now()) {
  // Results of an earlier run are kept and their points skipped only on --resume.
  const auto& dir = options.out_dir;
  create_folder(dir, "sweep folder");
  lock_ = std::make_unique<FolderLock>(dir, options.command_line);  // one writer: a second sweep or --resume is refused
  const auto jsonl_path = dir / "results.jsonl";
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
  std::set<std::string> failed_before;
  for (auto& r : rows) {
    const std::string id = r["id"].get<std::string>();
    if (r["status"] != "ok")
      failed_before.insert(id);
    else if (finished_.insert(id).second)
      rows_.push_back(std::move(r));
  }
  for (const auto& id : failed_before) summary.retried += !finished_.count(id);
  for (const auto& p : plan.points) summary.resumed += finished_.count(p.id) > 0;
  // What the sweep is: a resume must be the same sweep, from the same graph text and, for the rows it
  // keeps, the same input files, or the folder would mix two.
  nlohmann::json identity{
      {"file", plan.file}, {"base_overrides", plan.base_overrides}, {"axes", nlohmann::json::array()}};
  for (const auto& a : plan.axes) identity["axes"].push_back({{"name", a.name}, {"values", a.labels}});
  const nlohmann::json pins = sweep_pins(plan);
  const auto identity_path = dir / "sweep.json";
  if (options.resume && !options.force && std::filesystem::exists(identity_path)) {
    nlohmann::json before;
    try {
      before = nlohmann::json::parse(std::ifstream(identity_path));
    } catch (const nlohmann::json::exception&) {
    }
    // A sweep.json that is no JSON object (cut short, edited) cannot say which sweep the folder holds.
    if (!before.is_object())
      throw std::runtime_error(identity_path.string() + " is not a sweep's record (no JSON object), so --resume " +
                               "cannot tell which sweep " + dir.string() + " holds; --force starts it again");
    nlohmann::json same = before;
    for (const char* key : {"arguments", "graph_sha256", "inputs"}) same.erase(key);
    if (same != identity)
      throw std::runtime_error(dir.string() +
                               " holds another sweep (other graph, axes or values); resume it with the "
                               "arguments recorded in " +
                               (dir / "command.txt").string());
    std::vector<const SweepPoint*> kept;
    for (const auto& p : plan.points)
      if (finished_.count(p.id)) kept.push_back(&p);
    check_pins(before, pins, plan, kept, dir);
  }
  if (std::filesystem::exists(jsonl_path)) {
    std::string kept;
    for (const auto& r : rows_) kept += dump_json(r) + "\n";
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
  if (options.log) options.log->open_file(dir / "sweep.log");
  to_run_ = static_cast<int>(todo().size());
  jsonl_.open(jsonl_path, std::ios::app);
  if (!jsonl_) throw std::runtime_error("cannot write " + jsonl_path.string());
}

std::vector<int> SweepFolder::todo() const {
  std::vector<int> points;
  for (size_t p = 0; p < plan_.points.size(); ++p)
    if (!finished_before(plan_.points[p].id)) points.push_back(static_cast<int>(p));
  return points;
}

void SweepFolder::add_row(nlohmann::json row) {
  const bool ok = row["status"] == "ok";
  std::lock_guard lock(mutex_);
  jsonl_ << dump_json(row) + "\n" << std::flush;  // one write per row, so a reader sees few torn tails
  if (ok) {
    ++summary_.ok;
  } else {
    ++summary_.failed;
    const std::string id = row["id"].get<std::string>(), error = row["error"].get<std::string>();
    if (summary_.first_error.empty()) summary_.first_error = "point " + id + ": " + error;
    if (options_.log) options_.log->line(fmt::format("[point {}] failed ({}): {}", row["point"].get<int>(), id, error));
  }
  rows_.push_back(std::move(row));
  if (Clock::now() - last_csv_ > std::chrono::seconds(1)) {
    write_file_atomically(options_.out_dir / "results.csv", csv_of(rows_, plan_.axes));
    last_csv_ = Clock::now();
  }
  if (options_.progress) std::cerr << "\r  " + progress_locked() + "   " << std::flush;
}

std::string SweepFolder::progress() const {
  std::lock_guard lock(mutex_);
  return progress_locked();
}

std::string SweepFolder::progress_locked() const {
  return progress_text(summary_.ok + summary_.failed, summary_.failed, to_run_,
                       std::chrono::duration<double>(Clock::now() - start_).count());
}

void SweepFolder::finish() {
  std::lock_guard lock(mutex_);
  std::sort(rows_.begin(), rows_.end(), [](const auto& a, const auto& b) { return a["point"] < b["point"]; });
  const auto& dir = options_.out_dir;
  write_file_atomically(dir / "results.csv", csv_of(rows_, plan_.axes));
  if (const auto& write_report = folder_reports().sweep)
    write_report(dir, SweepReport{&plan_, &rows_, &summary_, options_.command_line, options_.report});
}

}  // namespace isoring::engine
