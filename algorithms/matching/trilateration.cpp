#include "algorithms/matching/trilateration.h"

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

}  // namespace

Eigen::MatrixXd pairwise_distortion(const std::vector<std::vector<double>>& sf,
                                    const std::vector<std::vector<double>>& tf, const std::vector<VertexPair>& anchors,
                                    double floor) {
  const int k = static_cast<int>(anchors.size());
  Eigen::MatrixXd e = Eigen::MatrixXd::Zero(k, k);
  for (int i = 0; i < k; ++i)
    for (int j = i + 1; j < k; ++j) {
      const double ds = 0.5 * (sf[i][anchors[j].source] + sf[j][anchors[i].source]);
      const double dt = 0.5 * (tf[i][anchors[j].target] + tf[j][anchors[i].target]);
      const double d = (std::isfinite(ds) && std::isfinite(dt)) ? std::abs(ds - dt) / (0.5 * (ds + dt) + floor + 1e-300)
                                                                : std::numeric_limits<double>::infinity();
      e(i, j) = e(j, i) = d;
    }
  return e;
}

std::vector<int> grow_group(const Eigen::MatrixXd& e, int seed, double tolerance) {
  const int k = static_cast<int>(e.rows());
  std::vector<double> sum(k, 0.0);
  std::vector<char> in(k, 0);
  std::vector<int> group;
  auto add = [&](int i) {
    group.push_back(i);
    in[i] = 1;
    for (int q = 0; q < k; ++q) sum[q] += e(i, q);
  };
  add(seed);
  while (true) {
    int best = -1;
    double best_mean = tolerance;
    for (int q = 0; q < k; ++q) {
      if (in[q]) continue;
      const double mean = sum[q] / group.size();
      if (mean <= best_mean && (best < 0 || mean < best_mean)) {
        best_mean = mean;
        best = q;
      }
    }
    if (best < 0) break;
    add(best);
  }
  std::sort(group.begin(), group.end());
  return group;
}

std::vector<std::vector<int>> candidate_groups(const Eigen::MatrixXd& e, const Options& o) {
  const int k = static_cast<int>(e.rows());
  if (k == 0) return {};
  // The anchor most consistent with all others seeds the first group, as in spectral matching.
  Eigen::MatrixXd w(k, k);
  for (int i = 0; i < k; ++i)
    for (int j = 0; j < k; ++j) {
      const double x = e(i, j) / o.outlier_distortion;
      w(i, j) = (i != j && std::isfinite(x)) ? std::exp(-0.5 * x * x) : 0.0;
    }
  Eigen::VectorXd v = Eigen::VectorXd::Ones(k);
  for (int it = 0; it < 200; ++it) {
    Eigen::VectorXd next = w * v + 1e-3 * v;
    if (next.norm() == 0) break;
    next.normalize();
    const bool done = (next - v).norm() < 1e-10;
    v = next;
    if (done) break;
  }
  // First hypothesis: anchors in the eigenvector's order, each joining when its mean distortion
  // against those already in is within tolerance.
  std::vector<int> ranked(k);
  for (int i = 0; i < k; ++i) ranked[i] = i;
  std::stable_sort(ranked.begin(), ranked.end(), [&](int a, int b) { return v[a] > v[b]; });
  std::vector<int> core;
  for (int i : ranked) {
    double sum = 0;
    for (int c : core) sum += e(i, c);
    if (core.empty() || sum / core.size() <= o.outlier_distortion) core.push_back(i);
  }
  std::sort(core.begin(), core.end());

  std::vector<std::vector<int>> groups(k);
  tbb::parallel_for(0, k, [&](int seed) { groups[seed] = grow_group(e, seed, o.outlier_distortion); });
  std::vector<std::vector<int>> out{core};
  std::vector<int> order(k);
  for (int i = 0; i < k; ++i) order[i] = i;
  std::stable_sort(order.begin(), order.end(), [&](int a, int b) { return groups[a].size() > groups[b].size(); });
  for (int seed : order) {
    if (static_cast<int>(out.size()) >= std::max(1, o.hypotheses)) break;
    if (static_cast<int>(groups[seed].size()) < std::min(k, o.min_anchors)) break;
    if (std::find(out.begin(), out.end(), groups[seed]) == out.end()) out.push_back(groups[seed]);
  }
  // Too few agree for any group: the strongest group still stands, and the caller reports its size.
  return out;
}

Placement place(const std::vector<double>& dq, const std::vector<std::vector<double>>& tf, const Options& o, int skip) {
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

Result run(const geodesic::DistanceOracle& source, const geodesic::DistanceOracle& target,
           std::vector<VertexPair> anchors, const std::vector<int>& queries, const Options& o,
           const std::function<void()>& poll, const std::vector<std::vector<int>>& given_groups) {
  Result result;
  std::vector<int> sv, tv;
  for (const auto& a : anchors) {
    sv.push_back(a.source);
    tv.push_back(a.target);
  }
  auto sf = fields(source, sv, poll);
  auto tf = fields(target, tv, poll);

  // Each group is a hypothesis; the one whose placements of the queries fit best wins.
  const auto groups =
      given_groups.empty() ? candidate_groups(pairwise_distortion(sf, tf, anchors, o.floor), o) : given_groups;
  auto mean_cost = [&](const std::vector<int>& group) {
    std::vector<std::vector<double>> t;
    for (int i : group) t.push_back(tf[i]);
    std::vector<double> costs(queries.size());
    tbb::parallel_for(0, static_cast<int>(queries.size()), [&](int q) {
      std::vector<double> dq;
      for (int i : group) dq.push_back(sf[i][queries[q]]);
      costs[q] = place(dq, t, o).cost;
    });
    double sum = 0;
    for (double c : costs) sum += c;
    return costs.empty() ? 0.0 : sum / costs.size();
  };
  size_t best = 0;
  double best_cost = std::numeric_limits<double>::infinity();
  for (size_t g = 0; g < groups.size(); ++g) {
    if (poll) poll();
    const double c = mean_cost(groups[g]);
    if (c < best_cost) {
      best_cost = c;
      best = g;
    }
  }
  result.hypotheses = static_cast<int>(groups.size());
  result.winning_cost = std::isfinite(best_cost) ? best_cost : 0.0;

  std::vector<VertexPair> a;
  std::vector<std::vector<double>> s, t;
  if (!groups.empty())
    for (int i : groups[best]) {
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
