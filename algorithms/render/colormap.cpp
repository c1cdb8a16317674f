#include "algorithms/render/colormap.h"

#include <algorithm>
#include <array>
#include <cmath>

namespace isoring::colormap {

Colour viridis(double t) {
  // Viridis sampled at 9 even stops; linear in between is indistinguishable at picture sizes.
  static constexpr std::array<std::array<float, 3>, 9> stops{{{0.267f, 0.005f, 0.329f},
                                                              {0.283f, 0.141f, 0.458f},
                                                              {0.254f, 0.265f, 0.530f},
                                                              {0.207f, 0.372f, 0.553f},
                                                              {0.164f, 0.471f, 0.558f},
                                                              {0.128f, 0.567f, 0.551f},
                                                              {0.135f, 0.659f, 0.518f},
                                                              {0.478f, 0.821f, 0.318f},
                                                              {0.993f, 0.906f, 0.144f}}};
  if (!std::isfinite(t)) t = 0;
  const double x = std::clamp(t, 0.0, 1.0) * (stops.size() - 1);
  const size_t i = std::min(static_cast<size_t>(x), stops.size() - 2);
  const float f = static_cast<float>(x - i);
  Colour a(stops[i][0], stops[i][1], stops[i][2]), b(stops[i + 1][0], stops[i + 1][1], stops[i + 1][2]);
  return (1 - f) * a + f * b;
}

Colour hsv(double hue, double saturation, double value) {
  const double h = (hue - std::floor(hue)) * 6.0;
  const int sector = static_cast<int>(h) % 6;
  const double f = h - std::floor(h);
  const float v = static_cast<float>(value);
  const float p = static_cast<float>(value * (1 - saturation));
  const float q = static_cast<float>(value * (1 - saturation * f));
  const float u = static_cast<float>(value * (1 - saturation * (1 - f)));
  switch (sector) {
    case 0:
      return {v, u, p};
    case 1:
      return {q, v, p};
    case 2:
      return {p, v, u};
    case 3:
      return {p, q, v};
    case 4:
      return {u, p, v};
    default:
      return {v, p, q};
  }
}

}  // namespace isoring::colormap
