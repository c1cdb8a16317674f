#include "algorithms/matching/assignment.h"

#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <random>
#include <stdexcept>
#include <vector>

using isoring::assignment::Candidate;
using isoring::assignment::Result;

namespace {

// Best total over all injective maps from the smaller side into the larger one, by enumeration.
double brute_force_dense(const Eigen::MatrixXd& w) {
  const bool transposed = w.rows() > w.cols();
  const Eigen::MatrixXd a = transposed ? Eigen::MatrixXd(w.transpose()) : w;
  const int nr = static_cast<int>(a.rows());
  const int nc = static_cast<int>(a.cols());
  std::vector<char> used(nc, 0);
  double best = -std::numeric_limits<double>::infinity();
  std::function<void(int, double)> recurse = [&](int i, double sum) {
    if (i == nr) {
      best = std::max(best, sum);
      return;
    }
    for (int j = 0; j < nc; ++j) {
      if (used[j]) continue;
      used[j] = 1;
      recurse(i + 1, sum + a(i, j));
      used[j] = 0;
    }
  };
  recurse(0, 0.0);
  return nr == 0 ? 0.0 : best;
}

// Best total over all matchings that use listed pairs only (any row may stay unassigned).
double brute_force_sparse(int rows, int cols, const std::vector<Candidate>& entries) {
  std::vector<char> used(cols, 0);
  double best = 0.0;
  std::function<void(int, double)> recurse = [&](int i, double sum) {
    if (i == rows) {
      best = std::max(best, sum);
      return;
    }
    recurse(i + 1, sum);
    for (const Candidate& c : entries) {
      if (c.row != i || used[c.col]) continue;
      used[c.col] = 1;
      recurse(i + 1, sum + c.weight);
      used[c.col] = 0;
    }
  };
  recurse(0, 0.0);
  return best;
}

// A result must be a matching, and its total the sum of `weight` over its pairs.
void check_matching(const Result& r, int rows, int cols, const std::function<double(int, int)>& weight) {
  REQUIRE(static_cast<int>(r.row_to_col.size()) == rows);
  std::vector<char> used(cols, 0);
  double total = 0.0;
  for (int i = 0; i < rows; ++i) {
    const int j = r.row_to_col[i];
    if (j < 0) continue;
    REQUIRE(j < cols);
    CHECK_FALSE(used[j]);
    used[j] = 1;
    total += weight(i, j);
  }
  CHECK(r.total == doctest::Approx(total).epsilon(1e-12));
}

// Random sparse candidate lists with some ties, some non-positive weights and a few repeated pairs.
std::vector<Candidate> random_candidates(std::mt19937& rng, int rows, int cols, double density) {
  std::uniform_real_distribution<double> coin(0.0, 1.0);
  std::uniform_int_distribution<int> level(-2, 6);
  std::vector<Candidate> entries;
  for (int i = 0; i < rows; ++i) {
    for (int j = 0; j < cols; ++j) {
      if (coin(rng) < density) entries.push_back({i, j, static_cast<double>(level(rng))});
    }
  }
  std::shuffle(entries.begin(), entries.end(), rng);
  return entries;
}

// The largest listed weight of (i, j), or 0 when unlisted: what solve_max_sparse may collect for the pair.
double listed_weight(const std::vector<Candidate>& entries, int i, int j) {
  double w = -std::numeric_limits<double>::infinity();
  for (const Candidate& c : entries) {
    if (c.row == i && c.col == j) w = std::max(w, c.weight);
  }
  return w;
}

}  // namespace

