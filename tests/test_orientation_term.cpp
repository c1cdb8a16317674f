// Ren et al.'s orientation term inside ZoomOut's fits: the normal equations it shares with the
// descriptors' functional map (against the energy they come from), and a run from a map that is direct
// on one half of a symmetric creature and mirrored on the other, which the plain fits leave partly on
// both sides and the term takes to one.
#include "algorithms/spectral/commuting_normal.h"
#include "algorithms/spectral/functional_map.h"
#include "algorithms/spectral/laplace.h"
#include "algorithms/geometry/procedural.h"
#include "algorithms/geometry/sampling.h"
#include "algorithms/matching/orientation.h"
#include "algorithms/matching/zoomout.h"
#include "tests/spectra_skip.h"

#include <doctest/doctest.h>

#include <cmath>
#include <random>
#include <stdexcept>
#include <vector>

using namespace isoring;

TEST_CASE("commuting_normal::add: vec(C)^T N vec(C) is the energy it stands for, for any C") {
  std::mt19937 rng(3);
  std::normal_distribution<double> g;
  auto random = [&](int r, int c) {
    Eigen::MatrixXd m(r, c);
    for (int j = 0; j < c; ++j)
      for (int i = 0; i < r; ++i) m(i, j) = g(rng);
    return m;
  };
  const int k = 5;
  const Eigen::MatrixXd a = random(9, k), b = random(k, 7);
  const Eigen::MatrixXd left = a.transpose() * a, right = b * b.transpose();
  std::vector<commuting_normal::Term> terms = {{0.7, random(k, k), random(k, k), 1},
                                               {0.3, random(k, k), random(k, k), -1},
                                               {0.0, random(k, k), random(k, k), 1}};
  Eigen::MatrixXd normal = Eigen::MatrixXd::Zero(k * k, k * k);
  commuting_normal::add(normal, left, right, terms);
  const Eigen::MatrixXd full = normal.selfadjointView<Eigen::Lower>();
  for (int trial = 0; trial < 5; ++trial) {
    const Eigen::MatrixXd c = random(k, k);
    double energy = (c.transpose() * left * c).trace() + (c * right * c.transpose()).trace();
    for (const auto& t : terms)
      if (t.weight > 0) energy += t.weight * (t.p * c - t.sign * c * t.q).squaredNorm();
    const Eigen::Map<const Eigen::VectorXd> x(c.data(), k * k);
    CHECK(x.dot(full * x) == doctest::Approx(energy).epsilon(1e-10));
  }
  // Only the k x k blocks on and below the diagonal are written.
  for (int j = k; j < k * k; ++j) CHECK(normal(0, j) == 0.0);
  terms.push_back({1.0, random(k + 1, k + 1), random(k + 1, k + 1), 1});
  CHECK_THROWS_AS(commuting_normal::add(normal, left, right, terms), std::invalid_argument);
}

TEST_CASE(
    "zoomout::refine: from a map direct on one half of a symmetric creature and mirrored on the other, the "
    "orientation term ends on one side, and on the side asked for when one is fixed, which the plain fits do not "
    "reach") {
  if (testing::skipped_without_spectra()) return;
  procedural::CreatureOptions co{48, 24, 0.0, 0.0};
  co.symmetric = true;
  const Surface a = procedural::creature(co);
  co.bend = 0.6;
  const Surface b = procedural::creature(co);
  const std::vector<int> partner = procedural::mirror_partner(co);
  const auto ba = laplace::smallest_eigenpairs(a, 31), bb = laplace::smallest_eigenpairs(b, 31);
  // The start: the identity on the vertices below their mirror partner's index, the mirror on the rest.
  std::vector<VertexPair> mixed;
  for (int v = 0; v < a.n_vertices(); v += 3) mixed.push_back({v, v < partner[v] ? v : partner[v]});
  const auto samples = sampling::poisson_sample(a, 0.04 * std::sqrt(a.area));
  const auto candidates = sampling::poisson_sample(b, 0.03 * std::sqrt(b.area));
  const orientation::Voter votes(a, b, samples);
  functional_map::Options fo;
  fo.k = 20;
  const auto pa = functional_map::prepare({&a, ba.eigenvalues, ba.vectors}, fo);
  const auto pb = functional_map::prepare({&b, bb.eigenvalues, bb.vectors}, fo);
  zoomout::Options o;
  o.k_end = 30;
  o.starts = 1;
  // The share of samples whose image lies within 0.05 sqrt(area) of the identity's, or of the mirror's.
  auto near = [&](const std::vector<int>& t, bool mirrored) {
    int hits = 0;
    for (size_t i = 0; i < samples.size(); ++i) {
      const int truth = mirrored ? partner[samples[i]] : samples[i];
      hits += (b.positions[t[i]] - b.positions[truth]).norm() <= 0.05 * std::sqrt(b.area);
    }
    return static_cast<double>(hits) / samples.size();
  };
  const auto plain = zoomout::refine(ba.vectors, bb.vectors, {mixed}, samples, candidates, {}, o);
  o.orientation.source = &pa.orientation;
  o.orientation.target = &pb.orientation;
  o.orientation.weight = 0.01;
  o.orientation.max_k = 20;
  o.orientation.vote = [&](const std::vector<int>& t) { return votes.mean_vote(t); };
  const auto oriented = zoomout::refine(ba.vectors, bb.vectors, {mixed}, samples, candidates, {}, o);
  const double plain_vote = votes.mean_vote(plain.sample_targets);
  const double oriented_vote = votes.mean_vote(oriented.sample_targets);
  const bool mirrored = oriented_vote < 0;
  MESSAGE("plain fits: vote " << plain_vote << ", " << near(plain.sample_targets, false) << " near the identity, "
                              << near(plain.sample_targets, true) << " near the mirror; with the term: vote "
                              << oriented_vote << ", " << near(oriented.sample_targets, false) << " and "
                              << near(oriented.sample_targets, true));
  CHECK(std::abs(oriented_vote) > 0.5);
  CHECK(near(oriented.sample_targets, mirrored) > 0.9);
  CHECK(near(oriented.sample_targets, !mirrored) < 0.5 * near(oriented.sample_targets, mirrored));
  // The plain fits end mixed or on the term's side (with even samples, on the mirror), never on the other.
  CHECK(plain_vote * oriented_vote >= -0.25);
  CHECK(near(plain.sample_targets, !mirrored) < 0.5);
  // A side fixed in advance overrides the vote: asked for the other side, the run ends there.
  o.orientation.sides = {mirrored ? 1 : -1};
  const auto other = zoomout::refine(ba.vectors, bb.vectors, {mixed}, samples, candidates, {}, o);
  const double other_vote = votes.mean_vote(other.sample_targets);
  MESSAGE("the other side fixed: vote " << other_vote << ", " << near(other.sample_targets, !mirrored) << " near it");
  CHECK((mirrored ? other_vote > 0.5 : other_vote < -0.5));
  CHECK(near(other.sample_targets, !mirrored) > 0.9);
  o.orientation.sides = {1, 1};  // one per hypothesis
  CHECK_THROWS_AS(zoomout::refine(ba.vectors, bb.vectors, {mixed}, samples, candidates, {}, o), std::invalid_argument);
  o.orientation.sides.clear();
  // Operators smaller than the fits that would use them are refused.
  o.orientation.max_k = 25;
  CHECK_THROWS_AS(zoomout::refine(ba.vectors, bb.vectors, {mixed}, samples, candidates, {}, o), std::invalid_argument);
}
