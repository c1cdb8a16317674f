#include "algorithms/descriptor/vicinity_area.h"

#include <oneapi/tbb/enumerable_thread_specific.h>
#include <oneapi/tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <numbers>

namespace isoring::descriptor {

std::vector<double> ring_radii(double base_radius, int rings, Spacing spacing) {
  std::vector<double> radii(rings);
  for (int d = 1; d <= rings; ++d) {
    if (rings == 1) {
      radii[0] = base_radius;
    } else if (spacing == Spacing::linear) {
      radii[d - 1] = base_radius * d / rings;
    } else {
      radii[d - 1] = base_radius * std::pow(1.0 / rings, static_cast<double>(rings - d) / (rings - 1));
    }
  }
  radii.back() = base_radius;  // exact, whatever pow rounds to
  return radii;
}

double inside_fraction(double d0, double d1, double d2, double rho) {
  double d[3] = {d0, d1, d2};
  std::sort(d, d + 3);
  if (d[2] <= rho) return 1.0;
  if (d[0] > rho) return 0.0;
  if (d[1] > rho) {
    // One corner inside: a small triangle cut off along its two edges.
    return (rho - d[0]) / (d[1] - d[0]) * ((rho - d[0]) / (d[2] - d[0]));
  }
  // Two corners inside: everything but the small triangle at the far corner.
  return 1.0 - (d[2] - rho) / (d[2] - d[0]) * ((d[2] - rho) / (d[2] - d[1]));
}

Eigen::VectorXd vicinity_area_at(const Surface& s, std::span<const geodesic::Reached> ball, const Options& options,
                                 std::vector<double>& distance) {
  const int rings = static_cast<int>(options.radii.size());
  const double outer = options.radii.back();
  Eigen::VectorXd area = Eigen::VectorXd::Zero(rings);
  for (const auto& r : ball) distance[r.vertex] = r.distance;
  for (const auto& r : ball) {
    if (r.distance > outer) continue;
    const int u = r.vertex;
    for (int k = s.vertex_faces.begin(u); k < s.vertex_faces.end(u); ++k) {
      const int f = s.vertex_faces.items[k];
      const Face& t = s.faces[f];
      // Count each face once: from its first corner that lies inside the outer ring.
      int first = -1;
      for (int c = 0; c < 3 && first < 0; ++c)
        if (distance[t[c]] <= outer) first = t[c];
      if (first != u) continue;
      const double d0 = distance[t[0]], d1 = distance[t[1]], d2 = distance[t[2]];
      const double dmax = std::max({d0, d1, d2});
      for (int ring = rings - 1; ring >= 0; --ring) {
        const double rho = options.radii[ring];
        if (options.area == Area::whole) {
          if (dmax > rho) break;  // inner rings are smaller still
          area[ring] += s.face_areas[f];
        } else {
          const double fraction = inside_fraction(d0, d1, d2, rho);
          if (fraction <= 0.0) break;
          area[ring] += fraction * s.face_areas[f];
        }
      }
    }
  }
  for (const auto& r : ball) distance[r.vertex] = std::numeric_limits<double>::infinity();
  for (int ring = 0; ring < rings; ++ring) area[ring] /= std::numbers::pi * options.radii[ring] * options.radii[ring];
  return area;
}

Eigen::MatrixXd vicinity_areas(const Surface& s, const geodesic::Balls& balls, const Options& options) {
  const int n = s.n_vertices();
  Eigen::MatrixXd scores(balls.rows(), static_cast<int>(options.radii.size()));
  tbb::enumerable_thread_specific<std::vector<double>> scratch(
      [n] { return std::vector<double>(n, std::numeric_limits<double>::infinity()); });
  tbb::parallel_for(0, balls.rows(),
                    [&](int r) { scores.row(r) = vicinity_area_at(s, balls.row(r), options, scratch.local()); });
  return scores;
}

}  // namespace isoring::descriptor
