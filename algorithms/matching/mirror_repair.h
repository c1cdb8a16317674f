// A map direct on most of the shape and mirrored on a part: a limb (or the head) sent to its mirror
// twin, the left arm onto the right one. The part reverses the orientation there, so its matches vote
// against the rest (orientation.h), but the plain fit cannot see it and the orientation term in the fit
// only pulls on the whole. The repair sends every sample whose neighbourhood votes on the wrong side to
// the target's mirror image of its image, which is the right limb when the part was a swap, and, as a
// second map, takes the source's mirror image of each such sample as the source of its match instead
// (where one shape's symmetry is poorly found, the other's may not be); ZoomOut from those maps then
// tells whether one fits better (docs/method.md).
#pragma once

#include "algorithms/geometry/surface.h"
#include "algorithms/geometry/vertex_pair.h"

#include <vector>

namespace isoring::mirror_repair {

struct Options {
  int neighbours = 16;  // a sample's vote is the mean over this many nearest samples (itself among them)
  // A repair is made when the wrong side's share of the samples lies strictly between these: fewer is
  // noise at the borders of a direct map, half or more is a map mirrored as a whole (the twins' case).
  double min_share = 0.03;
  double max_share = 0.5;
};

struct Result {
  // The map sent back through the target's symmetry, (s, target_mirror[t]) on the wrong side, then,
  // when the source's symmetry is given, through it, (source_mirror[s], t). Empty when no repair is
  // made.
  std::vector<std::vector<VertexPair>> maps;
  double share = 0;  // the samples on the wrong side
};

// samples[i] -> sample_targets[i] is the map, votes[i] its orientation vote at sample i (+1 direct, -1
// mirrored), `want` the side asked for (+1 or -1), target_mirror[t] the target's left-right symmetry
// (every target vertex), source_mirror[s] the source's (every source vertex, or empty: the first map
// only). The neighbourhoods are straight-line on the source, by brute force (the
// samples number a few hundred to a few thousand). Throws std::invalid_argument on mismatched sizes or
// an out-of-range vertex.
Result repair(const Surface& source, const std::vector<int>& samples, const std::vector<int>& sample_targets,
              const std::vector<double>& votes, double want, const std::vector<int>& target_mirror,
              const std::vector<int>& source_mirror, const Options& options = {});

}  // namespace isoring::mirror_repair
