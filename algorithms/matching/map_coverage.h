// How much of the target a point map reaches, read without ground truth: the share of the target's
// area (each vertex standing for a third of its faces) whose vertices are the image of some source
// vertex. A map that folds two parts of the source onto one part of the target (a limb onto its
// mirror, the front onto the back) leaves the other part unreached, so its coverage is low; a
// near-isometric map of a shape onto itself reaches most of it (not all: nearest-vertex images skip
// vertices where the target is the finer one).
#pragma once

#include "algorithms/geometry/surface.h"

#include <vector>

namespace isoring::map_coverage {

// `targets`: the images (target vertex ids) of the source vertices. Throws std::invalid_argument for
// an id out of range, or a target with no area.
double area_share(const std::vector<int>& targets, const Surface& target);

}  // namespace isoring::map_coverage
