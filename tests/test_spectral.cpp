#include "algorithms/spectral/spectral.h"

#include <doctest/doctest.h>

#include <cmath>
#include <numeric>
#include <random>
#include <stdexcept>
#include <vector>

using isoring::assignment::Candidate;
using isoring::spectral::EigenResult;
using SpMat = Eigen::SparseMatrix<double>;

namespace {

SpMat sparse(const Eigen::MatrixXd& dense) { return dense.sparseView(); }

// Random symmetric non-negative matrix with about 2 * per_row stored entries a row.
SpMat random_symmetric(int n, int per_row, std::mt19937& rng) {
  std::uniform_int_distribution<int> pick(0, n - 1);
  std::uniform_real_distribution<double> value(0.0, 1.0);
  std::vector<Eigen::Triplet<double>> triplets;
  for (int i = 0; i < n; ++i) {
    for (int t = 0; t < per_row; ++t) {
      const int j = pick(rng);
      const double v = value(rng);
      triplets.emplace_back(i, j, v);
      triplets.emplace_back(j, i, v);
    }
  }
  SpMat M(n, n);
  M.setFromTriplets(triplets.begin(), triplets.end());
  return M;
}

// Checks the output conventions both solvers promise.
void check_conventions(const SpMat& M, const EigenResult& r) {
  REQUIRE(r.vector.size() == M.rows());
  CHECK(r.vector.norm() == doctest::Approx(1.0).epsilon(1e-12));
  CHECK(r.vector.minCoeff() >= 0.0);
  const Eigen::VectorXd Mx = M * r.vector;
  CHECK(r.eigenvalue == doctest::Approx(r.vector.dot(Mx)).epsilon(1e-12));
  // Relative, with an absolute floor: a converged residual is itself rounding (1e-13 here), and its two
  // computations differ in the last digits.
  const double residual = (Mx - r.eigenvalue * r.vector).norm();
  CHECK(std::abs(r.residual - residual) <= 1e-6 * residual + 1e-12);
}

std::vector<EigenResult> all_solvers(const SpMat& M, const isoring::spectral::EigenOptions& options = {}) {
  std::vector<EigenResult> results = {isoring::spectral::power_iteration(M, options)};
  if (isoring::spectral::lanczos_available()) results.push_back(isoring::spectral::lanczos(M, options));
  return results;
}

// A planted graph matching problem: n source points, the target is a permuted noisy copy. Candidate
// k = i * n + a assigns source i to target a; M holds Leordeanu-Hebert pairwise agreements of distances.
struct Planted {
  int n = 0;
  std::vector<int> truth;  // truth[i] = target index of source i
  std::vector<Candidate> candidates;
  SpMat M;
};

Planted planted(int n, double noise, double sigma, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> uniform(0.0, 1.0);
  std::normal_distribution<double> gauss(0.0, noise);
  Planted p;
  p.n = n;
  std::vector<Eigen::Vector2d> source(n), target(n);
  for (auto& s : source) s = {uniform(rng), uniform(rng)};
  p.truth.resize(n);
  std::iota(p.truth.begin(), p.truth.end(), 0);
  std::shuffle(p.truth.begin(), p.truth.end(), rng);
  for (int i = 0; i < n; ++i) target[p.truth[i]] = source[i] + Eigen::Vector2d(gauss(rng), gauss(rng));
  for (int i = 0; i < n; ++i) {
    for (int a = 0; a < n; ++a) p.candidates.push_back({i, a, 0.0});
  }
  std::vector<Eigen::Triplet<double>> triplets;
  for (int k = 0; k < n * n; ++k) {
    for (int l = 0; l < n * n; ++l) {
      const int i = k / n, a = k % n, j = l / n, b = l % n;
      if (i == j || a == b) continue;  // the same candidate or a conflicting pair
      const double diff = (source[i] - source[j]).norm() - (target[a] - target[b]).norm();
      const double w = std::exp(-diff * diff / (2.0 * sigma * sigma));
      if (w > 1e-9) triplets.emplace_back(k, l, w);
    }
  }
  p.M.resize(n * n, n * n);
  p.M.setFromTriplets(triplets.begin(), triplets.end());
  return p;
}

std::vector<int> chosen_indices(const std::vector<int>& row_to_col, int n) {
  std::vector<int> chosen;
  for (int i = 0; i < static_cast<int>(row_to_col.size()); ++i) {
    if (row_to_col[i] >= 0) chosen.push_back(i * n + row_to_col[i]);
  }
  return chosen;
}

}  // namespace

