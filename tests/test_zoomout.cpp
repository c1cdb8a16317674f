// The Laplace-Beltrami basis (analytic spectra, invariances) and ZoomOut (nearest neighbours against
// brute force, recovery of a known map from a corrupted one), as functions and as nodes.
#include "algorithms/spectral/laplace.h"
#include "algorithms/geometry/primitives.h"
#include "algorithms/geometry/procedural.h"
#include "algorithms/geometry/kd_tree.h"
#include "algorithms/geometry/sampling.h"
#include "algorithms/matching/zoomout.h"
#include "nodes/types.h"
#include "tests/node_runner.h"
#include "tests/spectra_skip.h"

#include <doctest/doctest.h>
#include <oneapi/tbb/task_arena.h>

#include <Eigen/Geometry>

#include <atomic>
#include <cmath>
#include <numbers>
#include <random>
#include <stdexcept>
#include <vector>

using namespace isoring;

namespace {

// The fraction of queries whose image is within `tolerance` (Euclidean, over sqrt(area)) of vertex q
// itself: the truth for a mesh matched to itself or to a same-connectivity copy.
double hit_rate(const Surface& target, const std::vector<int>& queries, const std::vector<int>& images,
                double tolerance) {
  int hits = 0;
  for (size_t i = 0; i < queries.size(); ++i)
    hits += (target.positions[images[i]] - target.positions[queries[i]]).norm() <= tolerance * std::sqrt(target.area);
  return queries.empty() ? 0.0 : static_cast<double>(hits) / queries.size();
}

// A creature and its bent, twisted copy (vertex i corresponds to vertex i), with their bases.
struct BentPair {
  Surface a = procedural::creature({64, 28, 0.0, 0.0});
  Surface b = procedural::creature({64, 28, 1.2, 0.3});
  laplace::Basis ba = laplace::smallest_eigenpairs(a, 30);
  laplace::Basis bb = laplace::smallest_eigenpairs(b, 30);
};

// Two maps of every 5th vertex of a BentPair to start from: `noise` sends each to a random vertex,
// `near` to the next vertex (the identity, slightly off); with the samples and candidates they map.
struct TwoStarts {
  std::vector<VertexPair> noise, near;
  std::vector<int> queries, samples, candidates;
  TwoStarts(const BentPair& pair, unsigned seed) {
    std::mt19937 rng(seed);
    std::uniform_int_distribution<int> any(0, pair.b.n_vertices() - 1);
    for (int v = 0; v + 1 < pair.a.n_vertices(); v += 5) {
      noise.push_back({v, any(rng)});
      near.push_back({v, v + 1});
      queries.push_back(v);
    }
    samples = sampling::poisson_sample(pair.a, 0.04 * std::sqrt(pair.a.area));
    candidates = sampling::poisson_sample(pair.b, 0.02 * std::sqrt(pair.b.area));
  }
};

// Nodes to append to testing::kSmallPairGraph: both bases, zoomout from `start`, and its error.
std::string zoomout_nodes(const std::string& start) {
  return "  lap_src:  {type: laplacian, in: {mesh: src.mesh}, params: {eigenpairs: 30}}\n"
         "  lap_tgt:  {type: laplacian, in: {mesh: tgt.mesh}, params: {eigenpairs: 30}}\n"
         "  zoomout:  {type: zoomout, in: {hypotheses: " +
         start +
         ", source: lap_src.basis, target: lap_tgt.basis}, params: {k_end: 30, step: 2}}\n"
         "  zo_error: {type: error, in: {correspondences: zoomout.correspondences, geodesics: geo_tgt.geodesics}, "
         "params: {truth: identity}}\n";
}

}  // namespace

TEST_CASE("laplace::cotangent_operator: symmetric, rows summing to 0, positive semi-definite, mass = area") {
  const Surface s = primitives::irregular_disc(1.0, 8, 3);
  const auto op = laplace::cotangent_operator(s);
  const Eigen::MatrixXd w = Eigen::MatrixXd(op.stiffness);
  CHECK((w - w.transpose()).cwiseAbs().maxCoeff() < 1e-12);
  CHECK(w.rowwise().sum().cwiseAbs().maxCoeff() < 1e-10);
  std::mt19937 rng(1);
  std::normal_distribution<double> g;
  for (int trial = 0; trial < 20; ++trial) {
    Eigen::VectorXd x(s.n_vertices());
    for (auto& v : x) v = g(rng);
    CHECK(x.dot(w * x) >= -1e-9);
  }
  CHECK(op.mass.sum() == doctest::Approx(s.area).epsilon(1e-12));
  // The Dirichlet energy of a linear function f = x on a flat piece is its area times |grad f|^2 = 1.
  Eigen::VectorXd fx(s.n_vertices());
  for (int v = 0; v < s.n_vertices(); ++v) fx[v] = s.positions[v].x();
  CHECK(fx.dot(w * fx) == doctest::Approx(s.area).epsilon(1e-9));
}

