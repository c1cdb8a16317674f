// A shape's left-right intrinsic symmetry: the orientation-reversing near-isometry of a shape onto
// itself. Composed with a mirrored map it gives the direct one, which is how isoring turns a good but
// mirrored map into a direct start.
//
// Found as a functional map of the shape onto itself (functional_map.h) with the orientation term
// reversed, which the identity (orientation-keeping) does not satisfy, read pointwise. It is not
// refined by ZoomOut: orientation-blind, ZoomOut slides from a symmetry to the identity, the better
// fit (measured on tosca5k shapes: 0.13 of sqrt(area) from the true symmetry after refinement, 0.05
// before).
#pragma once

#include "algorithms/spectral/functional_map.h"
#include "algorithms/geometry/surface.h"

#include <Eigen/Core>

#include <vector>

namespace isoring::intrinsic_symmetry {

struct Result {
  std::vector<int> partner;  // per vertex, its mirror image (-1 for vertices not asked for)
  double vote = 0;           // mean orientation vote over the samples (near -1 for a clean symmetry)
};

// shape: the surface prepared for functional maps with `options` (functional_map::prepare); vectors:
// its basis (at least options.k columns). The partner is found for the vertices `at` and for the
// `samples`, on which the orientation vote is taken (a whole large mesh would cost a nearest-neighbour
// search per vertex). options.sign is set to -1.
Result find(const Surface& surface, const functional_map::Prepared& shape, const Eigen::MatrixXd& vectors,
            const std::vector<int>& samples, const std::vector<int>& at, const functional_map::Options& options);

}  // namespace isoring::intrinsic_symmetry
