// Geodesic trilateration: placing points on the target from a few trusted correspondences (anchors).
// A source point q goes to the target vertex t whose geodesic distances to the anchors' images best
// agree with q's distances to the anchors:
//   t(q) = argmin_t  sum_j ((dS_j(q) - dT_j(t)) / sigma_j(q))^2,  sigma_j(q) = alpha * dS_j(q) + floor
// (near anchors are trusted more: distortion grows with distance). This moves matches off the target
// features onto any target vertex, which is what repeatability limits: features seldom sit at each
// other's images.
//
// Which anchors to trust: groups of mutually consistent anchors are hypotheses (wrong matches rarely
// agree with each other, but a mirrored or rotated map can be as consistent as the right one), and the
// group whose placements fit best (the lowest mean residual over the query points) wins.
#pragma once

#include "algorithms/geodesic/distance_oracle.h"
#include "algorithms/geometry/vertex_pair.h"

#include <Eigen/Core>

#include <functional>
#include <vector>

namespace isoring::trilateration {

struct Options {
  double alpha = 0.1;                // relative distortion tolerated, per unit of distance
  double floor = 0.0;                // mesh units; the smallest sigma
  double outlier_distortion = 0.15;  // mean relative distortion against a group that still counts as agreement
  int min_anchors = 4;               // groups smaller than this are not hypotheses
  int hypotheses = 1;                // how many distinct groups are tried (the eigenvector-seeded one first)
  int iterations = 2;                // re-placements of the winning anchors' images (leave-one-out)
};

struct Placement {
  int target;
  double cost;  // mean squared normalized residual at the chosen vertex
};

// Relative distortion between every two anchors,
// |D_S(i,j) - D_T(i,j)| / ((D_S(i,j) + D_T(i,j)) / 2 + floor), from their distance fields.
Eigen::MatrixXd pairwise_distortion(const std::vector<std::vector<double>>& source_fields,
                                    const std::vector<std::vector<double>>& target_fields,
                                    const std::vector<VertexPair>& anchors, double floor);

// A group grown from `seed`: the anchor with the smallest mean distortion against the group joins,
// while that mean is within `tolerance`. Indices ascending.
std::vector<int> grow_group(const Eigen::MatrixXd& distortion, int seed, double tolerance);

// Distinct groups of at least min_anchors, largest first (ties: lower seed), at most options.hypotheses.
// The first takes the anchors in the order of the principal eigenvector of
// exp(-(distortion / outlier_distortion)^2 / 2), as spectral matching would, each joining when its mean
// distortion against those already in is within tolerance; the others are grown from every anchor.
std::vector<std::vector<int>> candidate_groups(const Eigen::MatrixXd& distortion, const Options& options);

// The best target vertex for a source point with distances `dq` to the anchors (dq[j] = dS_j(q)),
// using the anchors' target distance fields; `skip` (or -1) leaves one anchor out.
Placement place(const std::vector<double>& dq, const std::vector<std::vector<double>>& target_fields,
                const Options& options, int skip = -1);

struct Result {
  std::vector<VertexPair> anchors;    // the winning group, with re-placed targets
  std::vector<Placement> placements;  // one per query
  int hypotheses = 0;                 // groups tried
  double winning_cost = 0.0;          // mean placement cost of the winner before re-placement
};

// The whole procedure: groups of consistent anchors, the best-fitting one, re-placement of its images
// `iterations` times, then every query vertex placed. Propagations run on the oracles (one full field
// per anchor and side, and one per re-placed image).
// `anchors`: source vertex, its target vertex. `groups` (indices into anchors), when not empty, are the
// hypotheses instead of candidate_groups().
Result run(const geodesic::DistanceOracle& source, const geodesic::DistanceOracle& target,
           std::vector<VertexPair> anchors, const std::vector<int>& queries, const Options& options,
           const std::function<void()>& poll = {}, const std::vector<std::vector<int>>& groups = {});

}  // namespace isoring::trilateration
