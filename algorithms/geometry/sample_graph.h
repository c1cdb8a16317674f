// Geodesic distances among a sample of a surface's vertices, cheaply. Every vertex joins its nearest
// sample along edges (one multi-source Dijkstra), and two samples whose regions meet across an edge
// (u, v) are joined by the shortest such path, d(a, u) + |uv| + d(v, b). Shortest paths in this graph
// stay on the surface (parts that touch in space are not joined) and run longer than the geodesics,
// since they pass through samples: by 14-15% on average, 30% at most, on a plane and a sphere some 15
// samples across (tests/test_geodesic_distortion.cpp), alike wherever the samples are evenly spread.
// A few hundred samples' graph answers a distance field in well under a millisecond, where a
// fast-marching field over the mesh costs milliseconds (tens on a full-resolution mesh).
#pragma once

#include "algorithms/geometry/surface.h"

#include <vector>

namespace isoring {

class SampleGraph {
 public:
  // samples: distinct vertices of `surface`. Throws std::invalid_argument on an empty sample or a vertex
  // out of range.
  SampleGraph(const Surface& surface, const std::vector<int>& samples);

  int size() const { return static_cast<int>(offsets_.size()) - 1; }
  // Each vertex's nearest sample, as its slot in `samples` (-1 in a component with none).
  const std::vector<int>& nearest() const { return nearest_; }
  // The distances in the graph from sample slot `from` to every slot (+inf where none leads).
  std::vector<double> distances_from(int from) const;

 private:
  std::vector<int> nearest_;
  std::vector<int> offsets_;  // CSR adjacency over the slots
  std::vector<int> neighbours_;
  std::vector<double> lengths_;
};

}  // namespace isoring
