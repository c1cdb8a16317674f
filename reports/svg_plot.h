// Line and scatter plots as inline SVG, for the self-contained HTML reports (no script, no fonts to
// fetch): axes with round-number ticks, a legend, optional categorical or logarithmic x.
#pragma once

#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace isoring::reports::svg {

struct Series {
  std::string name;
  std::vector<std::pair<double, double>> points;  // (x, y); non-finite points are left out
  bool line = true;                               // join the points in order
  bool markers = false;                           // draw a dot at each point
  std::string colour;                             // CSS colour; empty picks from the palette
};

struct Plot {
  std::string title, x_label, y_label;
  std::vector<Series> series;
  std::vector<std::string> x_categories;  // when set, x values are indices into these labels
  bool log_x = false;                     // x values must then be positive
  std::optional<double> y_min, y_max;     // fixed y range; otherwise fitted
  int width = 560, height = 340;
};

std::string render_svg(const Plot& plot);

// Round tick values covering [lo, hi], about `count` of them (Heckbert's nice numbers).
std::vector<double> nice_ticks(double lo, double hi, int count);

}  // namespace isoring::reports::svg