TEST_CASE("laplace::smallest_eigenpairs: a sphere's spectrum is l(l+1) with multiplicity 2l+1") {
  if (testing::skipped_without_spectra()) return;
  const Surface s = primitives::icosphere(2.0, 4);  // 2562 vertices
  // 20 eigenpairs end inside the l = 4 cluster; ending at an exact multiplicity's edge (16) would let
  // Lanczos trade one of the l = 3 functions for an l = 4 one, which real shapes (no exact
  // multiplicities) do not meet.
  const auto b = laplace::smallest_eigenpairs(s, 20);
  // At unit area (r^2 = 1 / (4 pi)), lambda_l = 4 pi l (l + 1): 0; 3 x 8 pi; 5 x 24 pi; 7 x 48 pi; 80 pi.
  CHECK(std::abs(b.eigenvalues[0]) < 1e-6);
  const double pi = std::numbers::pi;
  for (int i = 1; i < 4; ++i) CHECK(b.eigenvalues[i] == doctest::Approx(8 * pi).epsilon(0.01));
  for (int i = 4; i < 9; ++i) CHECK(b.eigenvalues[i] == doctest::Approx(24 * pi).epsilon(0.01));
  for (int i = 9; i < 16; ++i) CHECK(b.eigenvalues[i] == doctest::Approx(48 * pi).epsilon(0.02));
  for (int i = 16; i < 20; ++i) CHECK(b.eigenvalues[i] == doctest::Approx(80 * pi).epsilon(0.02));
  // Orthonormal under the mass of the unit-area shape.
  auto op = laplace::cotangent_operator(s);
  const Eigen::VectorXd mass = op.mass / op.mass.sum();
  const Eigen::MatrixXd gram = b.vectors.transpose() * mass.asDiagonal() * b.vectors;
  CHECK((gram - Eigen::MatrixXd::Identity(20, 20)).cwiseAbs().maxCoeff() < 1e-6);
}

TEST_CASE("laplace::smallest_eigenpairs: the spectrum ignores rigid motion, scale and vertex order") {
  if (testing::skipped_without_spectra()) return;
  const Surface s = procedural::creature({48, 20, 0.0, 0.0});
  const auto base = laplace::smallest_eigenpairs(s, 12);

  const Eigen::Matrix3d r = Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix();
  std::vector<Vec3> moved;
  for (const auto& p : s.positions) moved.push_back(3.5 * (r * p) + Vec3(4, -1, 2));
  const auto rigid = laplace::smallest_eigenpairs(Surface::build(moved, s.faces), 12);

  // Reverse the vertex order: vertex v becomes n - 1 - v.
  const int n = s.n_vertices();
  std::vector<Vec3> reordered(n);
  for (int v = 0; v < n; ++v) reordered[n - 1 - v] = s.positions[v];
  std::vector<Face> faces;
  for (const auto& f : s.faces) faces.push_back({n - 1 - f[0], n - 1 - f[1], n - 1 - f[2]});
  const auto permuted = laplace::smallest_eigenpairs(Surface::build(reordered, faces), 12);

  for (int i = 1; i < 12; ++i) {
    CHECK(rigid.eigenvalues[i] == doctest::Approx(base.eigenvalues[i]).epsilon(1e-6));
    CHECK(permuted.eigenvalues[i] == doctest::Approx(base.eigenvalues[i]).epsilon(1e-6));
  }
}

