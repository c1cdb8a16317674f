// Procedural near-isometric pairs with known ground truth, so the project runs end to end without
// third-party meshes. A "creature" is a capsule with bumps of different sizes (limbs, head, tail)
// placed without symmetry; its bent copy has the same vertices and faces, bent along an arc, which
// stretches the surface by a few percent as a pose change does.
#pragma once

#include "algorithms/surface.h"

#include <string>
#include <vector>

namespace isoring::procedural {

struct CreatureOptions {
  int segments = 96;    // vertices along the axis
  int around = 40;      // vertices around the axis
  double bend = 0.0;    // bending angle over the whole length, radians (0: rest pose)
  double twist = 0.0;   // twist of the cross sections over the length, radians
};

// Vertex i of every creature corresponds to vertex i of every other (same connectivity).
Surface creature(const CreatureOptions& options);

// The names that `builtin:NAME` paths accept, and the surface for one of them; throws
// std::invalid_argument listing the names for an unknown one.
std::vector<std::string> builtin_names();
Surface builtin(const std::string& name);

}  // namespace isoring::procedural
