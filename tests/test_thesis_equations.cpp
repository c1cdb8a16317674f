// The thesis's own equations on inputs small enough to work by hand: the affinity matrix (eq. 5.4 on
// the diagonal, eq. 5.7 off it, combined as eq. 5.11, and the conflict rule), non-maximum suppression
// on two bumps (Algorithm 1), and geodesic trilateration where placement is exact.
#include "algorithms/descriptor/nms.h"
#include "algorithms/matching/affinity.h"
#include "algorithms/matching/trilateration.h"

#include <doctest/doctest.h>

#include <cmath>

using namespace isoring;

namespace {

// Two source and two target features with two rings each, a geodesic distance of 2 between the source
// features and 2.1 between the target ones. Candidates are sorted by (source, target):
// 0 = (0,0), 1 = (0,1), 2 = (1,0), 3 = (1,1).
struct TwoByTwo {
  Eigen::MatrixXd ss{{0.5, 1.0}, {0.2, 0.4}};
  Eigen::MatrixXd ts{{0.5, 0.9}, {0.3, 0.4}};
  Eigen::MatrixXd sd{{0, 2.0}, {2.0, 0}};
  Eigen::MatrixXd td{{0, 2.1}, {2.1, 0}};
};

double entry(const Eigen::SparseMatrix<double>& m, int p, int q) { return m.coeff(p, q); }

}  // namespace

TEST_CASE("eq. 5.4: the first-order affinity is exp(-|r_i - r_a|^2 / (2 sd1^2)) of the ring scores") {
  const TwoByTwo f;
  // |(0.5, 1.0) - (0.5, 0.9)|^2 = 0.01, and 2 sd1^2 = 0.02.
  CHECK(affinity::first_order(f.ss.row(0), f.ts.row(0), 0.1) == doctest::Approx(std::exp(-0.5)));
  // |(0.5, 1.0) - (0.3, 0.4)|^2 = 0.04 + 0.36.
  CHECK(affinity::first_order(f.ss.row(0), f.ts.row(1), 0.1) == doctest::Approx(std::exp(-20.0)));
  CHECK(affinity::first_order(f.ss.row(1), f.ts.row(1), 0.1) == doctest::Approx(std::exp(-0.5)));
  CHECK(affinity::first_order(f.ss.row(1), f.ts.row(1), 1e9) == doctest::Approx(1.0));  // no tolerance
}

TEST_CASE("eq. 5.7 and 5.11: second order off the diagonal, first order on it, conflicts are zero") {
  const TwoByTwo f;
  affinity::Options o;
  o.order = affinity::Order::both;
  o.sd1 = 0.1;
  o.sd2 = 0.1;
  o.tolerance = affinity::Tolerance::absolute;
  o.cutoff = 1e-3;
  const auto r = affinity::build(f.ss, f.ts, f.sd, f.td, o);
  REQUIRE(r.candidates.size() == 4);
  CHECK(r.candidates[1].source == 0);
  CHECK(r.candidates[1].target == 1);
  // Diagonal: eq. 5.4.
  CHECK(entry(r.matrix, 0, 0) == doctest::Approx(std::exp(-0.5)));
  CHECK(entry(r.matrix, 3, 3) == doctest::Approx(std::exp(-0.5)));
  // exp(-17) and exp(-20) are first-order terms, kept on the diagonal whatever the cutoff (which is
  // for the second-order terms).
  CHECK(entry(r.matrix, 1, 1) == doctest::Approx(std::exp(-20.0)));
  // Off the diagonal, eq. 5.7: (0,0) with (1,1) compares D_S(0,1) = 2 with D_T(0,1) = 2.1:
  // exp(-(0.1)^2 / (2 * 0.1^2)) = exp(-0.5). So does (0,1) with (1,0).
  CHECK(entry(r.matrix, 0, 3) == doctest::Approx(std::exp(-0.5)));
  CHECK(entry(r.matrix, 1, 2) == doctest::Approx(std::exp(-0.5)));
  // Symmetric.
  CHECK(entry(r.matrix, 3, 0) == entry(r.matrix, 0, 3));
  // Conflicts (one feature matched twice) get no second-order affinity.
  CHECK(entry(r.matrix, 0, 1) == 0.0);
  CHECK(entry(r.matrix, 0, 2) == 0.0);
  CHECK(entry(r.matrix, 2, 3) == 0.0);
  CHECK(r.matrix.nonZeros() == 4 + 4);

  SUBCASE("first order only: the diagonal alone") {
    o.order = affinity::Order::first;
    const auto first = affinity::build(f.ss, f.ts, f.sd, f.td, o);
    CHECK(first.matrix.nonZeros() == 4);
    CHECK(entry(first.matrix, 0, 0) == doctest::Approx(std::exp(-0.5)));
  }
  SUBCASE("second order only: the same off-diagonal terms, a zero diagonal") {
    o.order = affinity::Order::second;
    const auto second = affinity::build(f.ss, f.ts, f.sd, f.td, o);
    CHECK(second.matrix.nonZeros() == 4);
    CHECK(entry(second.matrix, 0, 0) == 0.0);
    CHECK(entry(second.matrix, 0, 3) == doctest::Approx(std::exp(-0.5)));
  }
  SUBCASE("the thesis's literal formula for conflicts: D_S(0,0) = 0 against D_T(0,1) = 2.1") {
    o.literal_conflicts = true;
    o.sd2 = 2.0;
    const auto literal = affinity::build(f.ss, f.ts, f.sd, f.td, o);
    CHECK(entry(literal.matrix, 0, 1) == doctest::Approx(std::exp(-2.1 * 2.1 / (2 * 4.0))));
    // (0,0) with (1,0): D_S(0,1) = 2 against D_T(0,0) = 0.
    CHECK(entry(literal.matrix, 0, 2) == doctest::Approx(std::exp(-4.0 / 8.0)));
  }
  SUBCASE("distortion tolerance: sigma = sd2 (D_S + D_T) / 2") {
    o.tolerance = affinity::Tolerance::distortion;
    const auto relative = affinity::build(f.ss, f.ts, f.sd, f.td, o);
    const double sigma = 0.1 * (2.0 + 2.1) / 2;
    CHECK(entry(relative.matrix, 0, 3) == doctest::Approx(std::exp(-0.01 / (2 * sigma * sigma))));
  }
  SUBCASE("the cutoff drops second-order terms below it") {
    o.cutoff = 0.7;  // exp(-0.5) = 0.61
    const auto sparse = affinity::build(f.ss, f.ts, f.sd, f.td, o);
    CHECK(sparse.matrix.nonZeros() == 4);
  }
}