TEST_CASE("laplace::smallest_eigenpairs: vertices in no face get zero rows, bad requests are refused") {
  if (testing::skipped_without_spectra()) return;
  Surface s = primitives::icosphere(1.0, 2);
  std::vector<Vec3> positions = s.positions;
  positions.push_back(Vec3(5, 5, 5));  // in no face
  const auto b = laplace::smallest_eigenpairs(Surface::build(positions, s.faces), 4);
  CHECK(b.vectors.rows() == static_cast<Eigen::Index>(positions.size()));
  CHECK(b.vectors.row(positions.size() - 1).norm() == 0.0);
  CHECK(std::abs(b.eigenvalues[0]) < 1e-6);
  CHECK_THROWS_AS(laplace::smallest_eigenpairs(s, 0), std::invalid_argument);
  CHECK_THROWS_AS(laplace::smallest_eigenpairs(s, s.n_vertices()), std::runtime_error);
}

TEST_CASE("zoomout::nearest_rows tells sites apart that single precision cannot") {
  // Pairs of sites 1e-5 apart in one coordinate: their squared distances to a point differ by 2e-8,
  // far below single precision's resolution at this scale (|s|^2 ~ 6000) and far above double's. The
  // search's single-precision products must hand every close call to double precision.
  std::mt19937 rng(11);
  std::normal_distribution<double> g;
  const int k = 60;
  Eigen::MatrixXd sites(400, k), points(300, k);
  for (Eigen::Index i = 0; i < 200; ++i) {
    for (int c = 0; c < k; ++c) sites(2 * i, c) = 10.0 * g(rng);
    sites.row(2 * i + 1) = sites.row(2 * i);
    sites(2 * i + 1, 0) += 1e-5;
  }
  for (Eigen::Index p = 0; p < points.rows(); ++p) {
    // Each point a little off one site, on the side of its twin or away from it.
    points.row(p) = sites.row(2 * (p % 200));
    for (int c = 1; c < k; ++c) points(p, c) += 1e-3 * g(rng);
    points(p, 0) += (p % 2 == 0 ? 1.0 : -1.0) * 1e-3;
  }
  const auto nearest = zoomout::nearest_rows(points, sites);
  for (Eigen::Index p = 0; p < points.rows(); ++p) {
    Eigen::Index best = 0;
    (sites.rowwise() - points.row(p)).rowwise().squaredNorm().minCoeff(&best);
    CHECK(nearest[p] == best);
    CHECK(best == 2 * (p % 200) + (p % 2 == 0 ? 1 : 0));
  }
  // Coordinates whose products overflow single precision: still the double-precision answer.
  const Eigen::MatrixXd huge_sites = 1e25 * sites.topRows(40), huge_points = 1e25 * points.topRows(40);
  const auto huge = zoomout::nearest_rows(huge_points, huge_sites);
  for (Eigen::Index p = 0; p < huge_points.rows(); ++p) {
    Eigen::Index best = 0;
    (huge_sites.rowwise() - huge_points.row(p)).rowwise().squaredNorm().minCoeff(&best);
    CHECK(huge[p] == best);
  }
}

TEST_CASE("zoomout::nearest_rows agrees with brute force") {
  std::mt19937 rng(7);
  std::normal_distribution<double> g;
  Eigen::MatrixXd points(600, 5), sites(300, 5);
  for (auto m : {&points, &sites})
    for (Eigen::Index i = 0; i < m->size(); ++i) m->data()[i] = g(rng);
  const auto nearest = zoomout::nearest_rows(points, sites);
  for (Eigen::Index p = 0; p < points.rows(); ++p) {
    Eigen::Index best = 0;
    (sites.rowwise() - points.row(p)).rowwise().squaredNorm().minCoeff(&best);
    CHECK(nearest[p] == best);
  }
  CHECK_THROWS_AS(zoomout::nearest_rows(points, Eigen::MatrixXd(3, 4)), std::invalid_argument);
  // A site repeated: the tie goes to the lower index, wherever the copies lie among the other sites.
  Eigen::MatrixXd repeated = sites;
  repeated.row(250) = repeated.row(17);
  Eigen::MatrixXd near_copies(2, 5);
  near_copies.row(0) = repeated.row(17);
  near_copies.row(1) = repeated.row(17) + 1e-3 * Eigen::RowVectorXd::Ones(5);
  CHECK(zoomout::nearest_rows(near_copies, repeated) == std::vector<int>{17, 17});
  const auto both = zoomout::nearest_both_ways(points, sites);
  CHECK(both.of_points == nearest);
  for (Eigen::Index q = 0; q < sites.rows(); ++q) {
    Eigen::Index best = 0;
    (points.rowwise() - sites.row(q)).rowwise().squaredNorm().minCoeff(&best);
    CHECK(both.of_sites[q] == best);
  }
}

