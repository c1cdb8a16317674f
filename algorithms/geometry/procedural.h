// Procedural near-isometric pairs with known ground truth, so the project runs end to end without
// third-party meshes. A "creature" is a capsule with bumps of different sizes (limbs, head, tail)
// placed without symmetry; its bent copy has the same vertices and faces, bent along an arc, which
// stretches the surface by a few percent as a pose change does.
#pragma once

#include "algorithms/geometry/surface.h"

#include <string>
#include <vector>

namespace isoring::procedural {

struct CreatureOptions {
  int segments = 96;   // vertices along the axis
  int around = 40;     // vertices around the axis
  double bend = 0.0;   // bending angle over the whole length, radians (0: rest pose)
  double twist = 0.0;  // twist of the cross sections over the length, radians
  // Every bump mirrored across the plane z = 0 as well: a left-right symmetric creature, whose direct
  // map and mirror image differ only by orientation (the test case for telling them apart).
  bool symmetric = false;
};

// Vertex i of every creature corresponds to vertex i of every other (same connectivity).
Surface creature(const CreatureOptions& options);

// For a symmetric creature, each vertex's mirror image across z = 0 (vertex ring i, step j goes to
// ring i, step -j, with the odd rings' half-step offset).
std::vector<int> mirror_partner(const CreatureOptions& options);

// The names that `builtin:NAME` paths accept, and the surface for one of them; throws
// std::invalid_argument listing the names for an unknown one.
std::vector<std::string> builtin_names();
Surface builtin(const std::string& name);

}  // namespace isoring::procedural
