// The exact method (CGAL) against analytic geodesics; skipped when the build has no CGAL.
#include "algorithms/geodesic/distance_oracle.h"
#include "algorithms/geometry/primitives.h"

#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>

using namespace isoring;

namespace {

// Largest error of the distances from vertex `source` against `truth(p)`.
template <class Truth>
double max_error(const Surface& s, int source, Truth truth) {
  auto oracle = geodesic::make_exact_oracle(s);
  const int src[1] = {source};
  std::vector<double> d = oracle->from(src);
  double worst = 0;
  for (int v = 0; v < s.n_vertices(); ++v) worst = std::max(worst, std::abs(d[v] - truth(s.positions[v])));
  return worst;
}

}  // namespace

TEST_CASE("exact geodesics: Euclidean on a plane, great circles on a sphere, closer with refinement") {
  if (!geodesic::exact_available()) {
    MESSAGE("skipped: this build has no CGAL, so no exact method");
    return;
  }
  // On a flat mesh exact polyhedral geodesics are straight lines: equal to the Euclidean distance.
  const Surface grid = primitives::grid(21, 21, 2.0, 2.0);
  const int centre = 10 * 21 + 10;
  const Vec3 c = grid.positions[centre];
  CHECK(max_error(grid, centre, [&](const Vec3& p) { return (p - c).norm(); }) < 1e-9);

  // On a sphere the polyhedron's geodesics approach the great-circle distance as it is refined;
  // the error is that of the inscribed polyhedron, not of the method.
  auto sphere_error = [](int subdivisions) {
    const Surface s = primitives::icosphere(1.0, subdivisions);
    const Vec3 a = s.positions[0];
    return max_error(s, 0, [&](const Vec3& p) { return std::acos(std::clamp(a.dot(p), -1.0, 1.0)); });
  };
  const double coarse = sphere_error(2), fine = sphere_error(3);
  CHECK(coarse < 0.05);
  CHECK(fine < 0.015);
  CHECK_MESSAGE(fine < coarse, "refinement must bring the polyhedral distance closer to the sphere's");
}

TEST_CASE("exact geodesics: symmetric and within the triangle inequality") {
  if (!geodesic::exact_available()) {
    MESSAGE("skipped: this build has no CGAL, so no exact method");
    return;
  }
  const Surface s = primitives::irregular_disc(1.0, 8, 3);
  auto oracle = geodesic::make_exact_oracle(s);
  std::vector<std::vector<double>> d;
  for (int v = 0; v < s.n_vertices(); v += 13) {
    const int src[1] = {v};
    d.push_back(oracle->from(src));
  }
  std::vector<int> ids;
  for (int v = 0; v < s.n_vertices(); v += 13) ids.push_back(v);
  for (size_t i = 0; i < ids.size(); ++i)
    for (size_t j = 0; j < ids.size(); ++j) {
      CHECK(d[i][ids[j]] == doctest::Approx(d[j][ids[i]]).epsilon(1e-9));
      for (size_t k = 0; k < ids.size(); ++k) CHECK(d[i][ids[k]] <= d[i][ids[j]] + d[j][ids[k]] + 1e-9);
    }
}
