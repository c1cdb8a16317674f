// Geodesic trilateration: placing points on the target from a few trusted correspondences (anchors).
// A source point q goes to the target vertex t whose geodesic distances to the anchors' images best
// agree with q's distances to the anchors:
//   t(q) = argmin_t  sum_j ((dS_j(q) - dT_j(t)) / sigma_j(q))^2,  sigma_j(q) = alpha * dS_j(q) + floor
// (near anchors are trusted more: distortion grows with distance). Anchors that disagree with the
// others (wrong matches) are dropped first. This moves matches off the target features onto any
// target vertex, which is what repeatability limits: features seldom sit at each other's images.
#pragma once

#include "algorithms/distance_oracle.h"

#include <functional>
#include <vector>

namespace isoring::trilateration {

struct Anchor {
  int source;
  int target;
};

struct Options {
  double alpha = 0.1;         // relative distortion tolerated, per unit of distance
  double floor = 0.0;         // mesh units; the smallest sigma
  double outlier_distortion = 0.15;  // relative distortion between anchors that still counts as agreement
  int min_anchors = 4;        // never drop below this many
  int iterations = 2;         // re-placements of the anchors' images (leave-one-out) before the queries
};

struct Placement {
  int target;
  double cost;  // mean squared normalized residual at the chosen vertex
};

// Median pairwise distortion of each anchor against the others,
// |D_S(j,k) - D_T(j,k)| / ((D_S(j,k) + D_T(j,k)) / 2 + floor).
std::vector<double> anchor_distortion(const std::vector<std::vector<double>>& source_fields,
                                      const std::vector<std::vector<double>>& target_fields,
                                      const std::vector<Anchor>& anchors, double floor);

// Indices (ascending) of the largest mutually consistent group of anchors: the principal eigenvector of
// their pairwise consistency, exp(-(distortion / outlier_distortion)^2 / 2), ranks them and an anchor
// joins the group when its mean distortion against the group is within outlier_distortion.
std::vector<int> consistent_anchors(const std::vector<std::vector<double>>& source_fields,
                                    const std::vector<std::vector<double>>& target_fields,
                                    const std::vector<Anchor>& anchors, const Options& options);

// The best target vertex for a source point with distances `dq` to the anchors (dq[j] = dS_j(q)),
// using the anchors' target distance fields; `skip` (or -1) leaves one anchor out.
Placement place(const std::vector<double>& dq, const std::vector<std::vector<double>>& target_fields,
                const Options& options, int skip = -1);

struct Result {
  std::vector<Anchor> anchors;          // the kept anchors, with re-placed targets
  std::vector<Placement> placements;    // one per query
};

// The whole procedure: prune anchors, re-place their images `iterations` times, then place every
// query vertex. Propagations run on the oracles (one full field per anchor and side).
Result run(const geodesic::DistanceOracle& source, const geodesic::DistanceOracle& target, std::vector<Anchor> anchors,
           const std::vector<int>& queries, const Options& options,
           const std::function<void()>& poll = {});

}  // namespace isoring::trilateration
