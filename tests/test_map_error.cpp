// A map's error against ground truth (algorithms/evaluation/map_error.h), without the engine.
#include "algorithms/evaluation/map_error.h"
#include "algorithms/geometry/primitives.h"
#include "engine/executor.h"

#include <doctest/doctest.h>

#include <cmath>
#include <string>

using namespace isoring;

namespace {

struct Grid {
  Surface surface = primitives::grid(8, 8, 1.0, 1.0);
  std::unique_ptr<geodesic::DistanceOracle> oracle =
      geodesic::make_propagation_oracle(surface, geodesic::Method::dijkstra);
  map_error::Target target() const {
    map_error::Target t;
    t.surface = &surface;
    t.area = surface.area;
    t.oracle = oracle.get();
    t.distance = [this](int a, int b) { return oracle->between(a, b); };
    t.vertex_of_file = map_error::vertex_of_file(surface.n_vertices(), {}, nullptr);
    return t;
  }
};

ground_truth::Map identity(int n) {
  ground_truth::Map m;
  for (int v = 0; v < n; ++v) m.target_of.push_back(v);
  return m;
}

}  // namespace

TEST_CASE("map_error::evaluate: the identity scored against itself has no error, a shifted map the shift") {
  const Grid g;
  const int n = g.surface.n_vertices();
  std::vector<VertexPair> same, shifted;
  for (int v = 0; v + 1 < n; v += 3) {
    same.push_back({v, v});
    shifted.push_back({v, v + 1});
  }
  const auto exact = map_error::evaluate(same, {}, identity(n), {}, g.target(), {});
  CHECK(exact.direct.mean == 0.0);
  CHECK(exact.with_truth == static_cast<int>(same.size()));
  CHECK(exact.share_within(0.0) == 1.0);
  CHECK_FALSE(exact.best_is_flipped);
  CHECK(std::isnan(exact.flipped.mean));  // no flipped truth

  // Against the identity and against the shift itself as the flipped truth: the flipped one wins, with 0.
  ground_truth::Map shift = identity(n);
  for (int v = 0; v + 1 < n; ++v) shift.target_of[v] = v + 1;
  const auto r = map_error::evaluate(shifted, {}, identity(n), shift, g.target(), {});
  CHECK(r.direct.mean > 0);
  CHECK(r.best_is_flipped);
  CHECK(r.flipped.mean == 0.0);
  CHECK(r.best.size() == shifted.size());
  CHECK(r.scale == doctest::Approx(1.0));  // a unit square
}

TEST_CASE("map_error::vertex_of_file: the identity for a mesh that is its file, removed vertices to a kept one") {
  const Surface file = primitives::grid(4, 4, 1.0, 1.0);
  CHECK(map_error::vertex_of_file(3, {}, nullptr) == std::vector<int>{0, 1, 2});
  // Vertices 0 and 5 kept (as mesh vertices 0 and 1); every other file vertex goes to one of them.
  const auto of = map_error::vertex_of_file(2, {0, 5}, &file);
  REQUIRE(of.size() == static_cast<size_t>(file.n_vertices()));
  CHECK(of[0] == 0);
  CHECK(of[5] == 1);
  for (int v : of) CHECK((v == 0 || v == 1));
}

TEST_CASE("the benchmark columns of the engine's tables are the evaluation's, in its order") {
  std::vector<std::string> names;
  for (const auto& m : map_error::benchmark_columns()) names.push_back(m.name);
  CHECK(engine::benchmark_metrics() == names);
  CHECK(names.front() == "n_matches");
  CHECK(names[1] == "best_error");
}

