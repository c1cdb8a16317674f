#include "reports/sweep_report.h"

#include "engine/executor.h"
#include "reports/html.h"
#include "reports/svg_plot.h"
#include "reports/sweep_tables.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <map>

namespace isoring::reports {

using engine::benchmark_metrics;
using engine::SweepAxis;
using engine::SweepPlan;
using engine::SweepReportChoices;
using engine::SweepSummary;

namespace {

std::optional<double> number(const std::string& s) {
  if (s.empty()) return std::nullopt;
  char* end = nullptr;
  const double v = std::strtod(s.c_str(), &end);
  if (end != s.c_str() + s.size() || !std::isfinite(v)) return std::nullopt;
  return v;
}

std::string axis_plot(const SweepAxis& axis, const std::vector<const nlohmann::json*>& ok, const std::string& metric) {
  svg::Plot plot;
  plot.title = metric + " against " + axis.name;
  plot.x_label = axis.name;
  plot.y_label = metric;
  bool numeric = true;
  std::vector<double> xs;
  for (const auto& label : axis.labels) {
    const auto v = number(label);
    numeric = numeric && v.has_value();
    xs.push_back(v.value_or(0));
  }
  if (!numeric) {
    plot.x_categories = axis.labels;
    for (size_t i = 0; i < xs.size(); ++i) xs[i] = static_cast<double>(i);
  } else if (!xs.empty()) {
    const auto [lo, hi] = std::minmax_element(xs.begin(), xs.end());
    plot.log_x = *lo > 0 && *hi / *lo >= 100;
  }
  std::map<std::string, size_t> index;
  for (size_t i = 0; i < axis.labels.size(); ++i) index.emplace(axis.labels[i], i);
  svg::Series all{"every point", {}, false, true, "#9ab"};
  std::vector<std::vector<double>> per_value(axis.labels.size());
  for (const auto* r : ok) {
    const auto& values = (*r)["values"];
    const auto& m = (*r)["metrics"];
    if (!values.contains(axis.name) || !m.contains(metric) || !m[metric].is_number()) continue;
    const auto it = index.find(values[axis.name].get<std::string>());
    if (it == index.end()) continue;
    const double y = m[metric].get<double>();
    all.points.push_back({xs[it->second], y});
    per_value[it->second].push_back(y);
  }
  svg::Series best{"best per value", {}, true, true, "#d62728"}, mid{"median per value", {}, true, true, "#1f77b4"};
  std::vector<size_t> order(axis.labels.size());
  for (size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::sort(order.begin(), order.end(), [&](size_t a, size_t b) { return xs[a] < xs[b]; });
  for (size_t i : order) {
    if (per_value[i].empty()) continue;
    best.points.push_back({xs[i], *std::min_element(per_value[i].begin(), per_value[i].end())});
    mid.points.push_back({xs[i], median_of(per_value[i])});
  }
  plot.series = {all, best, mid};
  return svg::render_svg(plot);
}

std::string best_points_table(const SweepPlan& plan, std::vector<const nlohmann::json*> ok, const std::string& metric) {
  std::erase_if(ok, [&](const nlohmann::json* r) {
    return !(*r)["metrics"].contains(metric) || !(*r)["metrics"][metric].is_number();
  });
  std::sort(ok.begin(), ok.end(), [&](const auto* a, const auto* b) {
    return (*a)["metrics"][metric].template get<double>() < (*b)["metrics"][metric].template get<double>();
  });
  if (ok.size() > 10) ok.resize(10);
  std::vector<std::string> columns;
  for (const auto& m : benchmark_metrics())
    for (const auto* r : ok)
      if ((*r)["metrics"].contains(m)) {
        columns.push_back(m);
        break;
      }
  std::string s = "<table>\n<tr><th>point</th>";
  for (const auto& a : plan.axes) s += "<th>" + html_escape(a.name) + "</th>";
  for (const auto& c : columns) s += "<th>" + html_escape(c) + "</th>";
  s += "</tr>\n";
  for (const auto* r : ok) {
    s += "<tr><td>" + std::to_string((*r)["point"].get<int>()) + "</td>";
    for (const auto& a : plan.axes)
      s += "<td>" + ((*r)["values"].contains(a.name) ? html_escape(display_value((*r)["values"][a.name])) : "") +
           "</td>";
    for (const auto& c : columns)
      s += "<td class=\"num\">" + ((*r)["metrics"].contains(c) ? html_escape(display_value((*r)["metrics"][c])) : "") +
           "</td>";
    s += "</tr>\n";
  }
  return s + "</table>\n";
}

std::string number_cell(double v) { return "<td class=\"num\">" + fmt::format("{:.4g}", v) + "</td>"; }

std::string settings_html(const SettingsTable& t) {
  std::string s = "<table>\n<tr>";
  for (const auto& a : t.axes) s += "<th>" + html_escape(a) + "</th>";
  s += "<th>points</th><th>failed</th><th>mean</th><th>median</th><th>worst</th><th>at or under 0.10</th></tr>\n";
  for (const auto& st : t.settings) {
    s += "<tr>";
    for (const auto& v : st.values) s += "<td>" + html_escape(v) + "</td>";
    s += fmt::format("<td class=\"num\">{}</td><td class=\"num\">{}</td>", st.points, st.failed);
    if (st.points > 0)
      s += number_cell(st.mean) + number_cell(st.median) + number_cell(st.worst) +
           fmt::format("<td class=\"num\">{}</td>", st.at_or_under_010);
    else
      s += "<td></td><td></td><td></td><td></td>";
    s += "</tr>\n";
  }
  return s + "</table>\n";
}

std::string cross_html(const CrossTable& t) {
  std::string s = "<table>\n<tr><th>" + html_escape(t.row_axis) + " \\ " + html_escape(t.column_axis) + "</th>";
  for (const auto& c : t.column_labels) s += "<th>" + html_escape(c) + "</th>";
  s += "</tr>\n";
  for (size_t i = 0; i < t.row_labels.size(); ++i) {
    s += "<tr><th>" + html_escape(t.row_labels[i]) + "</th>";
    for (const auto& cell : t.mean[i]) s += cell ? number_cell(*cell) : "<td></td>";
    s += "</tr>\n";
  }
  return s + "</table>\n";
}

// An MPI sweep: each rank's points and time, and the node computations the split cost.
std::string ranks_html(const SweepSummary& summary) {
  const int extra = summary.computed - summary.one_process_computations;
  std::string s = fmt::format(
      "<h2>Ranks</h2>\n<p>{} node computations over {} ranks, against {} for one process "
      "({:+d}: what splitting the points cost in sharing).</p>\n",
      summary.computed, summary.ranks.size(), summary.one_process_computations, extra);
  s += "<table>\n<tr><th>rank</th><th>host</th><th>points</th><th>batches</th><th>busy seconds</th>"
       "<th>node computations</th><th>shared or read</th></tr>\n";
  for (const auto& r : summary.ranks)
    s += fmt::format(
        "<tr><td>rank {}</td><td>{}</td><td class=\"num\">{}</td><td class=\"num\">{}</td>{}<td "
        "class=\"num\">{}</td><td class=\"num\">{}</td></tr>\n",
        r.rank, html_escape(r.host.empty() ? "never ready" : r.host), r.points, r.batches, number_cell(r.seconds),
        r.computed, r.reused);
  return s + "</table>\n";
}

}  // namespace

std::string report_metric(const std::vector<nlohmann::json>& rows, const std::string& chosen) {
  if (!chosen.empty()) return chosen;
  auto has_metrics = [](const nlohmann::json& r) {
    return r.value("status", "") == "ok" && r.contains("metrics") && r["metrics"].is_object();
  };
  for (const char* m : {"best_error", "mean_error"})
    for (const auto& r : rows)
      if (has_metrics(r) && r["metrics"].contains(m)) return m;
  for (const auto& r : rows)
    if (has_metrics(r))
      for (const auto& [k, v] : r["metrics"].items())
        if (v.is_number()) return k;
  return "";
}

std::string sweep_report_html(const SweepPlan& plan, const std::vector<nlohmann::json>& rows,
                              const SweepSummary& summary, const std::string& command_line,
                              const SweepReportChoices& choices) {
  std::vector<const nlohmann::json*> ok, failed;
  for (const auto& r : rows) (r["status"] == "ok" ? ok : failed).push_back(&r);
  std::string body = "<h1>Sweep of " + html_escape(plan.file) + "</h1>\n";
  body += fmt::format("<p>{} points: {} ok, {} failed, {} not finished; {} done in earlier runs. {:.2f} s.</p>\n",
                      summary.points, ok.size(), failed.size(), summary.unfinished, summary.resumed, summary.seconds);
  if (!command_line.empty()) body += "<pre>" + html_escape(command_line) + "</pre>\n";
  body += "<h2>Axes</h2>\n<table>\n<tr><th>axis</th><th>values</th></tr>\n";
  for (const auto& a : plan.axes) {
    std::string values;
    for (const auto& l : a.labels) values += (values.empty() ? "" : ", ") + l;
    body += "<tr><td>" + html_escape(a.name) + "</td><td>" + html_escape(values) + "</td></tr>\n";
  }
  body += "</table>\n";
  if (!summary.ranks.empty()) body += ranks_html(summary);
  std::string metric = report_metric(rows, choices.metric);
  if (std::none_of(ok.begin(), ok.end(), [&](const auto* r) { return (*r)["metrics"].contains(metric); })) {
    if (!metric.empty()) body += "<p>No finished point has the metric " + html_escape(metric) + ".</p>\n";
    metric.clear();
  }
  if (!metric.empty()) {
    body += "<h2>" + html_escape(metric) + " against each parameter</h2>\n<div class=\"plots\">\n";
    for (const auto& a : plan.axes) body += "<div>" + axis_plot(a, ok, metric) + "</div>\n";
    body += "</div>\n";
    const SettingsTable settings = settings_table(plan, rows, metric);
    const bool pairs = std::any_of(plan.axes.begin(), plan.axes.end(), [](const auto& a) { return a.name == "pairs"; });
    if (pairs && !settings.axes.empty())
      body += "<h2>" + html_escape(metric) + " per setting, over the pairs</h2>\n" + settings_html(settings);
    std::string rows_axis = choices.cross_rows, columns_axis = choices.cross_columns;
    if (rows_axis.empty() && settings.axes.size() >= 2) rows_axis = settings.axes[0], columns_axis = settings.axes[1];
    if (!rows_axis.empty()) {
      const CrossTable cross = cross_table(plan, rows, metric, rows_axis, columns_axis);
      body += "<h2>Mean " + html_escape(metric) + ", " + html_escape(rows_axis) + " by " + html_escape(columns_axis) +
              "</h2>\n" + cross_html(cross);
    }
    body += "<h2>Best points by " + html_escape(metric) + "</h2>\n" + best_points_table(plan, ok, metric);
  } else {
    body += "<p>No finished point has a metric to plot.</p>\n";
  }
  if (!failed.empty()) {
    body += "<h2>Failed points</h2>\n<table>\n<tr><th>point</th><th>error</th></tr>\n";
    for (size_t i = 0; i < failed.size() && i < 50; ++i)
      body += "<tr><td>" + std::to_string((*failed[i])["point"].get<int>()) + "</td><td>" +
              html_escape((*failed[i])["error"].get<std::string>()) + "</td></tr>\n";
    if (failed.size() > 50)
      body += fmt::format("<tr><td colspan=\"2\">and {} more (results.csv)</td></tr>\n", failed.size() - 50);
    body += "</table>\n";
  }
  return html_page("sweep of " + plan.file + " - isoring", body);
}

}  // namespace isoring::reports
