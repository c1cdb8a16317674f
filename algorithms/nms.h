// Non-maximum suppression over geodesic vicinities (thesis section 4.4, Algorithm 1): a vertex is a
// feature when no vertex within the suppression radius scores higher; once found, its vicinity is
// excluded from the rest of the search.
#pragma once

#include "algorithms/distance_oracle.h"

#include <Eigen/Core>

#include <vector>

namespace isoring::nms {

struct Options {
  double radius = 0.0;  // suppression radius; the balls must reach it
  int max_features = 0;  // 0: no cap; otherwise the best-scoring ones are kept
};

// `score` has one entry per ball row (per vertex, or per centre). Ties are broken by the lower row,
// so the result is deterministic. Returns the rows of the features, by decreasing score.
std::vector<int> suppress(const Eigen::VectorXd& score, const geodesic::Balls& balls, const Options& options);

}  // namespace isoring::nms
