// Geodesic distances for many vertex pairs at once, as a dense map's error needs (every source vertex's
// image against its ground-truth image: 28k pairs on a full-resolution TOSCA cat). A propagation that
// stops at the second vertex costs the area of a disc as wide as the distance, so near pairs are cheap
// and far ones (a mirrored map's direct error) are not. Far pairs are told by landmark bounds instead:
//   max_L |d(a, L) - d(b, L)|  <=  d(a, b)  <=  min_L d(a, L) + d(L, b)
// over landmarks L spread by farthest-point sampling. A pair whose lower bound is within `exact_within` is measured exactly;
// beyond it, the distance is the middle of the bounds (flagged as estimated). So every distance up to
// `exact_within` is exact, and the others are known to lie beyond it.
#pragma once

#include "algorithms/distance_oracle.h"

#include <functional>
#include <vector>

namespace isoring::pair_distances {

struct Pair {
  int a;
  int b;
};

struct Options {
  double exact_within = 0;  // mesh units; pairs known to be farther are estimated (0: all exact)
  int landmarks = 24;       // farthest-point landmarks for the bounds
};

struct Result {
  std::vector<double> distances;  // one per pair
  std::vector<char> estimated;    // 1 where the distance is the bounds' middle, not measured
  int n_estimated = 0;
};

// positions: the mesh's vertices (the landmarks are spread over them). `poll` (may be empty) is called
// between blocks of pairs; it throws to stop.
Result measure(const geodesic::DistanceOracle& oracle, const std::vector<Vec3>& positions, const std::vector<Pair>& pairs,
               const Options& options, const std::function<void()>& poll = {});

}  // namespace isoring::pair_distances