TEST_CASE("map_error::evaluate: the worse side bounded leaves the best error, its side and the hit rates as measured") {
  const Grid g;
  const int n = g.surface.n_vertices();
  const int side = static_cast<int>(std::lround(std::sqrt(n)));
  REQUIRE(side * side == n);
  // Flipped truth: the grid mirrored left to right, far from a map near the identity.
  ground_truth::Map mirror = identity(n);
  for (int v = 0; v < n; ++v) mirror.target_of[v] = (v / side) * side + (side - 1 - v % side);
  std::vector<VertexPair> near_identity;
  for (int v = 0; v < n; v += 2) near_identity.push_back({v, v % side + 1 < side ? v + 1 : v});
  map_error::Options exact, bounded;
  bounded.bound_worse_side = true;
  const auto e = map_error::evaluate(near_identity, {}, identity(n), mirror, g.target(), exact);
  const auto b = map_error::evaluate(near_identity, {}, identity(n), mirror, g.target(), bounded);
  CHECK_FALSE(e.best_is_flipped);
  CHECK(b.best_is_flipped == e.best_is_flipped);
  CHECK(b.direct.errors == e.direct.errors);
  CHECK(b.best == e.best);
  CHECK(b.share_within(0.1) == e.share_within(0.1));
  CHECK(b.direct.estimated == 0);
  CHECK(e.flipped.estimated == 0);
  // Every flipped error is the middle of its bounds: an estimate of the farther side, known to be farther.
  CHECK(b.flipped.estimated == static_cast<int>(near_identity.size()));
  CHECK(b.flipped.mean > b.direct.mean);
  CHECK(std::abs(b.flipped.mean - e.flipped.mean) < 0.5 * e.flipped.mean);

  // A map halfway between the two truths: the bounds cannot rule out either side, so both are measured.
  std::vector<VertexPair> between;
  for (int v = 0; v < n; ++v)
    if (v % side == side / 2) between.push_back({v, v});
  const auto tie = map_error::evaluate(between, {}, identity(n), mirror, g.target(), bounded);
  const auto tie_exact = map_error::evaluate(between, {}, identity(n), mirror, g.target(), exact);
  CHECK(tie.direct.estimated + tie.flipped.estimated == 0);
  CHECK(tie.flipped.errors == tie_exact.flipped.errors);
  CHECK(tie.direct.errors == tie_exact.direct.errors);

  // Landmarks handed in (shared by several evaluations) give the same as those made inside.
  map_error::Target shared = g.target();
  const auto landmarks = pair_distances::make_landmarks(*g.oracle, g.surface.positions, map_error::kLandmarks);
  shared.landmarks = [&]() -> const pair_distances::Landmarks& { return landmarks; };
  const auto s = map_error::evaluate(near_identity, {}, identity(n), mirror, shared, bounded);
  CHECK(s.flipped.errors == b.flipped.errors);
}

TEST_CASE("map_error::evaluate: a true image in no face is not scored, a match into another component is a miss") {
  // Two unit squares side by side but apart (two components), and one vertex in no face.
  const Surface left = primitives::grid(4, 4, 1.0, 1.0);
  std::vector<Vec3> positions = left.positions;
  std::vector<Face> faces = left.faces;
  const int n = left.n_vertices();
  for (const Vec3& p : left.positions) positions.push_back(p + Vec3(3.0, 0.0, 0.0));
  for (const Face& f : left.faces) faces.push_back({f[0] + n, f[1] + n, f[2] + n});
  positions.push_back(Vec3(1.5, 0.5, 0.0));
  const int stray = 2 * n;
  struct Two {
    Surface surface;
    std::unique_ptr<geodesic::DistanceOracle> oracle;
  } two{Surface::build(positions, faces), nullptr};
  two.oracle = geodesic::make_propagation_oracle(two.surface, geodesic::Method::dijkstra);
  map_error::Target t;
  t.surface = &two.surface;
  t.area = two.surface.area;
  t.oracle = two.oracle.get();
  t.distance = [&](int a, int b) { return two.oracle->between(a, b); };
  t.vertex_of_file = map_error::vertex_of_file(two.surface.n_vertices(), {}, nullptr);

  // Vertex 0 to itself (0 error), vertex 1 into the other square (no path), the stray to itself.
  const std::vector<VertexPair> matches = {{0, 0}, {1, n + 1}, {stray, stray}};
  for (const bool bounded : {false, true}) {
    CAPTURE(bounded);
    map_error::Options o;
    if (bounded) o.exact_within = 0.1;
    const auto r = map_error::evaluate(matches, {}, identity(two.surface.n_vertices()), {}, t, o);
    CHECK(r.with_truth == 2);   // the stray's true image lies in no face: no ground truth on the surface
    CHECK(r.unreachable == 1);  // vertex 1's image: no path to its true image
    CHECK(r.direct.mean == 0.0);
    CHECK(r.share_within(0.25) == 0.5);  // the unreachable match is a miss
    CHECK(std::isinf(r.best[1]));
    CHECK(std::isnan(r.best[2]));
  }
}
