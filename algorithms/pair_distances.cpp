#include "algorithms/pair_distances.h"

#include <oneapi/tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <limits>

namespace isoring::pair_distances {

Result measure(const geodesic::DistanceOracle& oracle, const std::vector<Vec3>& positions, const std::vector<Pair>& pairs,
               const Options& options, const std::function<void()>& poll) {
  const int n_vertices = static_cast<int>(positions.size());
  Result r;
  r.distances.assign(pairs.size(), std::numeric_limits<double>::quiet_NaN());
  r.estimated.assign(pairs.size(), 0);
  // Landmarks by farthest-point sampling in space (cheap, and spread like the geodesic version on
  // these shapes), then their geodesic fields, in parallel.
  std::vector<std::vector<double>> fields;
  if (options.exact_within > 0 && n_vertices > 0 && options.landmarks > 0) {
    std::vector<int> landmarks{0};
    std::vector<double> nearest(static_cast<size_t>(n_vertices), std::numeric_limits<double>::infinity());
    while (static_cast<int>(landmarks.size()) < std::min(options.landmarks, n_vertices)) {
      const Vec3& last = positions[static_cast<size_t>(landmarks.back())];
      int far = -1;
      double far_d = -1;
      for (int v = 0; v < n_vertices; ++v) {
        nearest[v] = std::min(nearest[v], (positions[static_cast<size_t>(v)] - last).squaredNorm());
        if (nearest[v] > far_d) {
          far_d = nearest[v];
          far = v;
        }
      }
      if (far_d <= 0) break;
      landmarks.push_back(far);
    }
    if (poll) poll();
    fields.resize(landmarks.size());
    tbb::parallel_for(size_t{0}, landmarks.size(), [&](size_t l) {
      const int source[1] = {landmarks[l]};
      fields[l] = oracle.from(source);
    });
  }
  constexpr size_t kBlock = 256;
  const size_t blocks = (pairs.size() + kBlock - 1) / kBlock;
  for (size_t first = 0; first < blocks; first += 16) {
    if (poll) poll();
    tbb::parallel_for(first, std::min(blocks, first + 16), [&](size_t b) {
      for (size_t i = b * kBlock; i < std::min(pairs.size(), (b + 1) * kBlock); ++i) {
        const Pair& p = pairs[i];
        double lower = 0, upper = std::numeric_limits<double>::infinity();
        for (const auto& f : fields) {
          const double da = f[p.a], db = f[p.b];
          if (!std::isfinite(da) || !std::isfinite(db)) continue;
          lower = std::max(lower, std::abs(da - db));
          upper = std::min(upper, da + db);
        }
        if (!fields.empty() && lower > options.exact_within && std::isfinite(upper)) {
          r.distances[i] = 0.5 * (lower + upper);
          r.estimated[i] = 1;
        } else {
          r.distances[i] = oracle.between(p.a, p.b);
        }
      }
    });
  }
  for (char e : r.estimated) r.n_estimated += e;
  return r;
}

}  // namespace isoring::pair_distances
