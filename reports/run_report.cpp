#include "reports/run_report.h"

#include "reports/html.h"
#include "reports/match_viewer.h"
#include "reports/svg_plot.h"

#include <fmt/format.h>

#include <fstream>
#include <set>
#include <sstream>

namespace isoring::reports {

using engine::benchmark_metrics;
using engine::RunReport;
using engine::RunResult;
using engine::to_string;

namespace {

bool ends_with(const std::string& s, const std::string& tail) {
  return s.size() >= tail.size() && s.compare(s.size() - tail.size(), tail.size(), tail) == 0;
}

// A file a node wrote; empty when it is gone (the report still renders, saying so).
std::string read_file(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return {};
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

std::string metrics_table(const nlohmann::json& metrics) {
  std::vector<std::string> keys;
  std::set<std::string> seen;
  for (const auto& k : benchmark_metrics())
    if (metrics.contains(k)) keys.push_back(k), seen.insert(k);
  for (const auto& [k, v] : metrics.items())
    if (!seen.count(k) && !v.is_structured()) keys.push_back(k);
  std::string s = "<table>\n<tr><th>metric</th><th>value</th></tr>\n";
  for (const auto& k : keys)
    s += "<tr><td>" + html_escape(k) + "</td><td class=\"num\">" + html_escape(display_value(metrics[k])) +
         "</td></tr>\n";
  return s + "</table>\n";
}

// The error nodes' cumulative curves ("curve", or "NODE.curve" when there are several).
std::string curve_plot(const nlohmann::json& metrics) {
  svg::Plot plot;
  plot.title = "Cumulative error";
  plot.x_label = "geodesic error / sqrt(target area)";
  plot.y_label = "% of matches within";
  plot.y_min = 0;
  plot.y_max = 100;
  for (const auto& [k, v] : metrics.items()) {
    if (!(k == "curve" || ends_with(k, ".curve")) || !v.is_array() || v.empty()) continue;
    svg::Series series;
    series.name = k == "curve" ? "best of direct and flipped truth" : k.substr(0, k.size() - 6);
    series.markers = true;
    for (const auto& p : v)  // any node may report a "curve": take only points of the error node's form
      if (p.is_object() && p.contains("threshold") && p.contains("fraction") && p["threshold"].is_number() &&
          p["fraction"].is_number())
        series.points.push_back({p["threshold"].get<double>(), 100 * p["fraction"].get<double>()});
    if (series.points.empty()) continue;
    plot.series.push_back(std::move(series));
  }
  return plot.series.empty() ? "" : svg::render_svg(plot);
}

std::string nodes_table(const RunResult& result) {
  std::string s =
      "<table>\n<tr><th>node</th><th>type</th><th>status</th><th>seconds</th><th>files</th><th>error</th></tr>\n";
  for (const auto& r : result.nodes) {
    std::string files;
    for (const auto& f : r.files) files += (files.empty() ? "" : ", ") + f;
    s +=
        fmt::format("<tr><td>{}</td><td>{}</td><td>{}{}</td><td class=\"num\">{:.3f}</td><td>{}</td><td>{}</td></tr>\n",
                    html_escape(r.id), html_escape(r.type), html_escape(to_string(r.status)),
                    r.reused.empty() ? "" : " (" + html_escape(r.reused) + " cache)", r.seconds, html_escape(files),
                    html_escape(r.error));
  }
  return s + "</table>\n";
}

}  // namespace

std::string run_report_html(const RunReport& report) {
  const RunResult& result = *report.result;
  std::string body = "<h1>" + html_escape(report.graph_name) + "</h1>\n";
  if (!report.description.empty()) body += "<p class=\"sub\">" + html_escape(report.description) + "</p>\n";
  body += result.ok ? fmt::format("<p>Finished in {:.2f} s.</p>\n", result.seconds)
                    : "<p class=\"failed\">Failed: " + html_escape(result.error) + "</p>\n";
  if (!report.command_line.empty()) body += "<pre>" + html_escape(report.command_line) + "</pre>\n";

  std::string pictures, views, script;
  int view_count = 0;
  for (const auto& r : result.nodes)
    for (const auto& f : r.files) {
      const std::string caption =
          html_escape(f) + " &mdash; node " + html_escape(r.id) + " (" + html_escape(r.type) + ")";
      if (ends_with(f, ".png")) {
        const std::string png = read_file(report.dir / f);
        pictures += png.empty() ? "<p class=\"failed\">" + html_escape(f) + " is missing from the run folder</p>\n"
                                : "<figure><img alt=\"" + html_escape(f) + "\" src=\"data:image/png;base64," +
                                      base64(png) + "\"><figcaption>" + caption + "</figcaption></figure>\n";
      } else if (ends_with(f, ".view.json")) {
        const std::string scene = read_file(report.dir / f);
        if (scene.empty()) continue;
        views += match_viewer_html("scene-" + std::to_string(view_count++), scene) + "<p class=\"sub\">" + caption +
                 ". Drag to turn, scroll to zoom.</p>\n";
      }
    }
  if (!pictures.empty()) body += "<h2>Pictures</h2>\n" + pictures;
  body += "<h2>Metrics</h2>\n<div class=\"plots\">\n<div>" + metrics_table(result.metrics) + "</div>\n";
  body += "<div>" + curve_plot(result.metrics) + "</div>\n</div>\n";
  if (!views.empty()) {
    body += "<h2>Interactive view</h2>\n" + views;
    script = match_viewer_script();
  }
  body += "<h2>Nodes</h2>\n" + nodes_table(result);
  return html_page(report.graph_name + " - isoring run", body, script);
}

}  // namespace isoring::reports