TEST_CASE("Algorithm 1: non-maximum suppression on a path with two bumps keeps their tops") {
  // 21 vertices on a line, distance |i - j|; a bump of height 1 at 5 and one of 0.8 at 15, zero between.
  const int n = 21;
  Eigen::VectorXd score(n);
  for (int i = 0; i < n; ++i)
    score[i] = std::max(1.0 - 0.3 * std::abs(i - 5), 0.0) + std::max(0.8 - 0.3 * std::abs(i - 15), 0.0);
  geodesic::Balls balls;
  balls.radius = 3.5;
  balls.n_vertices = n;
  for (int v = 0; v < n; ++v) {
    for (int u = 0; u < n; ++u)
      if (std::abs(u - v) <= 3.5) balls.items.push_back({u, static_cast<float>(std::abs(u - v))});
    balls.offsets.push_back(static_cast<std::int64_t>(balls.items.size()));
  }
  nms::Options o;
  o.radius = 3.0;
  const auto features = nms::suppress(score, balls, o);
  REQUIRE(features.size() >= 2);
  CHECK(features[0] == 5);  // by decreasing score
  CHECK(features[1] == 15);
  // Every other feature is more than the radius from both tops.
  for (size_t k = 2; k < features.size(); ++k) {
    CHECK(std::abs(features[k] - 5) > 3);
    CHECK(std::abs(features[k] - 15) > 3);
  }
  // A flat score: ties go to the lower vertex, so every other vertex has a winner within the radius
  // and vertex 0 alone is a maximum.
  CHECK(nms::suppress(Eigen::VectorXd::Constant(n, 0.5), balls, o) == std::vector<int>{0});
  // A cap of one keeps the best.
  o.max_features = 1;
  CHECK(nms::suppress(score, balls, o) == std::vector<int>{5});
}

TEST_CASE("trilateration: on a flat grid with Euclidean distance fields, each point lands on itself") {
  // A 9 x 9 grid, unit spacing, source = target; anchors at three corners and the centre. With exact
  // (Euclidean) fields the residual is zero at the point itself and positive elsewhere.
  const int side = 9;
  auto position = [&](int v) { return Eigen::Vector2d(v % side, v / side); };
  const std::vector<int> anchors = {0, side - 1, side * (side - 1), side * side / 2};
  std::vector<std::vector<double>> fields;
  for (int a : anchors) {
    std::vector<double> d(side * side);
    for (int v = 0; v < side * side; ++v) d[v] = (position(v) - position(a)).norm();
    fields.push_back(std::move(d));
  }
  trilateration::Options o;
  o.alpha = 0.1;
  o.floor = 0.5;
  for (int q = 0; q < side * side; ++q) {
    std::vector<double> dq;
    for (const auto& f : fields) dq.push_back(f[q]);
    const auto placed = trilateration::place(dq, fields, o);
    CHECK(placed.target == q);
    CHECK(placed.cost == doctest::Approx(0.0));
  }
  // pairwise_distortion: identical fields give zero distortion between every two anchors.
  std::vector<VertexPair> pairs;
  for (int a : anchors) pairs.push_back({a, a});
  const Eigen::MatrixXd distortion = trilateration::pairwise_distortion(fields, fields, pairs, 0.0);
  CHECK(distortion.cwiseAbs().maxCoeff() == doctest::Approx(0.0));
  // One anchor's image moved by one vertex: its distortion against the centre anchor is
  // |D_S - D_T| / ((D_S + D_T) / 2).
  std::vector<std::vector<double>> moved = fields;
  std::vector<VertexPair> shifted = pairs;
  shifted[0].target = 1;
  for (int v = 0; v < side * side; ++v) moved[0][v] = (position(v) - position(1)).norm();
  const Eigen::MatrixXd d2 = trilateration::pairwise_distortion(fields, moved, shifted, 0.0);
  const double ds = (position(0) - position(anchors[3])).norm(), dt = (position(1) - position(anchors[3])).norm();
  CHECK(d2(0, 3) == doctest::Approx(std::abs(ds - dt) / ((ds + dt) / 2)));
  CHECK(d2(1, 3) == doctest::Approx(0.0));
}
