#include "algorithms/geometry/holes.h"

#include "algorithms/geometry/sampling.h"

#include <cmath>
#include <random>
#include <stdexcept>

namespace isoring::holes {

Result cut(const Surface& input, const Options& options) {
  if (options.count < 0) throw std::invalid_argument("holes: the count must be >= 0");
  if (!(options.radius >= 0) || !std::isfinite(options.radius))
    throw std::invalid_argument("holes: the radius must be a finite number >= 0");
  // Drawn among the vertices in the order of their positions, not of their indices: files that number
  // corresponding points alike (tosca5k's do) would otherwise get holes in corresponding places.
  const std::vector<int> in_faces = sampling::by_position(input);
  if (in_faces.empty()) throw std::invalid_argument("holes: the surface has no face");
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
