#include "algorithms/matching/affinity.h"

#include <oneapi/tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <set>

namespace isoring::affinity {

double first_order(const Eigen::RowVectorXd& a, const Eigen::RowVectorXd& b, double sd1) {
  return std::exp(-(a - b).squaredNorm() / (2 * sd1 * sd1));
}

Estimate estimate(size_t n_source, size_t n_target, const Options& options) {
  Estimate e;
  e.candidates = options.candidates_per_feature > 0
                     ? 2.0 * options.candidates_per_feature * static_cast<double>(std::max(n_source, n_target))
                     : static_cast<double>(n_source) * static_cast<double>(n_target);
  e.worst_mib = e.candidates * e.candidates * 6.0 / (1024.0 * 1024.0);
  return e;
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

Result build(const Eigen::MatrixXd& ss, const Eigen::MatrixXd& ts, const Eigen::MatrixXd& sd, const Eigen::MatrixXd& td,
             const Options& o) {
  const int ns = static_cast<int>(ss.rows()), nt = static_cast<int>(ts.rows());
  Eigen::MatrixXd w(ns, nt);
  for (int i = 0; i < ns; ++i)
    for (int a = 0; a < nt; ++a) w(i, a) = first_order(ss.row(i), ts.row(a), o.sd1);

  Result r;
  for (const auto& [i, a] : candidate_pairs(w, o.candidates_per_feature)) r.candidates.push_back({i, a, w(i, a)});
  const int n = static_cast<int>(r.candidates.size());

  // Rows hold their entries right of the diagonal, computed independently; the matrix is symmetric,
  // so the left parts are the mirror image, filled while laying rows end to end as compressed columns.
  std::vector<std::vector<std::pair<int, double>>> upper(n);
  const bool pairwise = o.order != Order::first;
  // exp(-x) >= cutoff  <=>  x <= log(1/cutoff): most pairs are rejected before calling exp.
  const double max_exponent = o.cutoff > 0 ? std::log(1.0 / o.cutoff) : std::numeric_limits<double>::infinity();
  if (pairwise)
    tbb::parallel_for(0, n, [&](int p) {
      const Candidate& cp = r.candidates[p];
      auto& row = upper[p];
      for (int q = p + 1; q < n; ++q) {
        const Candidate& cq = r.candidates[q];
        const bool conflict = cp.source == cq.source || cp.target == cq.target;
        if (conflict && !o.literal_conflicts) continue;
        const double ds = sd(cp.source, cq.source), dt = td(cp.target, cq.target);
        if (!std::isfinite(ds) || !std::isfinite(dt)) continue;  // different components
        double sigma2 = o.sd2 * o.sd2;
        if (o.tolerance == Tolerance::distortion) {
          const double rel = o.sd2 * 0.5 * (ds + dt);
          sigma2 = rel * rel + o.sd2_floor * o.sd2_floor;
        }
        const double diff = ds - dt;
        double value;
        if (sigma2 > 0) {
          const double exponent = diff * diff / (2 * sigma2);
          if (exponent > max_exponent) continue;
          value = std::exp(-exponent);
        } else {
          value = diff == 0 ? 1.0 : 0.0;
        }
        if (value >= o.cutoff && value > 0) row.emplace_back(q, value);
      }
    });
  std::vector<int> count(n, 0);
  for (int p = 0; p < n; ++p) {
    count[p] += static_cast<int>(upper[p].size());
    for (const auto& [q, v] : upper[p]) ++count[q];
    const double diagonal = o.order == Order::second ? 0.0 : r.candidates[p].first_order;
    if (diagonal > 0) ++count[p];
  }
  r.matrix.resize(n, n);
  r.matrix.resizeNonZeros(static_cast<Eigen::Index>(std::accumulate(count.begin(), count.end(), size_t{0})));
  int* outer = r.matrix.outerIndexPtr();
  int* inner = r.matrix.innerIndexPtr();
  double* values = r.matrix.valuePtr();
  outer[0] = 0;
  for (int p = 0; p < n; ++p) outer[p + 1] = outer[p] + count[p];
  // Column p: first the mirrored entries (rows q < p, in increasing q), then the diagonal, then its own
  // upper entries (increasing); so every column's rows are sorted.
  std::vector<int> cursor(outer, outer + n);
  for (int p = 0; p < n; ++p) {
    const double diagonal = o.order == Order::second ? 0.0 : r.candidates[p].first_order;
    if (diagonal > 0) {
      inner[cursor[p]] = p;
      values[cursor[p]++] = diagonal;
    }
    for (const auto& [q, v] : upper[p]) {
      inner[cursor[p]] = q;
      values[cursor[p]++] = v;
      inner[cursor[q]] = p;
      values[cursor[q]++] = v;
    }
    std::vector<std::pair<int, double>>().swap(upper[p]);
  }
  return r;
}

}  // namespace isoring::affinity