TEST_CASE("spectral eigen solvers: small matrices with known principal eigenvectors") {
  // [[2,1],[1,2]]: eigenvalue 3 with (1,1)/sqrt2. The uniform start is already exact, which also checks
  // that an immediate stop is reported as converged and that Lanczos survives an invariant start vector.
  Eigen::MatrixXd a(2, 2);
  a << 2, 1, 1, 2;
  for (const EigenResult& r : all_solvers(sparse(a))) {
    CHECK(r.converged);
    CHECK(r.eigenvalue == doctest::Approx(3.0).epsilon(1e-12));
    CHECK(r.vector[0] == doctest::Approx(std::sqrt(0.5)).epsilon(1e-10));
    CHECK(r.vector[1] == doctest::Approx(std::sqrt(0.5)).epsilon(1e-10));
    check_conventions(sparse(a), r);
  }
  // Tridiagonal [[2,1,0],[1,2,1],[0,1,2]]: eigenvalue 2+sqrt2 with (1,sqrt2,1)/2, away from uniform.
  Eigen::MatrixXd b(3, 3);
  b << 2, 1, 0, 1, 2, 1, 0, 1, 2;
  const Eigen::Vector3d expected(0.5, std::sqrt(0.5), 0.5);
  for (const EigenResult& r : all_solvers(sparse(b))) {
    CHECK(r.converged);
    CHECK(r.iterations > 0);
    CHECK(r.eigenvalue == doctest::Approx(2.0 + std::sqrt(2.0)).epsilon(1e-10));
    CHECK((r.vector - expected).norm() < 1e-8);
    CHECK(r.residual < 1e-8);
    check_conventions(sparse(b), r);
  }
}

TEST_CASE("spectral::power_iteration converges on a bipartite spectrum") {
  // The path 0-1-2 has eigenvalues sqrt2, 0, -sqrt2: unshifted power iteration from the uniform vector
  // alternates between (1,2,1) and (1,1,1) forever. The shift must make it converge to (1,sqrt2,1)/2.
  Eigen::MatrixXd p(3, 3);
  p << 0, 1, 0, 1, 0, 1, 0, 1, 0;
  for (const EigenResult& r : all_solvers(sparse(p))) {
    CHECK(r.converged);
    CHECK(r.eigenvalue == doctest::Approx(std::sqrt(2.0)).epsilon(1e-10));
    CHECK((r.vector - Eigen::Vector3d(0.5, std::sqrt(0.5), 0.5)).norm() < 1e-8);
  }
}

TEST_CASE("spectral eigen solvers: zero, tiny and invalid input") {
  // An all-zero M carries no information; the documented answer is the uniform vector with eigenvalue 0.
  const SpMat zero(4, 4);
  for (const EigenResult& r : all_solvers(zero)) {
    CHECK(r.converged);
    CHECK(r.eigenvalue == 0.0);
    CHECK((r.vector - Eigen::VectorXd::Constant(4, 0.5)).norm() < 1e-15);
  }
  // 1 x 1 is below Spectra's minimum size and must still work.
  Eigen::MatrixXd one(1, 1);
  one << 4.0;
  for (const EigenResult& r : all_solvers(sparse(one))) {
    CHECK(r.eigenvalue == doctest::Approx(4.0));
    CHECK(r.vector[0] == doctest::Approx(1.0));
  }
  CHECK(isoring::spectral::power_iteration(SpMat(0, 0)).vector.size() == 0);
  // Negative entries break the Perron-Frobenius premises (non-negative vector, top eigenvalue = radius).
  Eigen::MatrixXd neg(2, 2);
  neg << 1, -1, -1, 1;
  CHECK_THROWS_AS(isoring::spectral::power_iteration(sparse(neg)), std::invalid_argument);
  CHECK_THROWS_AS(isoring::spectral::power_iteration(SpMat(2, 3)), std::invalid_argument);
  if (!isoring::spectral::lanczos_available()) {
    CHECK_THROWS_AS(isoring::spectral::lanczos(sparse(one)), std::runtime_error);
  }
}

