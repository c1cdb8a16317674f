// Geodesic distances for many vertex pairs at once, as a dense map's error needs (every source vertex's
// image against its ground-truth image: 28k pairs on a full-resolution TOSCA cat, 52k on michael). A
// propagation that stops at the second vertex costs the area of a disc as wide as the distance, so near
// pairs are cheap and far ones (a mirrored map's direct error) are not. Far pairs are told by landmark
// bounds instead:
//   max_L |d(a, L) - d(b, L)|  <=  d(a, b)  <=  min_L d(a, L) + d(L, b)
// over landmarks L spread by farthest-point sampling. A pair whose lower bound is within `exact_within`
// is measured by a propagation that stops at that radius; a pair beyond it (by the bound or by the
// propagation) takes the middle of max(lower, exact_within) and the upper bound (flagged as estimated).
// So every distance up to `exact_within` is exact, and the others are known to lie beyond it. Pairs that
// share their first vertex (a dense map sends many vertices to one image: 28k to 13k on the cat) are
// measured by one propagation from it, which stops once all of their second vertices are final.
#pragma once

#include "algorithms/geodesic/distance_oracle.h"
#include "algorithms/geometry/vertex_pair.h"

#include <functional>
#include <vector>

namespace isoring::pair_distances {

// Geodesic fields from landmarks spread over the vertices by farthest-point sampling in space (cheap,
// and spread like the geodesic version on these shapes), computed in parallel.
struct Landmarks {
  std::vector<std::vector<double>> fields;
  bool empty() const { return fields.empty(); }
};
Landmarks make_landmarks(const geodesic::DistanceOracle& oracle, const std::vector<Vec3>& positions, int count);

struct Options {
  double exact_within = 0;  // mesh units; pairs known to be farther are estimated (0: all exact)
  bool measure = true;      // false: every pair from the bounds alone (no propagation)
};

struct Result {
  std::vector<double> distances;  // one per pair
  std::vector<char> estimated;    // 1 where the distance is the bounds' middle, not measured
  int n_estimated = 0;
  double lower_sum = 0, upper_sum = 0;  // of the bounds over the pairs (+inf when a pair has none)
};

// Each pair's two vertices (source, target) are on the oracle's mesh. `landmarks` may be empty (then
// every pair is measured). `poll` (may be empty) is called between
// blocks of pairs; it throws to stop.
Result measure(const geodesic::DistanceOracle& oracle, const Landmarks& landmarks, const std::vector<VertexPair>& pairs,
               const Options& options, const std::function<void()>& poll = {});

}  // namespace isoring::pair_distances
