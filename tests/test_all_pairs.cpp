// The all-pairs distance map and the vicinities read off it (algorithms/geodesic/all_pairs.h).
#include "algorithms/geodesic/all_pairs.h"
#include "algorithms/geometry/primitives.h"

#include <doctest/doctest.h>

#include <cmath>
#include <stdexcept>

using namespace isoring;

TEST_CASE("all_pairs::compute: a symmetric map with zero diagonal, and each vicinity holds what the map puts within") {
  const Surface s = primitives::irregular_disc(1.0, 5, 2);
  const auto oracle = geodesic::make_propagation_oracle(s, geodesic::Method::fmm);
  const int n = s.n_vertices();
  const double radius = 0.4;
  const auto r = all_pairs::compute(*oracle, s, {radius});
  REQUIRE(r.map.size() == static_cast<size_t>(n) * n);
  for (int i = 0; i < n; ++i) {
    CHECK(r.map[static_cast<size_t>(i) * n + i] == 0.0f);
    for (int j = 0; j < i; ++j) CHECK(r.map[static_cast<size_t>(i) * n + j] == r.map[static_cast<size_t>(j) * n + i]);
  }
  REQUIRE(r.balls.rows() == n);
  for (int v = 0; v < n; ++v) {
    int within = 0, listed = 0;
    for (int w = 0; w < n; ++w) within += r.map[static_cast<size_t>(v) * n + w] <= radius;
    for (const auto& q : r.balls.row(v)) listed += q.distance <= radius;
    CHECK(listed == within);  // the others in the row are the front just outside
  }
  // No radius: the map alone.
  CHECK(all_pairs::compute(*oracle, s, {}).balls.empty());
  // A stop asked for ends it.
  CHECK_THROWS_AS(all_pairs::compute(*oracle, s, {}, [] { throw std::runtime_error("stop"); }), std::runtime_error);
}
