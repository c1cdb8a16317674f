// Regions of a point map: the matches nearest to a few seeds spread over the source. A matching of a
// near-symmetric shape can be direct on one part and left-right flipped on another (the upper body
// direct, the legs swapped); a region inside one part is a consistent map of that part, and a
// refinement started from it can extend it to the whole shape where the mixed map cannot be mended.
// Distances are intrinsic: the commute-time embedding of the Laplace-Beltrami basis,
// x -> (phi_j(x) / sqrt(lambda_j))_j over the first non-constant eigenfunctions (Fouss et al. 2007;
// Lipman et al. 2010 for its use on surfaces), so a pose that brings two limbs together does not
// merge them.
#pragma once

#include <Eigen/Core>

#include <vector>

namespace isoring::map_regions {

struct Options {
  int count = 6;           // seeds, spread apart by farthest-point sampling in the embedding
  double fraction = 0.35;  // share of the matches in each region (the nearest to its seed)
  int dimensions = 20;     // non-constant eigenfunctions in the embedding
};

// The commute-time embedding of `vertices`: one row each, from `vectors` (#V x k, orthonormal under the
// mass) and their `eigenvalues`, those of the shape scaled to unit area (as laplace::Basis holds them).
// Eigenfunctions with an eigenvalue under 1e-6, the constants of each connected component, are left
// out, so the embedding can have no columns.
Eigen::MatrixXd embedding(const Eigen::MatrixXd& vectors, const Eigen::VectorXd& eigenvalues,
                          const std::vector<int>& vertices, int dimensions);

// Up to options.count distinct regions, each the indices (ascending) of the options.fraction nearest
// rows of `points` (the embedded source vertices of the matches) to one seed row. The first seed is the
// row farthest from the centroid, each next one the row farthest from the seeds so far. Points with no
// columns give no regions; points that are not finite are refused (std::invalid_argument).
std::vector<std::vector<int>> regions(const Eigen::MatrixXd& points, const Options& options);

}  // namespace isoring::map_regions
