#include "nodes/types.h"

#include <oneapi/tbb/parallel_for.h>

namespace isoring {

std::vector<double> Geodesics::distances_from(std::span<const int> sources) const {
  if (!has_all_pairs()) return oracle->from(sources);
  const size_t nv = static_cast<size_t>(n());
  std::vector<double> d(nv, geodesic::kInf);
  for (int s : sources)
    for (size_t j = 0; j < nv; ++j) d[j] = std::min(d[j], static_cast<double>(all_pairs[s * nv + j]));
  return d;
}

Eigen::MatrixXd Geodesics::among(const std::vector<int>& vertices) const {
  const int k = static_cast<int>(vertices.size());
  Eigen::MatrixXd d(k, k);
  // One propagation per vertex, independent rows: parallel and still deterministic.
  tbb::parallel_for(0, k, [&](int i) {
    const int src[1] = {vertices[i]};
    std::vector<double> row = distances_from(src);
    for (int j = 0; j < k; ++j) d(i, j) = row[vertices[j]];
  });
  return 0.5 * (d + d.transpose());
}

}  // namespace isoring
