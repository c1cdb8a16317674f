#include "reports/compare.h"

#include "engine/executor.h"
#include "engine/json_dump.h"
#include "reports/sweep_tables.h"

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include <fstream>
#include <map>
#include <optional>
#include <set>
#include <stdexcept>
#include <vector>

namespace isoring::reports {

namespace {

namespace fs = std::filesystem;

enum class Kind { run, sweep };

Kind kind_of(const fs::path& dir) {
  std::error_code ec;
  if (fs::is_regular_file(dir / "results.jsonl", ec)) return Kind::sweep;
  if (fs::is_regular_file(dir / "metrics.json", ec)) return Kind::run;
  throw std::runtime_error(dir.string() + " is neither a run folder (metrics.json) nor a sweep folder (results.jsonl)");
}

nlohmann::json read_json(const fs::path& path) {
  std::ifstream in(path);
  try {
    return nlohmann::json::parse(in);
  } catch (const nlohmann::json::exception& e) {
    throw std::runtime_error(path.string() + ": not valid JSON: " + e.what());
  }
}

// Rows by point id; a torn last line (a killed sweep) is left out, a later row of a point wins.
std::map<std::string, nlohmann::json> read_rows(const fs::path& path) {
  std::map<std::string, nlohmann::json> rows;
  std::ifstream in(path);
  for (std::string line; std::getline(in, line);) {
    try {
      auto j = nlohmann::json::parse(line);
      if (!j.contains("id")) continue;
      const std::string id =
          j["id"].get<std::string>();  // before the move: json's operator= takes its argument by value
      rows[id] = std::move(j);
    } catch (const nlohmann::json::exception&) {
    }
  }
  return rows;
}

std::string text_of(const nlohmann::json& v) {
  if (v.is_null()) return "-";
  if (v.is_number_float()) return fmt::format("{:.6g}", v.get<double>());
  if (v.is_string()) return v.get<std::string>();
  return engine::dump_json(v);
}

std::string difference(const nlohmann::json& a, const nlohmann::json& b) {
  if (a.is_number() && b.is_number()) {
    const double d = b.get<double>() - a.get<double>();
    return d == 0 ? "0" : fmt::format("{:+.6g}", d);
  }
  if (a.is_null() || b.is_null()) return "";
  return a == b ? "same" : "differs";
}

// Scalar metrics, the benchmark's first, then the rest in name order.
std::vector<std::string> metric_names(const nlohmann::json& a, const nlohmann::json& b) {
  std::vector<std::string> names;
  std::set<std::string> seen;
  for (const auto& m : engine::benchmark_metrics())
    if ((a.contains(m) || b.contains(m)) && seen.insert(m).second) names.push_back(m);
  std::set<std::string> rest;
  for (const auto* j : {&a, &b})
    for (const auto& [k, v] : j->items())
      if (!v.is_structured() && !seen.count(k)) rest.insert(k);
  names.insert(names.end(), rest.begin(), rest.end());
  return names;
}

std::string table(const std::vector<std::vector<std::string>>& rows) {
  std::vector<size_t> width;
  for (const auto& r : rows)
    for (size_t i = 0; i < r.size(); ++i) {
      if (width.size() <= i) width.push_back(0);
      width[i] = std::max(width[i], r[i].size());
    }
  std::string out;
  for (const auto& r : rows) {
    std::string line;
    for (size_t i = 0; i < r.size(); ++i) line += fmt::format("{:<{}}", r[i], i + 1 < r.size() ? width[i] + 2 : 0);
    out += "  " + line.substr(0, line.find_last_not_of(' ') + 1) + "\n";
  }
  return out;
}

std::string compare_runs(const fs::path& a, const fs::path& b) {
  const nlohmann::json ma = read_json(a / "metrics.json"), mb = read_json(b / "metrics.json");
  for (const auto& [dir, m] : {std::pair{a, &ma}, std::pair{b, &mb}})
    if (!m->is_object()) throw std::runtime_error((dir / "metrics.json").string() + ": not a JSON object of metrics");
  std::vector<std::vector<std::string>> rows{{"metric", "A", "B", "B - A"}};
  for (const auto& m : metric_names(ma, mb)) {
    const nlohmann::json va = ma.contains(m) ? ma[m] : nlohmann::json(), vb = mb.contains(m) ? mb[m] : nlohmann::json();
    rows.push_back({m, text_of(va), text_of(vb), difference(va, vb)});
  }
  return fmt::format("A: {}\nB: {}\n", a.string(), b.string()) + table(rows);
}

std::string compare_sweeps(const fs::path& a, const fs::path& b, std::string metric) {
  const auto ra = read_rows(a / "results.jsonl"), rb = read_rows(b / "results.jsonl");
  auto has = [](const std::map<std::string, nlohmann::json>& rows, const std::string& m) {
    for (const auto& [_, r] : rows)
      if (r.contains("metrics") && r["metrics"].is_object() && r["metrics"].contains(m)) return true;
    return false;
  };
  if (metric.empty()) metric = has(ra, "best_error") || has(rb, "best_error") ? "best_error" : "mean_error";
  if (!has(ra, metric) && !has(rb, metric))
    throw std::runtime_error(fmt::format("no row of {} or {} has the metric \"{}\"", a.string(), b.string(), metric));
  auto value = [&](const nlohmann::json& r) -> nlohmann::json {
    if (r.value("status", "") != "ok") return r.value("status", "");
    return r.contains("metrics") && r["metrics"].is_object() && r["metrics"].contains(metric) ? r["metrics"][metric]
                                                                                              : nlohmann::json();
  };
  std::vector<std::vector<std::string>> rows{{"point", "A " + metric, "B " + metric, "B - A"}};
  std::vector<double> va, vb;
  int only_a = 0, only_b = 0;
  for (const auto& [id, r] : ra) {
    const auto it = rb.find(id);
    if (it == rb.end()) {
      ++only_a;
      continue;
    }
    const nlohmann::json x = value(r), y = value(it->second);
    rows.push_back({id.empty() ? "(no axes)" : id, text_of(x), text_of(y), difference(x, y)});
    if (x.is_number() && y.is_number()) va.push_back(x.get<double>()), vb.push_back(y.get<double>());
  }
  for (const auto& [id, _] : rb) only_b += !ra.count(id);
  std::string out = fmt::format("A: {}\nB: {}\n", a.string(), b.string()) + table(rows);
  out += fmt::format("{} points in both ({} with the metric in both), {} only in A, {} only in B\n", rows.size() - 1,
                     va.size(), only_a, only_b);
  if (!va.empty()) {
    auto under = [](const std::vector<double>& v) {
      return std::count_if(v.begin(), v.end(), [](double x) { return x <= 0.10; });
    };
    std::vector<std::vector<std::string>> summary{{"over the points in both", "A", "B", "B - A"}};
    for (const auto& [name, x, y] :
         {std::tuple{std::string("mean"), mean_of(va), mean_of(vb)},
          std::tuple{std::string("median"), median_of(va), median_of(vb)},
          std::tuple{std::string("worst"), *std::max_element(va.begin(), va.end()),
                     *std::max_element(vb.begin(), vb.end())},
          std::tuple{std::string("at or under 0.10"), static_cast<double>(under(va)), static_cast<double>(under(vb))}})
      summary.push_back({name + " " + metric, fmt::format("{:.6g}", x), fmt::format("{:.6g}", y),
                         difference(nlohmann::json(x), nlohmann::json(y))});
    out += table(summary);
  }
  return out;
}

}  // namespace

std::string compare_folders(const fs::path& a, const fs::path& b, const std::string& metric) {
  const Kind ka = kind_of(a), kb = kind_of(b);
  if (ka != kb)
    throw std::runtime_error(fmt::format("{} is a {} folder and {} a {} folder; compare two runs or two sweeps",
                                         a.string(), ka == Kind::run ? "run" : "sweep", b.string(),
                                         kb == Kind::run ? "run" : "sweep"));
  return ka == Kind::run ? compare_runs(a, b) : compare_sweeps(a, b, metric);
}

}  // namespace isoring::reports
