// Compact, immutable triangle-mesh arrays for hot loops (geodesics, descriptors).
// Everything the algorithms need is here; nothing depends on OpenMesh, YAML or TBB.
#pragma once

#include <Eigen/Core>

#include <array>
#include <cstdint>
#include <string>
#include <vector>

namespace isoring {

using Vec3 = Eigen::Vector3d;
using Face = std::array<int, 3>;

// Compressed sparse rows: the items of row i are items[offsets[i] .. offsets[i+1]).
struct Csr {
  std::vector<int> offsets{0};
  std::vector<int> items;
  int rows() const { return static_cast<int>(offsets.size()) - 1; }
  int begin(int i) const { return offsets[i]; }
  int end(int i) const { return offsets[i + 1]; }
  int size(int i) const { return offsets[i + 1] - offsets[i]; }
};

struct Surface {
  std::vector<Vec3> positions;     // #V vertex positions
  std::vector<Face> faces;         // #F triangles, vertex indices into positions
  Csr vertex_faces;                // #V rows: the faces incident to each vertex
  Csr vertex_neighbors;            // #V rows: the vertices sharing an edge with each vertex (sorted)
  std::vector<double> face_areas;  // #F
  double area = 0.0;               // total surface area
  double mean_edge_length = 0.0;   // over unique edges
  int n_edges = 0;                 // unique undirected edges

  int n_vertices() const { return static_cast<int>(positions.size()); }
  int n_faces() const { return static_cast<int>(faces.size()); }

  // Builds the adjacency and measures from positions and faces. Face indices must be valid
  // (the loader checks them); faces need not be consistently oriented.
  static Surface build(std::vector<Vec3> positions, std::vector<Face> faces);
};

double triangle_area(const Vec3& a, const Vec3& b, const Vec3& c);

}  // namespace isoring
