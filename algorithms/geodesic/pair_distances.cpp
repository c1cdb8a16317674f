#include "algorithms/geodesic/pair_distances.h"

#include <oneapi/tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <tuple>

namespace isoring::pair_distances {

Landmarks make_landmarks(const geodesic::DistanceOracle& oracle, const std::vector<Vec3>& positions, int count) {
  Landmarks out;
  const int n = static_cast<int>(positions.size());
  if (n == 0 || count <= 0) return out;
  std::vector<int> chosen{0};
  std::vector<double> nearest(static_cast<size_t>(n), std::numeric_limits<double>::infinity());
  while (static_cast<int>(chosen.size()) < std::min(count, n)) {
    const Vec3& last = positions[static_cast<size_t>(chosen.back())];
    int far = -1;
    double far_d = -1;
    for (int v = 0; v < n; ++v) {
      nearest[v] = std::min(nearest[v], (positions[static_cast<size_t>(v)] - last).squaredNorm());
      if (nearest[v] > far_d) {
        far_d = nearest[v];
        far = v;
      }
    }
    if (far_d <= 0) break;
    chosen.push_back(far);
  }
  out.fields.resize(chosen.size());
  tbb::parallel_for(size_t{0}, chosen.size(), [&](size_t l) {
    const int source[1] = {chosen[l]};
    out.fields[l] = oracle.from(source);
  });
  return out;
}

Result measure(const geodesic::DistanceOracle& oracle, const Landmarks& landmarks, const std::vector<VertexPair>& pairs,
               const Options& options, const std::function<void()>& poll) {
  Result r;
  const size_t n = pairs.size();
  r.distances.assign(n, std::numeric_limits<double>::quiet_NaN());
  r.estimated.assign(n, 0);
  std::vector<double> lower(n, 0), upper(n, std::numeric_limits<double>::infinity());
  tbb::parallel_for(size_t{0}, n, [&](size_t i) {
    const VertexPair& p = pairs[i];
    for (const auto& f : landmarks.fields) {
      const double da = f[p.source], db = f[p.target];
      if (!std::isfinite(da) || !std::isfinite(db)) continue;
      lower[i] = std::max(lower[i], std::abs(da - db));
      upper[i] = std::min(upper[i], da + db);
    }
  });
  // A pair without bounds is measured whatever its length; one that may lie within exact_within is
  // measured by a propagation that stops there; the others keep their bounds.
  auto bounded = [&](size_t i) { return !landmarks.empty() && std::isfinite(upper[i]); };
  std::vector<size_t> measured_pairs;
  for (size_t i = 0; i < n; ++i)
    if (!bounded(i) || (options.measure && lower[i] <= options.exact_within)) measured_pairs.push_back(i);
  // Pairs that share a first vertex (a dense map sends many vertices to one image) and a radius share
  // one propagation, which stops once all of their second vertices are final.
  std::sort(measured_pairs.begin(), measured_pairs.end(), [&](size_t a, size_t b) {
    return std::tuple(pairs[a].source, bounded(a), a) < std::tuple(pairs[b].source, bounded(b), b);
  });
  std::vector<size_t> group_begin;
  for (size_t g = 0; g < measured_pairs.size(); ++g)
    if (g == 0 || pairs[measured_pairs[g]].source != pairs[measured_pairs[g - 1]].source ||
        bounded(measured_pairs[g]) != bounded(measured_pairs[g - 1]))
      group_begin.push_back(g);
  group_begin.push_back(measured_pairs.size());
  std::vector<double> measured(n, std::numeric_limits<double>::infinity());
  const size_t groups = group_begin.size() - 1;
  constexpr size_t kGroupsPerPoll = 2048;
  for (size_t first = 0; first < groups; first += kGroupsPerPoll) {
    if (poll) poll();
    tbb::parallel_for(first, std::min(groups, first + kGroupsPerPoll), [&](size_t g) {
      const size_t b = group_begin[g], e = group_begin[g + 1];
      std::vector<int> targets;
      for (size_t j = b; j < e; ++j) targets.push_back(pairs[measured_pairs[j]].target);
      const double within = bounded(measured_pairs[b]) ? options.exact_within : std::numeric_limits<double>::infinity();
      const std::vector<double> d = oracle.many_within(pairs[measured_pairs[b]].source, targets, within);
      for (size_t j = b; j < e; ++j) measured[measured_pairs[j]] = d[j - b];
    });
  }
  for (size_t i = 0; i < n; ++i) {
    if (std::isfinite(measured[i]) || !bounded(i)) {
      r.distances[i] = measured[i];
    } else {
      const double floor = options.measure ? std::max(lower[i], options.exact_within) : lower[i];
      r.distances[i] = 0.5 * (floor + upper[i]);
      r.estimated[i] = 1;
    }
    r.n_estimated += r.estimated[i];
    r.lower_sum += lower[i];
    r.upper_sum += upper[i];
  }
  return r;
}

}  // namespace isoring::pair_distances
