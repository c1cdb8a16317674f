// Cheap vertex sets on a surface, measured along edges (Dijkstra): even samples, and the nearest
// member of a labelled set; and the nearest vertex in a face for the vertices in none.
#pragma once

#include "algorithms/geometry/surface.h"

#include <vector>

namespace isoring::sampling {

// The vertices in a face, ordered by position (x, then y, then z): an order no renumbering of the file
// changes, for draws and tie-breaks.
std::vector<int> by_position(const Surface& surface);

// The vertices in a face in the order an advancing front meets them: Dijkstra along edges from the
// vertex farthest from the centroid, then from the farthest of each component not reached yet. It does
// not depend on the file's vertex order.
std::vector<int> front_order(const Surface& surface);

// Vertices at least `spacing` apart along edges, greedily in front_order: a cheap, even sample, the
// same whatever the file's vertex order (up to ties). Vertices in no face are skipped.
std::vector<int> poisson_sample(const Surface& surface, double spacing);

// For every vertex, the nearest (along edges) vertex with labelled[v] true; -1 in components with none.
std::vector<int> nearest_labelled(const Surface& surface, const std::vector<char>& labelled);

// The same from a list: every vertex's nearest source (its index in `sources`, -1 in components with
// none) and the distance along edges to it (+inf there). Sources must be distinct vertices; ties go as
// nearest_labelled's do when the list is in increasing vertex order.
struct Nearest {
  std::vector<int> source;
  std::vector<double> distance;
};
Nearest nearest_of(const Surface& surface, const std::vector<int>& sources);

// For every vertex, itself when it lies in a face, else the nearest vertex that does (straight-line: a
// vertex in no face has no edges); all -1 when no vertex lies in a face.
std::vector<int> nearest_in_faces(const Surface& surface);

}  // namespace isoring::sampling
