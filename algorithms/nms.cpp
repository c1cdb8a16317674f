#include "algorithms/nms.h"

#include <oneapi/tbb/parallel_for.h>

#include <algorithm>
#include <numeric>

namespace isoring::nms {

std::vector<int> suppress(const Eigen::VectorXd& score, const geodesic::Balls& balls, const Options& options) {
  const int n = static_cast<int>(score.size());
  // a beats b: a higher score, or an equal one and a lower index.
  auto beats = [&](int a, int b) { return score[a] > score[b] || (score[a] == score[b] && a < b); };

  // Local maxima are independent of one another, so they are found in parallel.
  std::vector<char> is_max(n, 0);
  tbb::parallel_for(0, n, [&](int v) {
    bool best = true;
    for (const auto& r : balls.row(v))
      if (r.distance <= options.radius && r.vertex != v && beats(r.vertex, v)) {
        best = false;
        break;
      }
    is_max[v] = best;
  });

  // The exclusion step, in the thesis's vertex order: a maximum inside an earlier feature's vicinity
  // is dropped. Strict maxima never fall in each other's vicinity, but fast marching distances are
  // not exactly symmetric, so this keeps features at least a radius apart.
  std::vector<char> excluded(n, 0);
  std::vector<int> features;
  for (int v = 0; v < n; ++v) {
    if (!is_max[v] || excluded[v]) continue;
    features.push_back(v);
    for (const auto& r : balls.row(v))
      if (r.distance <= options.radius) excluded[r.vertex] = 1;
  }
  std::sort(features.begin(), features.end(), beats);
  if (options.max_features > 0 && static_cast<int>(features.size()) > options.max_features)
    features.resize(options.max_features);
  return features;
}

}  // namespace isoring::nms
