#include "reports/sweep_tables.h"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <algorithm>
#include <map>
#include <numeric>
#include <stdexcept>

namespace isoring::reports {

using engine::SweepAxis;
using engine::SweepPlan;

double mean_of(const std::vector<double>& v) {
  return v.empty() ? 0.0 : std::accumulate(v.begin(), v.end(), 0.0) / static_cast<double>(v.size());
}

double median_of(std::vector<double> v) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  const size_t n = v.size();
  return n % 2 ? v[n / 2] : (v[n / 2 - 1] + v[n / 2]) / 2;
}

namespace {
std::optional<double> metric_of(const nlohmann::json& row, const std::string& metric) {
  if (row.value("status", "") != "ok" || !row.contains("metrics")) return std::nullopt;
  const auto& m = row["metrics"];
  if (!m.contains(metric) || !m[metric].is_number()) return std::nullopt;
  return m[metric].get<double>();
}

std::string label_of(const nlohmann::json& row, const std::string& axis) {
  if (!row.contains("values") || !row["values"].contains(axis)) return "";
  const auto& v = row["values"][axis];
  return v.is_string() ? v.get<std::string>() : v.dump();
}

std::string csv_field(const std::string& s) {
  if (s.find_first_of(",\"\n") == std::string::npos) return s;
  std::string q = "\"";
  for (char c : s) q += c == '"' ? std::string("\"\"") : std::string(1, c);
  return q + "\"";
}
}  // namespace

SettingsTable settings_table(const SweepPlan& plan, const std::vector<nlohmann::json>& rows,
                             const std::string& metric) {
  SettingsTable table;
  table.metric = metric;
  for (const auto& a : plan.axes)
    if (a.name != "pairs") table.axes.push_back(a.name);
  // Settings in the order the points list them, so the table follows the axes as written.
  std::map<std::vector<std::string>, size_t> index;
  for (const auto& p : plan.points) {
    std::vector<std::string> key;
    for (const auto& axis : table.axes)
      for (const auto& [name, label] : p.values)
        if (name == axis) key.push_back(label);
    if (index.emplace(key, table.settings.size()).second) table.settings.push_back(SettingStats{key});
  }
  std::vector<std::vector<double>> values(table.settings.size());
  for (const auto& r : rows) {
    std::vector<std::string> key;
    for (const auto& axis : table.axes) key.push_back(label_of(r, axis));
    const auto it = index.find(key);
    if (it == index.end()) continue;
    if (r.value("status", "") != "ok") {
      ++table.settings[it->second].failed;
    } else if (const auto v = metric_of(r, metric)) {
      values[it->second].push_back(*v);
    }
  }
  for (size_t s = 0; s < table.settings.size(); ++s) {
    auto& st = table.settings[s];
    const auto& v = values[s];
    st.points = static_cast<int>(v.size());
    if (v.empty()) continue;
    st.mean = mean_of(v);
    st.median = median_of(v);
    st.worst = *std::max_element(v.begin(), v.end());
    st.at_or_under_010 = static_cast<int>(std::count_if(v.begin(), v.end(), [](double x) { return x <= 0.10; }));
  }
  return table;
}

std::string settings_csv(const SettingsTable& table) {
  std::string out;
  for (const auto& a : table.axes) out += csv_field(a) + ",";
  out += "points,failed,mean_" + table.metric + ",median_" + table.metric + ",worst_" + table.metric +
         ",at_or_under_0.10\n";
  for (const auto& s : table.settings) {
    for (const auto& v : s.values) out += csv_field(v) + ",";
    if (s.points == 0)
      out += fmt::format("0,{},,,,0\n", s.failed);
    else
      out += fmt::format("{},{},{:.6g},{:.6g},{:.6g},{}\n", s.points, s.failed, s.mean, s.median, s.worst,
                         s.at_or_under_010);
  }
  return out;
}

CrossTable cross_table(const SweepPlan& plan, const std::vector<nlohmann::json>& rows, const std::string& metric,
                       const std::string& row_axis, const std::string& column_axis) {
  const SweepAxis *r = nullptr, *c = nullptr;
  std::vector<std::string> names;
  for (const auto& a : plan.axes) {
    names.push_back(a.name);
    if (a.name == row_axis) r = &a;
    if (a.name == column_axis) c = &a;
  }
  if (!r || !c || r == c)
    throw std::runtime_error(fmt::format("cannot cross \"{}\" with \"{}\": give two different axes of the sweep ({})",
                                         row_axis, column_axis, fmt::format("{}", fmt::join(names, ", "))));
  CrossTable t{metric, row_axis, column_axis, r->labels, c->labels, {}};
  std::map<std::string, size_t> ri, ci;
  for (size_t i = 0; i < r->labels.size(); ++i) ri.emplace(r->labels[i], i);
  for (size_t i = 0; i < c->labels.size(); ++i) ci.emplace(c->labels[i], i);
  std::vector<std::vector<std::vector<double>>> cells(r->labels.size(),
                                                      std::vector<std::vector<double>>(c->labels.size()));
  for (const auto& row : rows) {
    const auto v = metric_of(row, metric);
    const auto a = ri.find(label_of(row, row_axis)), b = ci.find(label_of(row, column_axis));
    if (v && a != ri.end() && b != ci.end()) cells[a->second][b->second].push_back(*v);
  }
  t.mean.assign(r->labels.size(), std::vector<std::optional<double>>(c->labels.size()));
  for (size_t i = 0; i < cells.size(); ++i)
    for (size_t j = 0; j < cells[i].size(); ++j)
      if (!cells[i][j].empty()) t.mean[i][j] = mean_of(cells[i][j]);
  return t;
}

}  // namespace isoring::reports
