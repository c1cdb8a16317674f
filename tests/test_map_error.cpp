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