TEST_CASE("zoomout::schedule counts up by step and ends at k_end") {
  zoomout::Options o;
  o.k_end = 20;
  o.step = 5;
  CHECK(zoomout::schedule(4, o) == std::vector<int>{4, 9, 14, 19, 20});
  CHECK(zoomout::schedule(20, o) == std::vector<int>{20});
  CHECK_THROWS_AS(zoomout::schedule(21, o), std::invalid_argument);
  o.step = 0;
  CHECK_THROWS_AS(zoomout::schedule(4, o), std::invalid_argument);
}

TEST_CASE("zoomout::refine recovers the identity between a creature and its bent copy from a corrupted map") {
  if (testing::skipped_without_spectra()) return;
  const BentPair pair;
  const Surface &a = pair.a, &b = pair.b;
  const laplace::Basis &ba = pair.ba, &bb = pair.bb;
  const auto queries = sampling::poisson_sample(a, 0.08 * std::sqrt(a.area));
  // The start: each query sent to a vertex up to 0.1 sqrt(area) away from its true image, and one in
  // four to a random vertex.
  std::mt19937 rng(11);
  std::uniform_int_distribution<int> any(0, b.n_vertices() - 1);
  std::vector<VertexPair> pairs;
  std::vector<int> start;
  for (int q : queries) {
    int t = any(rng);
    if (rng() % 4 != 0)
      while ((b.positions[t] - b.positions[q]).norm() > 0.1 * std::sqrt(b.area)) t = any(rng);
    pairs.push_back({q, t});
    start.push_back(t);
  }
  zoomout::Options o;
  o.k_start = 4;
  o.k_end = 30;
  o.step = 2;
  const auto samples = sampling::poisson_sample(a, 0.03 * std::sqrt(a.area));
  std::vector<int> candidates(b.n_vertices());
  for (int v = 0; v < b.n_vertices(); ++v) candidates[v] = v;
  const auto r = zoomout::refine(ba.vectors, bb.vectors, {pairs}, samples, candidates, queries, o);
  REQUIRE(r.targets.size() == queries.size());
  const double before = hit_rate(b, queries, start, 0.05), after = hit_rate(b, queries, r.targets, 0.05);
  MESSAGE("within 0.05 of the truth: " << before << " before, " << after << " after");
  CHECK(before < 0.5);
  CHECK(after >= 0.95);
  CHECK(r.orthogonality < 1e-8);
  CHECK(r.start_residuals.size() == static_cast<size_t>(o.starts));
  CHECK(r.residual == doctest::Approx(*std::min_element(r.start_residuals.begin(), r.start_residuals.end())));
}

TEST_CASE("zoomout::refine: the bijective fit recovers the identity too") {
  if (testing::skipped_without_spectra()) return;
  const BentPair pair;
  const Surface &a = pair.a, &b = pair.b;
  const laplace::Basis &ba = pair.ba, &bb = pair.bb;
  // Start from every third vertex sent three cross-sections (of 28 vertices) along the axis.
  std::vector<VertexPair> pairs;
  std::vector<int> queries;
  for (int v = 0; v + 84 < a.n_vertices(); v += 3) {
    pairs.push_back({v, v + 84});
    queries.push_back(v);
  }
  zoomout::Options o;
  o.k_end = 30;
  o.bijective = true;
  const auto samples = sampling::poisson_sample(a, 0.04 * std::sqrt(a.area));
  const auto candidates = sampling::poisson_sample(b, 0.02 * std::sqrt(b.area));
  const auto r = zoomout::refine(ba.vectors, bb.vectors, {pairs}, samples, candidates, queries, o);
  std::vector<int> start;
  for (const auto& p : pairs) start.push_back(p.target);
  const double before = hit_rate(b, queries, start, 0.05), after = hit_rate(b, queries, r.targets, 0.05);
  MESSAGE("within 0.05 of the truth: " << before << " before, " << after << " after");
  CHECK(before < 0.5);
  CHECK(after >= 0.9);
}

