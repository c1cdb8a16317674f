#include "algorithms/matching/consensus.h"

#include <oneapi/tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <numeric>

namespace isoring::consensus {

namespace {

double distortion(double ds, double dt, double floor) {
  if (!std::isfinite(ds) || !std::isfinite(dt)) return std::numeric_limits<double>::infinity();
  return std::abs(ds - dt) / (0.5 * (ds + dt) + floor + 1e-300);
}

// Grows one group from `seed`: repeatedly adds the compatible candidate with the smallest mean
// distortion against the group, while that mean is within tolerance.
std::vector<int> grow_from(int seed, const std::vector<affinity::Candidate>& c, const Eigen::VectorXd& scores,
                           const Eigen::MatrixXd& sd, const Eigen::MatrixXd& td, const Options& o, int ns, int nt) {
  const int n = static_cast<int>(c.size());
  std::vector<double> sum(n, 0.0);
  std::vector<char> blocked(n, 0);
  std::vector<char> source_used(ns, 0), target_used(nt, 0);
  std::vector<int> group;
  auto add = [&](int k) {
    group.push_back(k);
    source_used[c[k].source] = target_used[c[k].target] = 1;
    for (int q = 0; q < n; ++q) {
      if (blocked[q]) continue;
      if (source_used[c[q].source] || target_used[c[q].target]) {
        blocked[q] = 1;
        continue;
      }
      sum[q] += distortion(sd(c[k].source, c[q].source), td(c[k].target, c[q].target), o.floor);
    }
  };
  add(seed);
  while (true) {
    int best = -1;
    double best_mean = o.tolerance;
    for (int q = 0; q < n; ++q) {
      if (blocked[q]) continue;
      const double mean = sum[q] / group.size();
      if (mean < best_mean || (mean == best_mean && best >= 0 && scores[q] > scores[best])) {
        best_mean = mean;
        best = q;
      }
    }
    if (best < 0) break;
    add(best);
  }
  return group;
}

}  // namespace

Result grow(const std::vector<affinity::Candidate>& c, const Eigen::VectorXd& scores, const Eigen::MatrixXd& sd,
            const Eigen::MatrixXd& td, const Options& o) {
  Result r;
  const int n = static_cast<int>(c.size());
  if (n == 0) return r;
  std::vector<int> order(n);
  std::iota(order.begin(), order.end(), 0);
  const int seeds = std::min(n, std::max(1, o.seeds));
  std::partial_sort(order.begin(), order.begin() + seeds, order.end(),
                    [&](int a, int b) { return scores[a] > scores[b] || (scores[a] == scores[b] && a < b); });
  const int ns = static_cast<int>(sd.rows()), nt = static_cast<int>(td.rows());
  std::vector<std::vector<int>> groups(seeds);
  tbb::parallel_for(0, seeds, [&](int s) { groups[s] = grow_from(order[s], c, scores, sd, td, o, ns, nt); });
  // The largest group wins; ties go to the stronger seed, so the result is deterministic.
  for (auto& g : groups) std::sort(g.begin(), g.end());
  std::vector<int> by_size(seeds);
  std::iota(by_size.begin(), by_size.end(), 0);
  std::stable_sort(by_size.begin(), by_size.end(), [&](int a, int b) { return groups[a].size() > groups[b].size(); });
  for (int s : by_size)
    if (std::find(r.groups.begin(), r.groups.end(), groups[s]) == r.groups.end()) r.groups.push_back(groups[s]);
  r.chosen = r.groups.front();
  r.seed = order[by_size.front()];
  r.hypotheses = seeds;
  return r;
}

}  // namespace isoring::consensus