TEST_CASE("assignment::solve_max matches brute force on small dense problems") {
  // The solver is exact, so on every shape (square, wide, tall) and with heavy ties (integer weights in
  // a tiny range) its total must equal enumeration; tie handling is where augmenting-path codes break.
  std::mt19937 rng(20240611);
  std::uniform_real_distribution<double> real(-5.0, 5.0);
  std::uniform_int_distribution<int> small(0, 2);
  const std::vector<std::pair<int, int>> shapes = {{1, 1}, {2, 2}, {3, 3}, {4, 4}, {5, 5}, {6, 6}, {7, 7}, {3, 6},
                                                   {6, 3}, {2, 5}, {5, 2}, {1, 7}, {7, 1}, {4, 6}, {6, 4}};
  for (const auto& shape : shapes) {
    const int rows = shape.first, cols = shape.second;  // not a structured binding: CAPTURE takes it in a lambda
    const int trials = rows * cols >= 36 ? 3 : 12;
    for (int t = 0; t < trials; ++t) {
      const bool ties = t % 2 == 1;
      Eigen::MatrixXd w(rows, cols);
      for (int i = 0; i < rows; ++i) {
        for (int j = 0; j < cols; ++j) w(i, j) = ties ? small(rng) : real(rng);
      }
      CAPTURE(rows);
      CAPTURE(cols);
      CAPTURE(t);
      const Result r = isoring::assignment::solve_max(w);
      check_matching(r, rows, cols, [&](int i, int j) { return w(i, j); });
      // The short side is assigned completely.
      const long assigned = std::count_if(r.row_to_col.begin(), r.row_to_col.end(), [](int j) { return j >= 0; });
      CHECK(assigned == std::min(rows, cols));
      CHECK(r.total == doctest::Approx(brute_force_dense(w)).epsilon(1e-12));
    }
  }
}

TEST_CASE("assignment::solve_max handles constant, negative and empty matrices") {
  // All-equal weights: every assignment is optimal, the solver must still return a full one.
  const Result same = isoring::assignment::solve_max(Eigen::MatrixXd::Constant(4, 4, 1.5));
  check_matching(same, 4, 4, [](int, int) { return 1.5; });
  CHECK(same.total == doctest::Approx(6.0));
  // Negative weights must still be assigned (the dense problem requires a full assignment).
  Eigen::MatrixXd neg(2, 2);
  neg << -1, -3, -2, -10;
  const Result n = isoring::assignment::solve_max(neg);
  CHECK(n.total == doctest::Approx(-5.0));
  CHECK(n.row_to_col == std::vector<int>{1, 0});
  // Empty sides give a well-formed, empty answer instead of touching memory.
  const Result none = isoring::assignment::solve_max(Eigen::MatrixXd(3, 0));
  CHECK(none.row_to_col == std::vector<int>{-1, -1, -1});
  CHECK(none.total == 0.0);
  CHECK(isoring::assignment::solve_max(Eigen::MatrixXd(0, 0)).row_to_col.empty());
}

TEST_CASE("assignment::solve_max rejects NaN and infinite weights") {
  // A NaN would silently corrupt the Dijkstra comparisons, so it must be refused up front.
  Eigen::MatrixXd w = Eigen::MatrixXd::Ones(3, 3);
  w(1, 2) = std::numeric_limits<double>::quiet_NaN();
  CHECK_THROWS_AS(isoring::assignment::solve_max(w), std::invalid_argument);
  w(1, 2) = -std::numeric_limits<double>::infinity();
  CHECK_THROWS_AS(isoring::assignment::solve_max(w), std::invalid_argument);
}

TEST_CASE("assignment::solve_max_sparse matches brute force over listed pairs") {
  // Unlisted pairs must never be used and non-positive ones never reported, while the total stays optimal.
  std::mt19937 rng(7);
  for (int t = 0; t < 150; ++t) {
    const int rows = 1 + t % 5;
    const int cols = 1 + (t / 5) % 5;
    const double density = 0.2 + 0.15 * (t % 4);
    std::vector<Candidate> entries = random_candidates(rng, rows, cols, density);
    if (t % 7 == 0 && !entries.empty()) entries.push_back({entries[0].row, entries[0].col, entries[0].weight + 1.0});
    CAPTURE(t);
    const Result r = isoring::assignment::solve_max_sparse(rows, cols, entries);
    check_matching(r, rows, cols, [&](int i, int j) { return listed_weight(entries, i, j); });
    for (int i = 0; i < rows; ++i) {
      if (r.row_to_col[i] >= 0) CHECK(listed_weight(entries, i, r.row_to_col[i]) > 0.0);
    }
    CHECK(r.total == doctest::Approx(brute_force_sparse(rows, cols, entries)).epsilon(1e-12));
  }
}

