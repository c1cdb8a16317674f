// Regions of a point map (algorithms/matching/map_regions): the commute-time embedding of the source's basis and
// the matches nearest to seeds spread over it.
#include "algorithms/spectral/laplace.h"
#include "algorithms/matching/map_regions.h"
#include "algorithms/geometry/primitives.h"
#include "node_runner.h"
#include "nodes/types.h"

#include <doctest/doctest.h>
#include <nlohmann/json.hpp>

#include <cmath>
#include <stdexcept>
#include <vector>

using namespace isoring;

namespace {

// Points 0, 1, ..., n - 1 on a line, one per row.
Eigen::MatrixXd line(int n) {
  Eigen::MatrixXd p(n, 1);
  for (int i = 0; i < n; ++i) p(i, 0) = i;
  return p;
}

std::vector<int> range(int first, int last) {
  std::vector<int> v;
  for (int i = first; i <= last; ++i) v.push_back(i);
  return v;
}

}  // namespace

TEST_CASE("map_regions::embedding leaves out the constant and scales each eigenfunction by 1 / sqrt(lambda)") {
  const Surface s = primitives::icosphere(1.0, 2);
  const auto basis = laplace::smallest_eigenpairs(s, 9);
  const std::vector<int> vertices = {0, 7, 30, 41};
  const Eigen::MatrixXd e = map_regions::embedding(basis.vectors, basis.eigenvalues, vertices, 20);
  REQUIRE(e.cols() == 8);  // 9 eigenpairs, the constant left out
  REQUIRE(e.rows() == 4);
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 8; ++c)
      CHECK(e(r, c) == doctest::Approx(basis.vectors(vertices[r], c + 1) / std::sqrt(basis.eigenvalues[c + 1])));
  // Fewer dimensions: the first non-constant ones.
  const Eigen::MatrixXd three = map_regions::embedding(basis.vectors, basis.eigenvalues, vertices, 3);
  CHECK(three.cols() == 3);
  CHECK((three - e.leftCols(3)).norm() == 0.0);
  // The sphere's first eigenspace (l = 1) holds the coordinate functions: whichever basis of it the
  // solver chose, the three-dimensional embedding is the sphere rotated and scaled, so embedded distances
  // are Euclidean distances times one constant.
  const Eigen::MatrixXd all = map_regions::embedding(basis.vectors, basis.eigenvalues, range(0, s.n_vertices() - 1), 3);
  const double ratio = (all.row(0) - all.row(1)).norm() / (s.positions[0] - s.positions[1]).norm();
  for (int i = 2; i < s.n_vertices(); i += 17) {
    const int j = (i * 7) % s.n_vertices();
    if (i == j) continue;
    CHECK((all.row(i) - all.row(j)).norm() / (s.positions[i] - s.positions[j]).norm() ==
          doctest::Approx(ratio).epsilon(0.02));
  }
}

TEST_CASE("map_regions::embedding leaves out every component's constant") {
  // Two spheres apart: eigenvalue 0 twice.
  const Surface two = primitives::two_copies(primitives::icosphere(1.0, 2), 5.0);
  const int n = two.n_vertices() / 2;
  const auto basis = laplace::smallest_eigenpairs(two, 6);
  CHECK(basis.eigenvalues[1] < 1e-6);
  CHECK(map_regions::embedding(basis.vectors, basis.eigenvalues, {0, n}, 20).cols() == 4);
}

