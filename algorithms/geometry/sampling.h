// Cheap vertex sets on a surface, measured along edges (Dijkstra): even samples, and the nearest
// member of a labelled set.
#pragma once

#include "algorithms/geometry/surface.h"

#include <vector>

namespace isoring::sampling {

// Vertices at least `spacing` apart along edges, greedily in index order: a cheap, even sample.
// Vertices in no face are skipped.
std::vector<int> poisson_sample(const Surface& surface, double spacing);

// For every vertex, the nearest (along edges) vertex with labelled[v] true; -1 in components with none.
std::vector<int> nearest_labelled(const Surface& surface, const std::vector<char>& labelled);

}  // namespace isoring::sampling