TEST_CASE("zoomout::refine: of two starting maps, the run from the better one wins") {
  if (testing::skipped_without_spectra()) return;
  const BentPair pair;
  const TwoStarts t(pair, 5);
  zoomout::Options o;
  o.k_end = 30;
  const auto r =
      zoomout::refine(pair.ba.vectors, pair.bb.vectors, {t.noise, t.near}, t.samples, t.candidates, t.queries, o);
  CHECK(r.winning_hypothesis == 1);
  CHECK(r.start_residuals.size() == static_cast<size_t>(2 * o.starts));
  CHECK(hit_rate(pair.b, t.queries, r.targets, 0.05) >= 0.95);
}

TEST_CASE(
    "zoomout::refine: the runs go in parallel, yet the result is the same at any thread count, a stop ends them") {
  if (testing::skipped_without_spectra()) return;
  const BentPair pair;
  const TwoStarts t(pair, 11);
  const auto &noise = t.noise, &near = t.near;
  const auto &queries = t.queries, &samples = t.samples, &candidates = t.candidates;
  zoomout::Options o;
  o.k_end = 30;
  auto run = [&] {
    return zoomout::refine(pair.ba.vectors, pair.bb.vectors, {noise, near, noise}, samples, candidates, queries, o);
  };
  const auto all = run();
  zoomout::Result one;
  tbb::task_arena(1).execute([&] { one = run(); });
  CHECK(one.targets == all.targets);
  CHECK(one.start_residuals == all.start_residuals);
  CHECK(one.winning_hypothesis == all.winning_hypothesis);
  CHECK(one.winning_start == all.winning_start);
  CHECK(one.iterations == all.iterations);
  CHECK((one.map - all.map).norm() == 0.0);
  // Hypotheses 0 and 2 are the same map: their runs give the same residuals, in order.
  REQUIRE(all.start_residuals.size() == static_cast<size_t>(3 * o.starts));
  for (int i = 0; i < o.starts; ++i) CHECK(all.start_residuals[i] == all.start_residuals[2 * o.starts + i]);
  // A stop thrown from inside the runs reaches the caller.
  std::atomic<int> calls{0};
  auto stop = [&] {
    if (++calls == 5) throw std::runtime_error("stopped");
  };
  CHECK_THROWS_WITH_AS(
      zoomout::refine(pair.ba.vectors, pair.bb.vectors, {noise, near}, samples, candidates, queries, o, stop),
      "stopped", std::runtime_error);
}

TEST_CASE("zoomout::refine: a run whose map nearly agrees with an earlier one's follows it, below follow_agreement 1") {
  if (testing::skipped_without_spectra()) return;
  const BentPair pair;
  const TwoStarts t(pair, 5);
  // Two starts that differ on one match in 20 (sent at random): their point maps agree on most samples
  // from the first fit on, but not on all.
  std::vector<VertexPair> nearer = t.near;
  for (size_t i = 0; i < nearer.size(); i += 20) nearer[i].target = t.noise[i].target;
  zoomout::Options o;
  o.k_end = 30;
  auto run = [&](double agreement) {
    o.follow_agreement = agreement;
    return zoomout::refine(pair.ba.vectors, pair.bb.vectors, {t.near, nearer}, t.samples, t.candidates, t.queries, o);
  };
  const auto exact = run(1.0), close = run(0.5);
  MESSAGE("iterations: " << exact.iterations << " with equal maps only, " << close.iterations << " at 0.5");
  CHECK(close.iterations < exact.iterations);
  // With equal maps only, the second start's runs are its own: one of them at least ends apart.
  bool apart = false;
  for (int i = 0; i < o.starts; ++i) apart |= exact.start_residuals[o.starts + i] != exact.start_residuals[i];
  CHECK(apart);
  // Each run of the second start ended where the first start's run of its basis sizes did.
  REQUIRE(close.start_residuals.size() == static_cast<size_t>(2 * o.starts));
  for (int i = 0; i < o.starts; ++i) CHECK(close.start_residuals[o.starts + i] == close.start_residuals[i]);
  CHECK(hit_rate(pair.b, t.queries, close.targets, 0.05) >= 0.95);
  CHECK(hit_rate(pair.b, t.queries, exact.targets, 0.05) >= 0.95);
}