TEST_CASE("map_regions::regions: seeds by farthest-point sampling, each region its nearest share") {
  map_regions::Options o;
  o.count = 2;
  o.fraction = 0.5;
  // The first seed is the row farthest from the centroid (4.5): 0, the lower of the tied ends; the
  // second is the farthest from it: 9.
  auto r = map_regions::regions(line(10), o);
  REQUIRE(r.size() == 2);
  CHECK(r[0] == range(0, 4));
  CHECK(r[1] == range(5, 9));
  // A third seed, 4 (tied with 5, at 4 from the seeds so far), and its five nearest, ties by index.
  o.count = 3;
  r = map_regions::regions(line(10), o);
  REQUIRE(r.size() == 3);
  CHECK(r[2] == range(2, 6));
  // Regions of every match are one region.
  o.fraction = 1.0;
  CHECK(map_regions::regions(line(10), o).size() == 1);
  // The share rounds up, and a region holds at least one match.
  o.count = 1;
  o.fraction = 0.01;
  r = map_regions::regions(line(10), o);
  REQUIRE(r.size() == 1);
  CHECK(r[0] == std::vector<int>{0});
  CHECK(map_regions::regions(Eigen::MatrixXd(0, 3), o).empty());
  CHECK(map_regions::regions(Eigen::MatrixXd(5, 0), o).empty());  // no dimensions: no distances
  o.count = 0;
  CHECK(map_regions::regions(line(10), o).empty());
}

TEST_CASE("map_regions refuses bad input") {
  map_regions::Options o;
  o.fraction = 0.0;
  CHECK_THROWS_AS(map_regions::regions(line(4), o), std::invalid_argument);
  o.fraction = 1.5;
  CHECK_THROWS_AS(map_regions::regions(line(4), o), std::invalid_argument);
  o.fraction = 0.5;
  o.count = -1;
  CHECK_THROWS_AS(map_regions::regions(line(4), o), std::invalid_argument);
  const Eigen::MatrixXd vectors = Eigen::MatrixXd::Ones(5, 3);
  CHECK_THROWS_AS(map_regions::embedding(vectors, Eigen::VectorXd::Ones(2), {0}, 3), std::invalid_argument);
  CHECK_THROWS_AS(map_regions::embedding(vectors, Eigen::VectorXd::Ones(3), {5}, 3), std::invalid_argument);
  CHECK_THROWS_AS(map_regions::embedding(vectors, Eigen::VectorXd::Ones(3), {0}, 0), std::invalid_argument);
}

TEST_CASE("zoomout node: each region of the first map is one more run, from k_start") {
  const std::string graph =
      testing::kSmallPairGraph + testing::kRefineAndBases +
      "  zoomout:  {type: zoomout, in: {hypotheses: refine.hypotheses, source: lap_src.basis, "
      "target: lap_tgt.basis}, params: {k_end: 30, step: 2, orientation: any, regions: 3, descriptor_start: false, "
      "flipped_starts: false, direction: either}}\n"
      "  zo_error: {type: error, in: {correspondences: zoomout.correspondences, geodesics: geo_tgt.geodesics}, "
      "params: {truth: identity}}\n";
  auto run = testing::run_snippet(graph);
  REQUIRE_MESSAGE(run.result.ok, run.result.error);
  const auto& metrics = run.metrics_of("zoomout");
  CHECK(metrics["zoomout_runs"].get<int>() == 3 + 3);  // the map as given from 3 first sizes, each region once
  CHECK(run.output<Metrics>("zo_error", "metrics")->values["best_error"].get<double>() < 0.03);
  // Without regions only the map as given runs.
  auto none = testing::run_snippet(graph, {"zoomout.regions=0"});
  REQUIRE_MESSAGE(none.result.ok, none.result.error);
  CHECK(none.metrics_of("zoomout")["zoomout_runs"].get<int>() == 3);
  CHECK(none.metrics_of("zoomout")["zoomout_region"].get<int>() == 0);
  // Out-of-range params are refused when the graph loads, naming the param.
  for (const std::string bad :
       {"zoomout.regions=-1", "zoomout.regions=33", "zoomout.region_fraction=0", "zoomout.region_fraction=1.5"}) {
    try {
      testing::run_snippet(graph, {bad});
      FAIL("accepted " << bad);
    } catch (const std::exception& e) {
      CHECK_MESSAGE(std::string(e.what()).find(bad.substr(8, bad.find('=') - 8)) != std::string::npos, e.what());
    }
  }
}
