// A shape's left-right intrinsic symmetry: the orientation-reversing near-isometry of a shape onto
// itself. Composed with a mirrored map it gives the direct one, which is how isoring turns a good but
// mirrored map into a direct start.
//
// Found as a functional map of the shape onto itself (functional_map.h) with the orientation term
// reversed, which the identity (orientation-keeping) does not satisfy, read pointwise. Then refined by
// ZoomOut from a few first basis sizes: orientation-blind, ZoomOut can slide from a symmetry to the
// identity, the better fit, so a refined map is kept only while its orientation vote still says
// reflection (below Refinement::max_vote), the most clearly reflecting one when several do. On the 44
// tosca5k shapes, against their .sym.vts truth, the unrefined symmetry was 0.005-0.33 of sqrt(area)
// off (docs/method.md); the refinement chosen so lowered it on 35 of them, chosen on 14 and checked on
// the other 30.
#pragma once

#include "algorithms/spectral/functional_map.h"
#include "algorithms/geometry/surface.h"

#include <Eigen/Core>

#include <functional>
#include <vector>

namespace isoring::intrinsic_symmetry {

struct Result {
  std::vector<int> partner;   // per vertex, its mirror image (-1 for vertices not asked for)
  double vote = 0;            // mean orientation vote over the samples (near -1 for a clean symmetry)
  double unrefined_vote = 0;  // the unrefined map's, on the refinement's samples when there is one
  int refined_from = 0;       // first basis size of the refinement kept (0: none kept, the unrefined map)
};

// The ZoomOut refinement: its samples are fitted, each onto one of the candidates. Without samples,
// or with fewer than k_end of them, there is none.
struct Refinement {
  std::vector<int> samples;     // an even sample of the shape, whose images are fitted and vote
  std::vector<int> candidates;  // the vertices they may land on
  int k_end = 60;               // last basis size (at most the basis's columns)
  int step = 5;
  std::vector<int> first_sizes{12, 20};  // one run from each (chosen on 14 tosca5k shapes)
  double max_vote = -0.3;                // a refined map counts only with its vote below this
  std::function<void()> stop;            // polled between iterations; may throw to stop
};

// shape: the surface prepared for functional maps with `options` (functional_map::prepare); vectors:
// its basis (at least options.k columns, and refinement.k_end). The partner is found for the vertices
// `at` and for the `samples`, on which the orientation vote is taken (a whole large mesh would cost a
// nearest-neighbour search per vertex). options.sign is set to -1.
Result find(const Surface& surface, const functional_map::Prepared& shape, const Eigen::MatrixXd& vectors,
            const std::vector<int>& samples, const std::vector<int>& at, const functional_map::Options& options,
            const Refinement& refinement = {});

}  // namespace isoring::intrinsic_symmetry
