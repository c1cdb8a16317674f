// Non-maximum suppression over geodesic vicinities (thesis section 4.4, Algorithm 1): a vertex is a
// feature when no vertex within the suppression radius scores higher; once found, its vicinity is
// excluded from the rest of the search.
#pragma once

#include "algorithms/geodesic/distance_oracle.h"

#include <Eigen/Core>

#include <vector>

namespace isoring::nms {

struct Options {
  double radius = 0.0;   // suppression radius; the balls must reach it
  int max_features = 0;  // 0: no cap; otherwise a spread-out subset (see spread)
};

// `score` has one entry per ball row (per vertex, or per centre). Ties are broken by the lower row,
// so the result is deterministic. Returns the rows of the features, by decreasing score.
// `positions` (may be empty) are the rows' centre positions, used to spread a capped set: the
// best-scoring feature first, then repeatedly the one farthest (in space) from those kept. Keeping the
// best-scoring ones instead would crowd them where the surface is most curved and leave regions bare.
std::vector<int> suppress(const Eigen::VectorXd& score, const geodesic::Balls& balls, const Options& options,
                          const std::vector<Vec3>& positions = {});

// The `count` rows of `features` (by decreasing score) spread out by farthest-point selection.
std::vector<int> spread(const std::vector<int>& features, const std::vector<Vec3>& positions, int count);

}  // namespace isoring::nms