TEST_CASE("zoomout::keep_better keeps the admissible, lower-scoring winner and every run of both") {
  auto result = [](double score, bool admissible, int hypothesis) {
    zoomout::Result r;
    r.score = score;
    r.admissible_found = admissible;
    r.winning_hypothesis = hypothesis;
    r.start_scores = {score};
    r.start_residuals = {score};
    r.start_hypothesis = {hypothesis};
    r.start_sample_targets = {{hypothesis}};
    r.start_admissible = {static_cast<char>(admissible)};
    r.start_first = {4};
    r.start_maps = {Eigen::MatrixXd::Constant(2, 2, hypothesis)};
    r.iterations = 1;
    return r;
  };
  auto into = result(2.0, true, 0);
  CHECK(zoomout::keep_better(into, result(1.0, true, 1)));  // lower score
  CHECK(into.winning_hypothesis == 1);
  CHECK(into.start_scores == std::vector<double>{2.0, 1.0});  // in the order the runs were made
  CHECK(into.iterations == 2);
  CHECK_FALSE(zoomout::keep_better(into, result(0.5, false, 2)));  // lower, but not admissible
  CHECK(into.winning_hypothesis == 1);
  CHECK(into.start_scores == std::vector<double>{2.0, 1.0, 0.5});
  CHECK_FALSE(zoomout::keep_better(into, result(3.0, true, 3)));  // higher
  auto none = result(1.0, false, 0);
  CHECK(zoomout::keep_better(none, result(5.0, true, 4)));  // admissible beats inadmissible at any score
  CHECK(none.winning_hypothesis == 4);
}

TEST_CASE("zoomout::rerank adds to every run's score and makes the best admissible run the winner, with its map") {
  zoomout::Result r;
  r.start_scores = {1.0, 1.2, 0.5, 1.1};
  r.start_residuals = {1.5, 1.7, 0.9, 1.6};
  r.start_hypothesis = {0, 1, 2, 3};
  r.start_sample_targets = {{0}, {1}, {2}, {3}};
  r.start_admissible = {1, 1, 0, 1};
  r.start_first = {4, 6, 4, 8};
  for (int i = 0; i < 4; ++i) r.start_maps.push_back(Eigen::MatrixXd::Identity(3, 3) * (i + 1));
  // The extra is 0.5 for the first run's map, nothing for the others: the fourth (1.1) now beats it
  // (1.5); the third scores lowest but is not admissible.
  const size_t w = zoomout::rerank(r, [](const std::vector<int>& t) { return t[0] == 0 ? 0.5 : 0.0; });
  CHECK(w == 3);
  CHECK(r.start_scores == std::vector<double>{1.5, 1.2, 0.5, 1.1});
  CHECK(r.score == 1.1);
  CHECK(r.residual == 1.6);
  CHECK(r.winning_start == 8);
  CHECK(r.winning_hypothesis == 3);
  CHECK(r.sample_targets == std::vector<int>{3});
  CHECK(r.map.isApprox(Eigen::MatrixXd::Identity(3, 3) * 4));
  CHECK(r.orthogonality > 0);
  // When no run is admissible, the best of all wins.
  r.admissible_found = false;
  r.start_admissible.assign(4, 0);
  CHECK(zoomout::rerank(r, [](const std::vector<int>&) { return 0.0; }) == 2);
  // Runs that ended on one map (a follower and its leader) are read once, and both take the addition.
  zoomout::Result twins;
  twins.start_scores = {1.0, 1.0, 2.0};
  twins.start_residuals = {1.0, 1.0, 2.0};
  twins.start_hypothesis = {0, 1, 2};
  twins.start_sample_targets = {{5}, {5}, {6}};
  twins.start_admissible = {1, 1, 1};
  twins.start_first = {4, 4, 4};
  twins.start_maps.assign(3, Eigen::MatrixXd::Identity(2, 2));
  std::atomic<int> reads{0};
  CHECK(zoomout::rerank(twins, [&](const std::vector<int>& t) {
          ++reads;
          return t[0] == 5 ? 2.0 : 0.0;
        }) == 2);
  CHECK(reads == 2);
  CHECK(twins.start_scores == std::vector<double>{3.0, 3.0, 2.0});
  zoomout::Result empty;
  CHECK_THROWS_AS(zoomout::rerank(empty, [](const std::vector<int>&) { return 0.0; }), std::invalid_argument);
}

