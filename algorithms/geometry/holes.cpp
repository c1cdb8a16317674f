#include "algorithms/geometry/holes.h"

#include <algorithm>
#include <cmath>
#include <random>
#include <stdexcept>
#include <tuple>

namespace isoring::holes {

Result cut(const Surface& input, const Options& options) {
  if (options.count < 0) throw std::invalid_argument("holes: the count must be >= 0");
  if (!(options.radius >= 0) || !std::isfinite(options.radius))
    throw std::invalid_argument("holes: the radius must be a finite number >= 0");
  std::vector<int> in_faces;
  for (int v = 0; v < input.n_vertices(); ++v)
    if (input.vertex_faces.size(v) > 0) in_faces.push_back(v);
  if (in_faces.empty()) throw std::invalid_argument("holes: the surface has no face");
  // Drawn among the vertices in the order of their positions, not of their indices: files that number
  // corresponding points alike (tosca5k's do) would otherwise get holes in corresponding places.
  std::sort(in_faces.begin(), in_faces.end(), [&](int a, int b) {
    const Vec3 &p = input.positions[a], &q = input.positions[b];
    return std::tie(p.x(), p.y(), p.z()) < std::tie(q.x(), q.y(), q.z());
  });
  Result r;
  std::mt19937_64 engine(options.seed);
  for (int h = 0; h < options.count; ++h) r.centres.push_back(in_faces[engine() % in_faces.size()]);
  const double r2 = options.radius * options.radius;
  std::vector<Face> kept;
  kept.reserve(input.faces.size());
  for (const Face& f : input.faces) {
    const Vec3 centroid = (input.positions[f[0]] + input.positions[f[1]] + input.positions[f[2]]) / 3.0;
    bool inside = false;
    for (int c : r.centres) inside = inside || (centroid - input.positions[c]).squaredNorm() <= r2;
    if (inside)
      ++r.faces_removed;
    else
      kept.push_back(f);
  }
  r.surface = Surface::build(input.positions, std::move(kept));
  return r;
}

}  // namespace isoring::holes
