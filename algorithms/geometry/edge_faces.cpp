#include "algorithms/geometry/edge_faces.h"

#include <algorithm>
#include <tuple>

namespace isoring::edge_faces {

Table build(const std::vector<Face>& faces, int n_vertices) {
  const int nf = static_cast<int>(faces.size());
  int nv = n_vertices;
  for (const Face& f : faces)
    for (int v : f) nv = std::max(nv, v + 1);
  // Uses bucketed by their lower vertex (a counting sort), then each small bucket sorted by the higher
  // vertex, the face and the corner: the map's key order, and its faces in the order they were met.
  std::vector<int> bucket(static_cast<size_t>(nv) + 1, 0);
  for (const Face& f : faces)
    for (int k = 0; k < 3; ++k) ++bucket[static_cast<size_t>(std::min(f[k], f[(k + 1) % 3])) + 1];
  for (int v = 0; v < nv; ++v) bucket[v + 1] += bucket[v];
  struct Use {
    int high, face, corner;
  };
  std::vector<Use> uses(3 * static_cast<size_t>(nf));
  std::vector<int> cursor(bucket.begin(), bucket.end() - 1);
  for (int f = 0; f < nf; ++f)
    for (int k = 0; k < 3; ++k) {
      const int a = faces[f][k], b = faces[f][(k + 1) % 3];
      uses[static_cast<size_t>(cursor[std::min(a, b)]++)] = {std::max(a, b), f, k};
    }
  Table t;
  t.face.resize(uses.size());
  t.forward.resize(uses.size());
  t.offsets.reserve(uses.size() / 2 + 1);
  t.low_begin.resize(static_cast<size_t>(nv) + 1);
  for (int low = 0; low < nv; ++low) {
    t.low_begin[low] = t.n_edges();
    const auto first = uses.begin() + bucket[low], last = uses.begin() + bucket[low + 1];
    std::sort(first, last, [](const Use& x, const Use& y) {
      return std::tie(x.high, x.face, x.corner) < std::tie(y.high, y.face, y.corner);
    });
    for (auto it = first; it != last; ++it) {
      const size_t i = static_cast<size_t>(it - uses.begin());
      if (it == first || it->high != (it - 1)->high) {
        t.edges.push_back({low, it->high});
        t.offsets.push_back(static_cast<int>(i));
      }
      const Face& f = faces[it->face];
      t.face[i] = it->face;
      t.forward[i] = f[it->corner] < f[(it->corner + 1) % 3];
    }
  }
  t.offsets.push_back(static_cast<int>(uses.size()));
  t.low_begin[static_cast<size_t>(nv)] = t.n_edges();
  return t;
}

int Table::find(int a, int b) const {
  const int low = std::min(a, b), high = std::max(a, b);
  if (low < 0 || low + 1 >= static_cast<int>(low_begin.size())) return -1;
  for (int e = low_begin[low]; e < low_begin[low + 1]; ++e)
    if (edges[e].second == high) return e;
  return -1;
}

}  // namespace isoring::edge_faces