TEST_CASE("zoomout::refine validates its input") {
  const Eigen::MatrixXd phi = Eigen::MatrixXd::Random(50, 10);
  std::vector<VertexPair> pairs;
  std::vector<int> all;
  for (int i = 0; i < 50; ++i) {
    pairs.push_back({i, i});
    all.push_back(i);
  }
  zoomout::Options o;
  o.k_start = 4;
  o.k_end = 10;
  CHECK_NOTHROW(zoomout::refine(phi, phi, {pairs}, all, all, all, o));
  o.k_end = 11;
  CHECK_THROWS_AS(zoomout::refine(phi, phi, {pairs}, all, all, all, o), std::invalid_argument);  // basis too small
  o.k_end = 10;
  CHECK_THROWS_AS(zoomout::refine(phi, phi, {{pairs.begin(), pairs.begin() + 3}}, all, all, all, o),
                  std::invalid_argument);  // too few pairs
  CHECK_THROWS_AS(zoomout::refine(phi, phi, {pairs}, {1, 2, 3}, all, all, o),
                  std::invalid_argument);                                                       // too few samples
  CHECK_THROWS_AS(zoomout::refine(phi, phi, {pairs}, all, {}, all, o), std::invalid_argument);  // no candidates
  auto bad = pairs;
  bad[0].target = 50;
  CHECK_THROWS_AS(zoomout::refine(phi, phi, {bad}, all, all, all, o), std::invalid_argument);  // out of range
  CHECK_THROWS_AS(zoomout::refine(phi, phi, {}, all, all, all, o), std::invalid_argument);     // no map at all
  // Runs per hypothesis: one number each, from 1 to options.starts.
  o.starts = 3;
  CHECK(zoomout::refine(phi, phi, {pairs, pairs}, all, all, all, o, {}, {1, 3}).start_residuals.size() == 4);
  CHECK_THROWS_AS(zoomout::refine(phi, phi, {pairs, pairs}, all, all, all, o, {}, {1}), std::invalid_argument);
  CHECK_THROWS_AS(zoomout::refine(phi, phi, {pairs}, all, all, all, o, {}, {0}), std::invalid_argument);
  CHECK_THROWS_AS(zoomout::refine(phi, phi, {pairs}, all, all, all, o, {}, {4}), std::invalid_argument);
}

TEST_CASE("laplacian and zoomout nodes: through the engine, zoomout improves the procedural pair's match") {
  if (testing::skipped_without_spectra()) return;
  const std::string graph = testing::kSmallPairGraph + zoomout_nodes("match.hypotheses");
  auto run = testing::run_snippet(graph);
  REQUIRE_MESSAGE(run.result.ok, run.result.error);
  const auto before = run.output<Metrics>("error", "metrics");
  const auto after = run.output<Metrics>("zo_error", "metrics");
  const double e0 = before->values["best_error"].get<double>(), e1 = after->values["best_error"].get<double>();
  MESSAGE("best_error " << e0 << " from the discretized features, " << e1 << " after zoomout");
  CHECK(e1 < 0.02);
  CHECK(e1 <= e0);
  CHECK(after->values["n_matches"].get<int>() == before->values["n_matches"].get<int>());
  const auto basis = run.output<LaplaceBasis>("lap_src", "basis");
  CHECK(basis->vectors.cols() == 30);
  CHECK(basis->eigenvalues[0] < 1e-6);
}

TEST_CASE("alternatives node: two maps as hypotheses, zoomout placing the first one's vertices") {
  if (testing::skipped_without_spectra()) return;
  const std::string graph =
      testing::kSmallPairGraph +
      "  shuffled: {type: alternatives, in: {first: match.correspondences, second: match.correspondences}}\n" +
      zoomout_nodes("shuffled.hypotheses");
  auto run = testing::run_snippet(graph);
  REQUIRE_MESSAGE(run.result.ok, run.result.error);
  const auto both = run.output<Hypotheses>("shuffled", "hypotheses");
  const auto one = run.output<Correspondences>("match", "correspondences");
  REQUIRE(both->maps.size() == 2);
  CHECK(both->maps[0].size() == one->matches.size());
  CHECK(both->maps[1].size() == one->matches.size());
  const auto after = run.output<Metrics>("zo_error", "metrics");
  // The first hypothesis's source vertices are the ones placed.
  CHECK(after->values["n_matches"].get<int>() == static_cast<int>(one->matches.size()));
  CHECK(after->values["best_error"].get<double>() < 0.02);
  // Maps that already hold hypotheses are refused: tests/test_single_node.cpp, on hand-made maps.
  // Hypotheses are no map to score: the loader refuses them on the error node's input.
  CHECK_THROWS_WITH(testing::run_snippet(testing::kSmallPairGraph +
                                         "  shuffled: {type: alternatives, in: {first: match.correspondences, second: "
                                         "match.correspondences}}\n"
                                         "  wrong: {type: error, in: {correspondences: shuffled.hypotheses, "
                                         "geodesics: geo_tgt.geodesics}}\n"),
                    doctest::Contains("type mismatch: shuffled.hypotheses gives Hypotheses"));
}

