// Cuts holes in a surface: every face whose centroid lies within a radius (straight-line) of one of a
// few seeded centres goes. For asking how a graph holds up on partial shapes (a scan's occlusions).
// The vertices all stay, those of the cut faces now in no face, so ground truth by vertex index still
// applies; a hole can cut a limb off as a component of its own.
#pragma once

#include "algorithms/geometry/surface.h"

#include <cstdint>
#include <vector>

namespace isoring::holes {

struct Options {
  int count = 1;        // holes
  double radius = 0.0;  // mesh units
  std::uint64_t seed = 1;
};

struct Result {
  Surface surface;
  std::vector<int> centres;  // the vertices the holes are centred on
  int faces_removed = 0;
};

// The centres are vertices in a face drawn by std::mt19937_64 (the same on every platform for a seed)
// from the vertices ordered by position, so a renumbered file gets the same holes.
// Throws std::invalid_argument for a negative count or radius, or a surface with no face.
Result cut(const Surface& input, const Options& options);

}  // namespace isoring::holes
