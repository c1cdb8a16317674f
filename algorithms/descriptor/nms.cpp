#include "algorithms/descriptor/nms.h"

#include <oneapi/tbb/parallel_for.h>

#include <algorithm>
#include <limits>
#include <numeric>

namespace isoring::nms {

std::vector<int> spread(const std::vector<int>& features, const std::vector<Vec3>& positions, int count) {
  const int n = static_cast<int>(features.size());
  if (count >= n) return features;
  std::vector<double> gap(n, std::numeric_limits<double>::infinity());
  std::vector<char> kept(n, 0);
  int next = 0;  // the best-scoring one
  for (int k = 0; k < count; ++k) {
    kept[next] = 1;
    for (int i = 0; i < n; ++i) gap[i] = std::min(gap[i], (positions[i] - positions[next]).norm());
    next = -1;
    for (int i = 0; i < n; ++i)
      if (!kept[i] && (next < 0 || gap[i] > gap[next])) next = i;
    if (next < 0) break;
  }
  std::vector<int> out;
  for (int i = 0; i < n; ++i)
    if (kept[i]) out.push_back(features[i]);  // still by decreasing score
  return out;
}

std::vector<int> suppress(const Eigen::VectorXd& score, const geodesic::Balls& balls, const Options& options,
                          const std::vector<Vec3>& positions) {
  const int rows = static_cast<int>(score.size());
  // a beats b: a higher score, or an equal one and a lower row.
  auto beats = [&](int a, int b) { return score[a] > score[b] || (score[a] == score[b] && a < b); };
  // Vertex -> row, for the vertices that are centres.
  std::vector<int> row_of(balls.centres.empty() ? 0 : balls.n_vertices, -1);
  for (int r = 0; r < static_cast<int>(balls.centres.size()); ++r) row_of[balls.centres[r]] = r;
  auto row_at = [&](int vertex) { return balls.centres.empty() ? vertex : row_of[vertex]; };

  // Local maxima are independent of one another, so they are found in parallel.
  std::vector<char> is_max(rows, 0);
  tbb::parallel_for(0, rows, [&](int r) {
    bool best = true;
    for (const auto& x : balls.row(r)) {
      const int other = row_at(x.vertex);
      if (x.distance <= options.radius && other >= 0 && other != r && beats(other, r)) {
        best = false;
        break;
      }
    }
    is_max[r] = best;
  });

  // The exclusion step, in the thesis's order: a maximum inside an earlier feature's vicinity is
  // dropped. Strict maxima never fall in each other's vicinity, but fast marching distances are not
  // exactly symmetric, so this keeps features at least a radius apart.
  std::vector<char> excluded(rows, 0);
  std::vector<int> features;
  for (int r = 0; r < rows; ++r) {
    if (!is_max[r] || excluded[r]) continue;
    features.push_back(r);
    for (const auto& x : balls.row(r)) {
      const int other = row_at(x.vertex);
      if (x.distance <= options.radius && other >= 0) excluded[other] = 1;
    }
  }
  std::sort(features.begin(), features.end(), beats);
  if (options.max_features > 0 && static_cast<int>(features.size()) > options.max_features) {
    if (positions.empty()) {
      features.resize(options.max_features);
    } else {
      std::vector<Vec3> at;
      for (int r : features) at.push_back(positions[balls.centre(r)]);
      features = spread(features, at, options.max_features);
    }
  }
  return features;
}

}  // namespace isoring::nms