TEST_CASE("laplacian and zoomout nodes refuse bad params, naming the problem") {
  const std::string base = testing::kSmallPairGraph + R"(
  lap_src:  {type: laplacian, in: {mesh: src.mesh}, params: {eigenpairs: 20}}
  lap_tgt:  {type: laplacian, in: {mesh: tgt.mesh}, params: {eigenpairs: 20}}
  zoomout:  {type: zoomout, in: {hypotheses: match.hypotheses, source: lap_src.basis, target: lap_tgt.basis}, params: {k_end: 20}}
)";
  auto failing = [&](const std::vector<std::string>& overrides) {
    auto run = testing::run_snippet(base, overrides);
    CHECK_FALSE(run.result.ok);
    return run.result.error;
  };
  CHECK(failing({"zoomout.k_end=30"}).find("exceeds the bases' 20 eigenpairs") != std::string::npos);
  CHECK_THROWS_WITH(
      testing::run_snippet(base, {"zoomout.k_start=25"}),
      doctest::Contains("command line: error: nodes.zoomout.params.k_start: k_start = 25 exceeds k_end = 20"));
  CHECK(failing({"zoomout.k_start=18"}).find("cannot fit a functional map") != std::string::npos);  // 15 features
  CHECK(failing({"lap_src.memory_budget_mib=0.1"}).find("over memory_budget_mib") != std::string::npos);
  try {
    testing::run_snippet(base, {"lap_src.eigenpairs=5000"});
    FAIL("eigenpairs above the range was accepted");
  } catch (const std::exception& e) {
    CHECK(std::string(e.what()).find("eigenpairs") != std::string::npos);
  }
  // Bases of the other mesh.
  std::string swapped = base;
  swapped.replace(swapped.find("source: lap_src.basis"), 21, "source: lap_tgt.basis");
  auto run = testing::run_snippet(swapped);
  CHECK_FALSE(run.result.ok);
  CHECK(run.result.error.find("must be those of the correspondences'") != std::string::npos);
}

TEST_CASE(
    "zoomout::dense_targets: no target vertex in no face is an answer, a source vertex in none takes its nearest's") {
  // Positions as the embedding: each sphere vertex's nearest row is itself. A vertex in no face has a zero
  // row, as in the Laplace-Beltrami bases.
  const Surface sphere = primitives::icosphere(1.0, 2);
  const int n = sphere.n_vertices();
  std::vector<Vec3> positions = sphere.positions;
  positions.push_back(1.01 * sphere.positions[5]);  // in no face, beside vertex 5
  const Surface with_stray = Surface::build(positions, sphere.faces);
  Eigen::MatrixXd rows(n + 1, 3);
  for (int v = 0; v < n; ++v) rows.row(v) = sphere.positions[v].transpose();
  rows.row(n).setZero();
  Eigen::MatrixXd moved = rows;
  moved.row(7) *= 0.1;  // nearest to the stray's zero row, were that a site
  const std::vector<int> no_guesses(n + 1, -1);
  const std::vector<int> targets = zoomout::dense_targets(moved, rows, with_stray, with_stray, no_guesses);
  REQUIRE(targets.size() == static_cast<size_t>(n + 1));
  for (int v = 0; v < n; ++v) CHECK(targets[v] == v);
  CHECK(targets[n] == targets[5]);  // the stray source vertex: its nearest vertex in a face's answer
  // Every vertex in a face: the plain nearest rows, guesses or not.
  const Eigen::MatrixXd sphere_rows = rows.topRows(n);
  std::vector<int> guesses(n, 0);
  CHECK(zoomout::dense_targets(sphere_rows, sphere_rows, sphere, sphere, guesses) ==
        kd_tree::Index(sphere_rows).nearest(sphere_rows));
  CHECK_THROWS_AS(zoomout::dense_targets(sphere_rows, rows, sphere, sphere, guesses), std::invalid_argument);
}
