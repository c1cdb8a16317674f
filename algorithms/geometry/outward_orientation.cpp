#include "algorithms/geometry/outward_orientation.h"

#include "algorithms/io/mesh_io.h"

#include <Eigen/Geometry>

#include <numeric>
#include <utility>

namespace isoring::outward_orientation {

double signed_volume6(const std::vector<Vec3>& positions, const std::vector<Face>& faces, const std::vector<int>& which,
                      const Vec3& origin) {
  double v = 0;
  for (int f : which) {
    const Vec3 a = positions[faces[f][0]] - origin, b = positions[faces[f][1]] - origin,
               c = positions[faces[f][2]] - origin;
    v += a.dot(b.cross(c));
  }
  return v;
}

Result orient(const std::vector<Vec3>& positions, std::vector<Face>& faces) {
  Result r;
  std::vector<Face> before = faces;
  mesh_io::orient_consistently(faces);
  // Parts: faces joined through shared vertices (a union-find over the vertices).
  std::vector<int> parent(positions.size());
  std::iota(parent.begin(), parent.end(), 0);
  auto find = [&](int x) {
    while (parent[x] != x) x = parent[x] = parent[parent[x]];
    return x;
  };
  for (const Face& f : faces)
    for (int k = 1; k < 3; ++k) parent[find(f[k])] = find(f[0]);
  std::vector<int> part_of(positions.size(), -1);
  std::vector<std::vector<int>> parts;
  for (size_t f = 0; f < faces.size(); ++f) {
    const int root = find(faces[f][0]);
    if (part_of[root] < 0) {
      part_of[root] = static_cast<int>(parts.size());
      parts.emplace_back();
    }
    parts[part_of[root]].push_back(static_cast<int>(f));
  }
  r.components = static_cast<int>(parts.size());
  for (const auto& part : parts) {
    // About the part's vertex centroid: exact for a closed part, and the side most area faces for an open one.
    Vec3 centroid = Vec3::Zero();
    int n = 0;
    for (int f : part)
      for (int v : faces[f]) {
        centroid += positions[v];
        ++n;
      }
    centroid /= n;
    if (signed_volume6(positions, faces, part, centroid) >= 0) continue;
    for (int f : part) std::swap(faces[f][1], faces[f][2]);
    ++r.turned;
  }
  // Faces that differ from the file at the end (one flipped, then turned with its part, is as read).
  for (size_t f = 0; f < faces.size(); ++f) r.flipped += faces[f] != before[f];
  return r;
}

}  // namespace isoring::outward_orientation