TEST_CASE("spectral eigen solvers agree on a random sparse 200 x 200 matrix") {
  // Two independent algorithms landing on the same vector is the practical check that each is right on
  // matrices like real affinities; iterations and residual are what callers log to judge convergence.
  std::mt19937 rng(12345);
  const SpMat M = random_symmetric(200, 5, rng);
  const EigenResult power = isoring::spectral::power_iteration(M);
  check_conventions(M, power);
  CHECK(power.converged);
  CHECK(power.iterations > 1);
  CHECK(power.iterations < 1000);
  CHECK(power.residual < 1e-8 * power.eigenvalue);
  // Limiting the iterations must be honoured and reported as not converged.
  const EigenResult capped = isoring::spectral::power_iteration(M, {.max_iterations = 2, .tolerance = 1e-10});
  CHECK(capped.iterations == 2);
  CHECK_FALSE(capped.converged);
#ifdef ISORING_HAVE_SPECTRA
  REQUIRE(isoring::spectral::lanczos_available());
  const EigenResult lanczos = isoring::spectral::lanczos(M);
  check_conventions(M, lanczos);
  CHECK(lanczos.converged);
  CHECK(lanczos.iterations >= 1);
  CHECK(lanczos.residual < 1e-8 * lanczos.eigenvalue);
  CHECK(lanczos.eigenvalue == doctest::Approx(power.eigenvalue).epsilon(1e-10));
  // Both are sign-normalized to non-negative entries, so "up to sign" is already settled.
  CHECK((lanczos.vector - power.vector).lpNorm<Eigen::Infinity>() < 1e-6);
#else
  CHECK_FALSE(isoring::spectral::lanczos_available());
#endif
}

TEST_CASE("spectral::score sums M over the chosen pairs") {
  // The score is what IPFP maximizes and compares, so it must equal x^T M x for the indicator x.
  Eigen::MatrixXd a(3, 3);
  a << 1, 2, 0, 2, 0, 3, 0, 3, 5;
  const SpMat M = sparse(a);
  CHECK(isoring::spectral::score(M, {}) == 0.0);
  CHECK(isoring::spectral::score(M, {0, 2}) == 6.0);
  CHECK(isoring::spectral::score(M, {1, 2, 2}) == 11.0);  // a repeated index counts once
  const Eigen::Vector3d ones = Eigen::Vector3d::Ones();
  CHECK(isoring::spectral::score(M, {0, 1, 2}) == doctest::Approx(ones.dot(a * ones)));
  CHECK_THROWS_AS(isoring::spectral::score(M, {3}), std::invalid_argument);
}

TEST_CASE("spectral::ipfp recovers a planted matching from the eigenvector") {
  // The full spectral-matching pipeline on problems whose answer is known: eigenvector start, then IPFP.
  // IPFP's first projection is the Hungarian discretization of the eigenvector and it keeps the best
  // binary point, so it can never score below that discretization; it must also find the planted map.
  for (const unsigned seed : {1u, 2u, 3u, 4u, 5u}) {
    CAPTURE(seed);
    const Planted p = planted(6, 0.002, 0.02, seed);
    const EigenResult eig = isoring::spectral::power_iteration(p.M);
    REQUIRE(eig.converged);

    std::vector<Candidate> weighted = p.candidates;
    for (size_t k = 0; k < weighted.size(); ++k) weighted[k].weight = eig.vector[static_cast<Eigen::Index>(k)];
    const isoring::assignment::Result hungarian = isoring::assignment::solve_max_sparse(p.n, p.n, weighted);
    const double hungarian_score = isoring::spectral::score(p.M, chosen_indices(hungarian.row_to_col, p.n));

    const isoring::spectral::IpfpResult result = isoring::spectral::ipfp(p.M, p.candidates, p.n, p.n, eig.vector, {});
    CHECK(result.row_to_col == p.truth);
    CHECK(result.iterations >= 1);
    CHECK(result.iterations <= 50);
    CHECK(result.score == doctest::Approx(isoring::spectral::score(p.M, chosen_indices(result.row_to_col, p.n))));
    CHECK(result.score >= hungarian_score - 1e-12);

    // With greedy projections: never below the greedy discretization it starts from, planted map found.
    const isoring::assignment::Result greedy = isoring::assignment::greedy(p.n, p.n, weighted);
    isoring::spectral::IpfpOptions greedy_options;
    greedy_options.greedy_projection = true;
    const auto g = isoring::spectral::ipfp(p.M, p.candidates, p.n, p.n, eig.vector, greedy_options);
    CHECK(g.row_to_col == p.truth);
    CHECK(g.score >= isoring::spectral::score(p.M, chosen_indices(greedy.row_to_col, p.n)) - 1e-12);
  }
}

