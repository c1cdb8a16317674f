#include "algorithms/affinity.h"

#include <oneapi/tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <numeric>
#include <set>

namespace isoring::affinity {

double first_order(const Eigen::RowVectorXd& a, const Eigen::RowVectorXd& b, double sd1) {
  return std::exp(-(a - b).squaredNorm() / (2 * sd1 * sd1));
}

size_t matrix_bytes(const Eigen::SparseMatrix<double>& m) {
  return static_cast<size_t>(m.nonZeros()) * (sizeof(double) + sizeof(int)) + (m.outerSize() + 1) * sizeof(int);
}

namespace {

// The k targets most alike each source and the k sources most alike each target, so that a feature
// with no good partner on one side still gets its best ones from the other.
std::vector<std::pair<int, int>> candidate_pairs(const Eigen::MatrixXd& w, int k) {
  const int ns = static_cast<int>(w.rows()), nt = static_cast<int>(w.cols());
  std::set<std::pair<int, int>> pairs;
  if (k <= 0 || k >= nt) {
    for (int i = 0; i < ns; ++i)
      for (int a = 0; a < nt; ++a) pairs.insert({i, a});
  } else {
    std::vector<int> order(nt);
    for (int i = 0; i < ns; ++i) {
      std::iota(order.begin(), order.end(), 0);
      std::partial_sort(order.begin(), order.begin() + k, order.end(),
                        [&](int a, int b) { return w(i, a) > w(i, b) || (w(i, a) == w(i, b) && a < b); });
      for (int j = 0; j < k; ++j) pairs.insert({i, order[j]});
    }
    const int ks = std::min(k, ns);
    std::vector<int> rows(ns);
    for (int a = 0; a < nt; ++a) {
      std::iota(rows.begin(), rows.end(), 0);
      std::partial_sort(rows.begin(), rows.begin() + ks, rows.end(),
                        [&](int i, int j) { return w(i, a) > w(j, a) || (w(i, a) == w(j, a) && i < j); });
      for (int j = 0; j < ks; ++j) pairs.insert({rows[j], a});
    }
  }
  return {pairs.begin(), pairs.end()};
}

}  // namespace

Result build(const Eigen::MatrixXd& ss, const Eigen::MatrixXd& ts, const Eigen::MatrixXd& sd,
             const Eigen::MatrixXd& td, const Options& o) {
  const int ns = static_cast<int>(ss.rows()), nt = static_cast<int>(ts.rows());
  Eigen::MatrixXd w(ns, nt);
  for (int i = 0; i < ns; ++i)
    for (int a = 0; a < nt; ++a) w(i, a) = first_order(ss.row(i), ts.row(a), o.sd1);

  Result r;
  for (const auto& [i, a] : candidate_pairs(w, o.candidates_per_feature)) r.candidates.push_back({i, a, w(i, a)});
  const int n = static_cast<int>(r.candidates.size());

  // Row p holds its entries with q > p; rows are computed independently and concatenated in order.
  std::vector<std::vector<Eigen::Triplet<double>>> rows(n);
  const bool pairwise = o.order != Order::first;
  tbb::parallel_for(0, n, [&](int p) {
    const Candidate& cp = r.candidates[p];
    auto& row = rows[p];
    const double diagonal = o.order == Order::second ? 0.0 : cp.first_order;
    if (diagonal > 0) row.emplace_back(p, p, diagonal);
    if (!pairwise) return;
    for (int q = p + 1; q < n; ++q) {
      const Candidate& cq = r.candidates[q];
      const bool conflict = cp.source == cq.source || cp.target == cq.target;
      if (conflict && !o.literal_conflicts) continue;
      const double ds = sd(cp.source, cq.source), dt = td(cp.target, cq.target);
      if (!std::isfinite(ds) || !std::isfinite(dt)) continue;  // different components
      double sigma = o.sd2;
      if (o.tolerance == Tolerance::distortion) {
        const double rel = o.sd2 * 0.5 * (ds + dt);
        sigma = std::sqrt(rel * rel + o.sd2_floor * o.sd2_floor);
      }
      const double diff = ds - dt;
      const double value = sigma > 0 ? std::exp(-diff * diff / (2 * sigma * sigma)) : (diff == 0 ? 1.0 : 0.0);
      if (value >= o.cutoff) row.emplace_back(p, q, value);
    }
  });
  std::vector<Eigen::Triplet<double>> triplets;
  size_t total = 0;
  for (const auto& row : rows) total += row.size();
  triplets.reserve(2 * total);
  for (auto& row : rows) {
    for (const auto& t : row) {
      triplets.push_back(t);
      if (t.row() != t.col()) triplets.emplace_back(t.col(), t.row(), t.value());
    }
    std::vector<Eigen::Triplet<double>>().swap(row);
  }
  r.matrix.resize(n, n);
  r.matrix.setFromTriplets(triplets.begin(), triplets.end());
  return r;
}

}  // namespace isoring::affinity
