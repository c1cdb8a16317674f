#include "algorithms/geometry/surface.h"

#include <Eigen/Geometry>

#include <algorithm>

namespace isoring {

double triangle_area(const Vec3& a, const Vec3& b, const Vec3& c) { return 0.5 * (b - a).cross(c - a).norm(); }

namespace {

// Groups (row, item) pairs into a CSR with a counting sort; rows keep the pairs' order.
Csr make_csr(int rows, const std::vector<std::pair<int, int>>& pairs) {
  Csr csr;
  csr.offsets.assign(rows + 1, 0);
  for (const auto& [r, _] : pairs) ++csr.offsets[r + 1];
  for (int i = 0; i < rows; ++i) csr.offsets[i + 1] += csr.offsets[i];
  csr.items.resize(pairs.size());
  std::vector<int> cursor(csr.offsets.begin(), csr.offsets.end() - 1);
  for (const auto& [r, item] : pairs) csr.items[cursor[r]++] = item;
  return csr;
}

}  // namespace

Surface Surface::build(std::vector<Vec3> positions, std::vector<Face> faces) {
  Surface s;
  s.positions = std::move(positions);
  s.faces = std::move(faces);
  const int nv = s.n_vertices();
  const int nf = s.n_faces();

  std::vector<std::pair<int, int>> vf;
  vf.reserve(3 * static_cast<size_t>(nf));
  std::vector<std::pair<int, int>> vv;
  vv.reserve(6 * static_cast<size_t>(nf));
  s.face_areas.resize(nf);
  for (int f = 0; f < nf; ++f) {
    const Face& t = s.faces[f];
    for (int k = 0; k < 3; ++k) {
      vf.emplace_back(t[k], f);
      vv.emplace_back(t[k], t[(k + 1) % 3]);
      vv.emplace_back(t[(k + 1) % 3], t[k]);
    }
    s.face_areas[f] = triangle_area(s.positions[t[0]], s.positions[t[1]], s.positions[t[2]]);
    s.area += s.face_areas[f];
  }
  s.vertex_faces = make_csr(nv, vf);
  s.vertex_neighbors = make_csr(nv, vv);

  // Deduplicate each neighbour row in place; edges are shared by two faces.
  Csr& nb = s.vertex_neighbors;
  std::vector<int> offsets(nv + 1, 0);
  int out = 0;
  double edge_sum = 0.0;
  for (int i = 0; i < nv; ++i) {
    auto first = nb.items.begin() + nb.offsets[i];
    auto last = nb.items.begin() + nb.offsets[i + 1];
    std::sort(first, last);
    last = std::unique(first, last);
    offsets[i] = out;
    for (auto it = first; it != last; ++it) {
      nb.items[out++] = *it;
      if (*it > i) {
        edge_sum += (s.positions[*it] - s.positions[i]).norm();
        ++s.n_edges;
      }
    }
  }
  offsets[nv] = out;
  nb.items.resize(out);
  nb.offsets = std::move(offsets);
  s.mean_edge_length = s.n_edges > 0 ? edge_sum / s.n_edges : 0.0;
  return s;
}

}  // namespace isoring
