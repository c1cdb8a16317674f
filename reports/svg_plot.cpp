#include "reports/svg_plot.h"

#include "reports/html.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>

namespace isoring::reports::svg {

namespace {

const char* kPalette[] = {"#1f77b4", "#d62728", "#2ca02c", "#ff7f0e", "#9467bd", "#8c564b", "#e377c2", "#7f7f7f"};

double nice(double x, bool round) {
  const double e = std::floor(std::log10(x)), f = x / std::pow(10, e);
  double n;
  if (round)
    n = f < 1.5 ? 1 : f < 3 ? 2 : f < 7 ? 5 : 10;
  else
    n = f <= 1 ? 1 : f <= 2 ? 2 : f <= 5 ? 5 : 10;
  return n * std::pow(10, e);
}

std::string tick_label(double v) {
  if (std::abs(v) < 1e-12) return "0";
  return fmt::format("{:.4g}", v);
}

}  // namespace

std::vector<double> nice_ticks(double lo, double hi, int count) {
  if (!(hi > lo)) return {lo};
  const double step = nice(nice(hi - lo, false) / std::max(1, count - 1), true);
  std::vector<double> ticks;
  // Multiples of the step, each computed afresh so rounding does not add up.
  for (long k = static_cast<long>(std::ceil(lo / step - 1e-9)); k * step <= hi + 1e-9 * step; ++k)
    ticks.push_back(k * step);
  return ticks;
}

std::string render_svg(const Plot& plot) {
  const double left = 64, right = 16, top = plot.title.empty() ? 14 : 34, bottom = 66;  // x label, then the legend
  const double w = plot.width - left - right, h = plot.height - top - bottom;
  const bool categorical = !plot.x_categories.empty();
  auto fx = [&](double x) { return plot.log_x ? std::log10(x) : x; };
  double x_lo = std::numeric_limits<double>::infinity(), x_hi = -x_lo, y_lo = x_lo, y_hi = -x_lo;
  for (const auto& s : plot.series)
    for (const auto& [x, y] : s.points) {
      if (!std::isfinite(x) || !std::isfinite(y) || (plot.log_x && x <= 0)) continue;
      x_lo = std::min(x_lo, fx(x)), x_hi = std::max(x_hi, fx(x));
      y_lo = std::min(y_lo, y), y_hi = std::max(y_hi, y);
    }
  if (categorical) x_lo = -0.5, x_hi = plot.x_categories.size() - 0.5;
  if (!std::isfinite(x_lo)) x_lo = 0, x_hi = 1;
  if (!std::isfinite(y_lo)) y_lo = 0, y_hi = 1;
  if (plot.y_min) y_lo = *plot.y_min;
  if (plot.y_max) y_hi = *plot.y_max;
  if (x_hi - x_lo < 1e-12) x_lo -= 0.5, x_hi += 0.5;
  if (y_hi - y_lo < 1e-12) y_lo -= 0.5, y_hi += 0.5;
  if (!categorical) {  // a little room so markers at the ends show whole
    const double pad = 0.03 * (x_hi - x_lo);
    x_lo -= pad, x_hi += pad;
  }
  if (!plot.y_min || !plot.y_max) {
    const double pad = 0.05 * (y_hi - y_lo);
    if (!plot.y_min) y_lo -= pad;
    if (!plot.y_max) y_hi += pad;
  }
  auto px = [&](double x) { return left + (fx(x) - x_lo) / (x_hi - x_lo) * w; };
  auto py = [&](double y) { return top + (1 - (y - y_lo) / (y_hi - y_lo)) * h; };

  std::string s = fmt::format(
      "<svg xmlns=\"http://www.w3.org/2000/svg\" class=\"plot\" width=\"{}\" height=\"{}\" viewBox=\"0 0 {} {}\" "
      "font-family=\"sans-serif\" font-size=\"11\">\n",
      plot.width, plot.height, plot.width, plot.height);
  if (!plot.title.empty())
    s += fmt::format("<text x=\"{}\" y=\"18\" text-anchor=\"middle\" font-size=\"13\" font-weight=\"bold\">{}</text>\n",
                     left + w / 2, html_escape(plot.title));
  s += fmt::format("<rect x=\"{}\" y=\"{}\" width=\"{}\" height=\"{}\" fill=\"none\" stroke=\"#999\"/>\n", left, top, w,
                   h);
  // y ticks and grid.
  for (double t : nice_ticks(y_lo, y_hi, 6)) {
    if (t < y_lo || t > y_hi) continue;
    s += fmt::format(
        "<line x1=\"{:.1f}\" x2=\"{:.1f}\" y1=\"{:.1f}\" y2=\"{:.1f}\" stroke=\"#e4e4e4\"/>"
        "<text x=\"{:.1f}\" y=\"{:.1f}\" text-anchor=\"end\">{}</text>\n",
        left, left + w, py(t), py(t), left - 5, py(t) + 4, tick_label(t));
  }
  // x ticks: categories, decades or round numbers.
  if (categorical) {
    const size_t every = std::max<size_t>(1, plot.x_categories.size() / 12);
    for (size_t i = 0; i < plot.x_categories.size(); i += every) {
      std::string label = plot.x_categories[i];
      if (label.size() > 18) label = label.substr(0, 17) + "…";
      s += fmt::format("<text x=\"{:.1f}\" y=\"{:.1f}\" text-anchor=\"middle\">{}</text>\n", px(static_cast<double>(i)),
                       top + h + 16, html_escape(label));
    }
  } else {
    std::vector<double> ticks = nice_ticks(x_lo, x_hi, 7);
    for (double t : ticks) {
      if (t < x_lo || t > x_hi) continue;
      const double x = left + (t - x_lo) / (x_hi - x_lo) * w;
      s += fmt::format(
          "<line x1=\"{:.1f}\" x2=\"{:.1f}\" y1=\"{:.1f}\" y2=\"{:.1f}\" stroke=\"#e4e4e4\"/>"
          "<text x=\"{:.1f}\" y=\"{:.1f}\" text-anchor=\"middle\">{}</text>\n",
          x, x, top, top + h, x, top + h + 16, tick_label(plot.log_x ? std::pow(10, t) : t));
    }
  }
  s += fmt::format("<text x=\"{}\" y=\"{}\" text-anchor=\"middle\">{}</text>\n", left + w / 2, top + h + 32,
                   html_escape(plot.x_label));
  s += fmt::format("<text transform=\"translate(14 {}) rotate(-90)\" text-anchor=\"middle\">{}</text>\n", top + h / 2,
                   html_escape(plot.y_label));
  double legend_x = left;
  for (size_t k = 0; k < plot.series.size(); ++k) {
    const Series& ser = plot.series[k];
    const std::string colour = ser.colour.empty() ? kPalette[k % std::size(kPalette)] : ser.colour;
    std::string path;
    for (const auto& [x, y] : ser.points) {
      if (!std::isfinite(x) || !std::isfinite(y) || (plot.log_x && x <= 0)) continue;
      path += fmt::format("{}{:.1f},{:.1f}", path.empty() ? "" : " ", px(x), py(y));
      if (ser.markers)
        s += fmt::format("<circle cx=\"{:.1f}\" cy=\"{:.1f}\" r=\"2.6\" fill=\"{}\" fill-opacity=\"0.55\"/>", px(x),
                         py(y), colour);
    }
    if (ser.line && !path.empty())
      s += fmt::format("\n<polyline points=\"{}\" fill=\"none\" stroke=\"{}\" stroke-width=\"1.8\"/>", path, colour);
    // The legend runs in a row under the plot, where it hides no point.
    s += fmt::format(
        "\n<rect x=\"{:.1f}\" y=\"{:.1f}\" width=\"10\" height=\"10\" fill=\"{}\"/><text x=\"{:.1f}\" "
        "y=\"{:.1f}\">{}</text>\n",
        legend_x, plot.height - 16.0, colour, legend_x + 14, plot.height - 7.0, html_escape(ser.name));
    legend_x += 30 + 6.5 * ser.name.size();
  }
  s += "</svg>\n";
  return s;
}

}  // namespace isoring::reports::svg
