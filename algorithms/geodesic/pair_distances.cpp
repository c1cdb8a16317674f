#include "algorithms/geodesic/pair_distances.h"

#include <oneapi/tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <limits>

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
  r.distances.assign(pairs.size(), std::numeric_limits<double>::quiet_NaN());
  r.estimated.assign(pairs.size(), 0);
  std::vector<double> lower(pairs.size(), 0), upper(pairs.size(), std::numeric_limits<double>::infinity());
  constexpr size_t kBlock = 256;
  const size_t blocks = (pairs.size() + kBlock - 1) / kBlock;
  for (size_t first = 0; first < blocks; first += 16) {
    if (poll) poll();
    tbb::parallel_for(first, std::min(blocks, first + 16), [&](size_t b) {
      for (size_t i = b * kBlock; i < std::min(pairs.size(), (b + 1) * kBlock); ++i) {
        const VertexPair& p = pairs[i];
        for (const auto& f : landmarks.fields) {
          const double da = f[p.source], db = f[p.target];
          if (!std::isfinite(da) || !std::isfinite(db)) continue;
          lower[i] = std::max(lower[i], std::abs(da - db));
          upper[i] = std::min(upper[i], da + db);
        }
        const bool bounded = !landmarks.empty() && std::isfinite(upper[i]);
        double measured = std::numeric_limits<double>::infinity();
        if (!bounded)
          measured = oracle.between(p.source, p.target);
        else if (options.measure && lower[i] <= options.exact_within)
          // Measured when it may lie within exact_within, by a propagation that stops there.
          measured = oracle.between_within(p.source, p.target, options.exact_within);
        if (std::isfinite(measured) || !bounded) {
          r.distances[i] = measured;
        } else {
          const double floor = options.measure ? std::max(lower[i], options.exact_within) : lower[i];
          r.distances[i] = 0.5 * (floor + upper[i]);
          r.estimated[i] = 1;
        }
      }
    });
  }
  for (size_t i = 0; i < pairs.size(); ++i) {
    r.n_estimated += r.estimated[i];
    r.lower_sum += lower[i];
    r.upper_sum += upper[i];
  }
  return r;
}

}  // namespace isoring::pair_distances
