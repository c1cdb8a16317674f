// Consistent, outward face orientation. The direct map can be told from its left-right mirror only
// through the faces' turning sense (orientation.h, functional_map.h), so a mesh whose faces disagree
// (full-resolution TOSCA michael has about 1,600 flipped faces) is re-oriented before matching:
// neighbours made to agree across each manifold edge, then each connected part turned so that its
// signed volume is positive (normals outward for a closed part; for an open one, the side the bulk of
// its area faces away from its centroid).
#pragma once

#include "algorithms/geometry/surface.h"

#include <vector>

namespace isoring::outward_orientation {

struct Result {
  int flipped = 0;     // faces whose vertex order was reversed
  int components = 0;  // edge-connected parts of the faces
  int turned = 0;      // parts turned whole to face outward
};

// Reorders the vertices of faces in place; positions are read only.
Result orient(const std::vector<Vec3>& positions, std::vector<Face>& faces);

// Six times the signed volume the faces enclose with the point `origin`.
double signed_volume6(const std::vector<Vec3>& positions, const std::vector<Face>& faces, const std::vector<int>& which,
                      const Vec3& origin);

}  // namespace isoring::outward_orientation
