// Cheap vertex sets on a surface, measured along edges (Dijkstra): even samples, and the nearest
// member of a labelled set; and the nearest vertex in a face for the vertices in none.
#pragma once

#include "algorithms/geometry/surface.h"

#include <vector>

namespace isoring::sampling {

// Vertices at least `spacing` apart along edges, greedily in index order: a cheap, even sample.
// Vertices in no face are skipped.
std::vector<int> poisson_sample(const Surface& surface, double spacing);

// For every vertex, the nearest (along edges) vertex with labelled[v] true; -1 in components with none.
std::vector<int> nearest_labelled(const Surface& surface, const std::vector<char>& labelled);

// For every vertex, itself when it lies in a face, else the nearest vertex that does (straight-line: a
// vertex in no face has no edges); all -1 when no vertex lies in a face.
std::vector<int> nearest_in_faces(const Surface& surface);

}  // namespace isoring::sampling
