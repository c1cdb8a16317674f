#include "algorithms/trilateration.h"

#include <Eigen/Core>
#include <oneapi/tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <limits>

namespace isoring::trilateration {

namespace {

std::vector<std::vector<double>> fields(const geodesic::DistanceOracle& oracle, const std::vector<int>& vertices,
                                        const std::function<void()>& poll) {
  std::vector<std::vector<double>> out(vertices.size());
  tbb::parallel_for(0, static_cast<int>(vertices.size()), [&](int j) {
    if (poll) poll();
    const int src[1] = {vertices[j]};
    out[j] = oracle.from(src);
  });
  return out;
}

double median(std::vector<double> v) {
  if (v.empty()) return 0.0;
  auto mid = v.begin() + v.size() / 2;
  std::nth_element(v.begin(), mid, v.end());
  return *mid;
}

}  // namespace

std::vector<double> anchor_distortion(const std::vector<std::vector<double>>& sf,
                                      const std::vector<std::vector<double>>& tf, const std::vector<Anchor>& anchors,
                                      double floor) {
  const int k = static_cast<int>(anchors.size());
  std::vector<double> out(k, 0.0);
  for (int j = 0; j < k; ++j) {
    std::vector<double> e;
    for (int i = 0; i < k; ++i) {
      if (i == j) continue;
      const double ds = 0.5 * (sf[j][anchors[i].source] + sf[i][anchors[j].source]);
      const double dt = 0.5 * (tf[j][anchors[i].target] + tf[i][anchors[j].target]);
      if (!std::isfinite(ds) || !std::isfinite(dt)) continue;
      e.push_back(std::abs(ds - dt) / (0.5 * (ds + dt) + floor + 1e-300));
    }
    out[j] = median(std::move(e));
  }
  return out;
}

std::vector<int> consistent_anchors(const std::vector<std::vector<double>>& sf,
                                    const std::vector<std::vector<double>>& tf, const std::vector<Anchor>& anchors,
                                    const Options& o) {
  const int k = static_cast<int>(anchors.size());
  // Pairwise distortion between anchors, and a consistency weight from it.
  Eigen::MatrixXd e = Eigen::MatrixXd::Zero(k, k), w = Eigen::MatrixXd::Zero(k, k);
  for (int i = 0; i < k; ++i)
    for (int j = 0; j < k; ++j) {
      if (i == j) continue;
      const double ds = 0.5 * (sf[i][anchors[j].source] + sf[j][anchors[i].source]);
      const double dt = 0.5 * (tf[i][anchors[j].target] + tf[j][anchors[i].target]);
      e(i, j) = (std::isfinite(ds) && std::isfinite(dt)) ? std::abs(ds - dt) / (0.5 * (ds + dt) + o.floor + 1e-300)
                                                         : std::numeric_limits<double>::infinity();
      const double x = e(i, j) / o.outlier_distortion;
      w(i, j) = std::isfinite(x) ? std::exp(-0.5 * x * x) : 0.0;
    }
  // The dominant cluster of mutually consistent anchors (the principal eigenvector of w, as in
  // spectral matching), grown greedily from its strongest member: an anchor joins when its mean
  // distortion against the core is within tolerance. Wrong matches, even many, rarely agree with
  // each other, so they stay out.
  Eigen::VectorXd v = Eigen::VectorXd::Ones(k);
  for (int it = 0; it < 200; ++it) {
    Eigen::VectorXd next = w * v + 1e-3 * v;
    const double norm = next.norm();
    if (norm == 0) break;
    next /= norm;
    const bool done = (next - v).norm() < 1e-10;
    v = next;
    if (done) break;
  }
  std::vector<int> order(k);
  for (int i = 0; i < k; ++i) order[i] = i;
  std::stable_sort(order.begin(), order.end(), [&](int a, int b) { return v[a] > v[b]; });
  std::vector<int> core;
  for (int i : order) {
    double sum = 0;
    for (int c : core) sum += e(i, c);
    if (core.empty() || sum / core.size() <= o.outlier_distortion) core.push_back(i);
  }
  // Too few agree: keep the strongest ones rather than nothing, and let the caller report it.
  for (int i : order) {
    if (static_cast<int>(core.size()) >= std::min(k, o.min_anchors)) break;
    if (std::find(core.begin(), core.end(), i) == core.end()) core.push_back(i);
  }
  std::sort(core.begin(), core.end());
  return core;
}

Placement place(const std::vector<double>& dq, const std::vector<std::vector<double>>& tf, const Options& o,
                int skip) {
  const int k = static_cast<int>(tf.size());
  const int n = k ? static_cast<int>(tf[0].size()) : 0;
  std::vector<double> inv_sigma2(k, 0.0);
  int used = 0;
  for (int j = 0; j < k; ++j) {
    if (j == skip || !std::isfinite(dq[j])) continue;
    const double sigma = o.alpha * dq[j] + o.floor;
    inv_sigma2[j] = sigma > 0 ? 1.0 / (sigma * sigma) : 0.0;
    ++used;
  }
  Placement best{-1, std::numeric_limits<double>::infinity()};
  for (int t = 0; t < n; ++t) {
    double cost = 0;
    for (int j = 0; j < k && cost < best.cost; ++j) {
      if (inv_sigma2[j] == 0.0) continue;
      const double r = dq[j] - tf[j][t];
      cost += r * r * inv_sigma2[j];
    }
    if (cost < best.cost) best = {t, cost};
  }
  if (used > 0) best.cost /= used;
  return best;
}

Result run(const geodesic::DistanceOracle& source, const geodesic::DistanceOracle& target, std::vector<Anchor> anchors,
           const std::vector<int>& queries, const Options& o,
           const std::function<void()>& poll) {
  Result result;
  std::vector<int> sv, tv;
  for (const auto& a : anchors) {
    sv.push_back(a.source);
    tv.push_back(a.target);
  }
  auto sf = fields(source, sv, poll);
  auto tf = fields(target, tv, poll);

  std::vector<int> kept = consistent_anchors(sf, tf, anchors, o);
  std::vector<Anchor> a;
  std::vector<std::vector<double>> s, t;
  for (int i : kept) {
    a.push_back(anchors[i]);
    s.push_back(std::move(sf[i]));
    t.push_back(std::move(tf[i]));
  }

  // Re-place each anchor's image from the others: the target feature a source feature was matched to
  // is near, not at, its true image.
  for (int it = 0; it < o.iterations && a.size() > 1; ++it) {
    std::vector<int> moved(a.size());
    tbb::parallel_for(0, static_cast<int>(a.size()), [&](int j) {
      std::vector<double> dq(a.size());
      for (size_t i = 0; i < a.size(); ++i) dq[i] = s[i][a[j].source];
      moved[j] = place(dq, t, o, j).target;
    });
    std::vector<int> changed;
    for (size_t j = 0; j < a.size(); ++j)
      if (moved[j] >= 0 && moved[j] != a[j].target) {
        a[j].target = moved[j];
        changed.push_back(static_cast<int>(j));
      }
    if (changed.empty()) break;
    std::vector<int> vertices;
    for (int j : changed) vertices.push_back(a[j].target);
    auto fresh = fields(target, vertices, poll);
    for (size_t c = 0; c < changed.size(); ++c) t[changed[c]] = std::move(fresh[c]);
  }

  result.placements.resize(queries.size());
  tbb::parallel_for(0, static_cast<int>(queries.size()), [&](int q) {
    if (poll && q % 32 == 0) poll();
    std::vector<double> dq(a.size());
    for (size_t i = 0; i < a.size(); ++i) dq[i] = s[i][queries[q]];
    result.placements[q] = place(dq, t, o);
  });
  result.anchors = std::move(a);
  return result;
}

}  // namespace isoring::trilateration