TEST_CASE("spectral::ipfp improves on one-shot discretization of harder problems") {
  // With more points and noise, rounding the eigenvector (or the uniform vector) once is often wrong; the
  // fixed-point iteration is what fixes it. Over a batch of fixed seeds IPFP may never lose to its own first
  // projection, must win sometimes, and must recover the planted map at least as often as Hungarian does.
  int hungarian_right = 0, ipfp_right = 0, ipfp_better = 0, uniform_better = 0;
  const int n = 12;
  const Eigen::VectorXd uniform = Eigen::VectorXd::Constant(n * n, 1.0 / n);
  for (unsigned seed = 1; seed <= 12; ++seed) {
    CAPTURE(seed);
    const Planted p = planted(n, 0.05, 0.08, seed);
    const EigenResult eig = isoring::spectral::power_iteration(p.M);
    std::vector<Candidate> weighted = p.candidates;
    for (size_t k = 0; k < weighted.size(); ++k) weighted[k].weight = eig.vector[static_cast<Eigen::Index>(k)];
    const isoring::assignment::Result hungarian = isoring::assignment::solve_max_sparse(n, n, weighted);
    const double hungarian_score = isoring::spectral::score(p.M, chosen_indices(hungarian.row_to_col, n));
    const isoring::spectral::IpfpResult result = isoring::spectral::ipfp(p.M, p.candidates, n, n, eig.vector, {});
    CHECK(result.score >= hungarian_score - 1e-12);
    ipfp_better += result.score > hungarian_score + 1e-9;
    hungarian_right += hungarian.row_to_col == p.truth;
    ipfp_right += result.row_to_col == p.truth;

    const auto one_step = isoring::spectral::ipfp(p.M, p.candidates, n, n, uniform, {.max_iterations = 1});
    const auto full = isoring::spectral::ipfp(p.M, p.candidates, n, n, uniform, {});
    CHECK(one_step.iterations == 1);
    CHECK(full.score >= one_step.score - 1e-12);
    uniform_better += full.score > one_step.score + 1e-9;
  }
  CHECK(ipfp_better >= 1);
  CHECK(uniform_better >= 1);
  CHECK(ipfp_right >= hungarian_right);
}

TEST_CASE("spectral::ipfp validates its input") {
  // Mismatched sizes and duplicated pairs are caller bugs: refuse them instead of reading out of range.
  const Planted p = planted(6, 0.002, 0.02, 11);
  const Eigen::VectorXd uniform = Eigen::VectorXd::Constant(36, 1.0 / 6.0);
  CHECK_THROWS_AS(isoring::spectral::ipfp(p.M, p.candidates, 6, 6, Eigen::VectorXd::Ones(5), {}),
                  std::invalid_argument);
  std::vector<Candidate> duplicated = p.candidates;
  duplicated[1] = duplicated[0];
  CHECK_THROWS_AS(isoring::spectral::ipfp(p.M, duplicated, 6, 6, uniform, {}), std::invalid_argument);
  CHECK_THROWS_AS(isoring::spectral::ipfp(p.M, p.candidates, 5, 6, uniform, {}), std::invalid_argument);
  Eigen::VectorXd bad = uniform;
  bad[3] = std::nan("");
  CHECK_THROWS_AS(isoring::spectral::ipfp(p.M, p.candidates, 6, 6, bad, {}), std::invalid_argument);
}
