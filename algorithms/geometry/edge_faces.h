// The faces around each undirected edge of a triangle list, as one flat table: edges in (lower vertex,
// higher vertex) order, each edge's uses in increasing face order. The same grouping a
// std::map<edge, faces> gives, built by a counting sort instead of 80,000 tree nodes (a full TOSCA cat
// loaded in a third of the time).
#pragma once

#include "algorithms/geometry/surface.h"

#include <utility>
#include <vector>

namespace isoring::edge_faces {

struct Table {
  std::vector<std::pair<int, int>> edges;  // (a, b), a <= b, sorted
  std::vector<int> offsets;                // uses of edge e: [offsets[e], offsets[e + 1])
  std::vector<int> face;                   // the face of each use
  std::vector<char> forward;               // 1 when that face runs a -> b with a < b
  std::vector<int> low_begin;              // edges with lower vertex v: [low_begin[v], low_begin[v + 1])

  int n_edges() const { return static_cast<int>(edges.size()); }
  int uses(int e) const { return offsets[e + 1] - offsets[e]; }
  // The edge {a, b}, or -1 when no face has it.
  int find(int a, int b) const;
};

// Vertex indices must be non-negative; `n_vertices` bounds them (0: found from the faces).
Table build(const std::vector<Face>& faces, int n_vertices = 0);

}  // namespace isoring::edge_faces