TEST_CASE("assignment::solve_max_sparse edge cases") {
  // No candidates, or none positive: nothing is assigned, and the sizes are still honoured.
  CHECK(isoring::assignment::solve_max_sparse(3, 2, {}).row_to_col == std::vector<int>{-1, -1, -1});
  const Result nonpositive = isoring::assignment::solve_max_sparse(2, 2, {{0, 0, 0.0}, {1, 1, -1.0}});
  CHECK(nonpositive.row_to_col == std::vector<int>{-1, -1});
  CHECK(nonpositive.total == 0.0);
  // Bad indices are caller bugs and must not be clipped silently.
  CHECK_THROWS_AS(isoring::assignment::solve_max_sparse(2, 2, {{0, 2, 1.0}}), std::invalid_argument);
  CHECK_THROWS_AS(isoring::assignment::solve_max_sparse(2, 2, {{0, 0, std::nan("")}}), std::invalid_argument);
  CHECK_THROWS_AS(isoring::assignment::greedy(-1, 2, {}), std::invalid_argument);
}

TEST_CASE("assignment::greedy follows the Leordeanu-Hebert rule") {
  // The textbook failure of greedy: it grabs 10 and blocks the pair of 9s worth 18.
  const std::vector<Candidate> entries = {{0, 0, 10.0}, {0, 1, 9.0}, {1, 0, 9.0}, {1, 1, 0.0}};
  const Result g = isoring::assignment::greedy(2, 2, entries);
  CHECK(g.row_to_col == std::vector<int>{0, -1});
  CHECK(g.total == 10.0);
  const Result opt = isoring::assignment::solve_max_sparse(2, 2, entries);
  CHECK(opt.row_to_col == std::vector<int>{1, 0});
  CHECK(opt.total == 18.0);
  Eigen::MatrixXd dense(2, 2);
  dense << 10, 9, 9, 0;
  CHECK(isoring::assignment::solve_max(dense).total == 18.0);

  // Equal weights go to the earlier entry, so runs are reproducible whatever the sort implementation.
  const Result tie = isoring::assignment::greedy(2, 2, {{1, 1, 5.0}, {0, 1, 5.0}, {0, 0, 5.0}});
  CHECK(tie.row_to_col == std::vector<int>{0, 1});
}

TEST_CASE("assignment::greedy matches its definition and is a 1/2-approximation") {
  // A literal implementation of the rule (scan for the maximum, delete its row and column) pins down the
  // behaviour exactly, including ties; the approximation bound checks it against the optimum.
  std::mt19937 rng(99);
  for (int t = 0; t < 150; ++t) {
    const int rows = 1 + t % 5;
    const int cols = 1 + (t / 5) % 5;
    const std::vector<Candidate> entries = random_candidates(rng, rows, cols, 0.3 + 0.1 * (t % 5));
    std::vector<char> alive(entries.size(), 1);
    std::vector<int> expected(rows, -1);
    for (;;) {
      int best = -1;
      for (int k = 0; k < static_cast<int>(entries.size()); ++k) {
        if (alive[k] && (best < 0 || entries[k].weight > entries[best].weight)) best = k;
      }
      if (best < 0 || entries[best].weight <= 0.0) break;
      expected[entries[best].row] = entries[best].col;
      for (size_t k = 0; k < entries.size(); ++k) {
        if (entries[k].row == entries[best].row || entries[k].col == entries[best].col) alive[k] = 0;
      }
    }
    CAPTURE(t);
    const Result g = isoring::assignment::greedy(rows, cols, entries);
    CHECK(g.row_to_col == expected);
    check_matching(g, rows, cols, [&](int i, int j) { return listed_weight(entries, i, j); });
    const double optimum = brute_force_sparse(rows, cols, entries);
    CHECK(g.total <= optimum + 1e-12);
    CHECK(g.total >= 0.5 * optimum - 1e-12);
  }
}
