// A pair of vertices: a map's match, a start of ZoomOut, an anchor of trilateration, two vertices whose
// geodesic distance is asked for.
#pragma once

namespace isoring {

// `source` is the first vertex and `target` the vertex it is paired with: on the other mesh for a match,
// on the same mesh for a distance (an image and its true image on the target).
struct VertexPair {
  int source;
  int target;
};

}  // namespace isoring
