// Moves every vertex by a seeded Gaussian displacement, scaled to the mesh's mean edge length: the
// noise of a scan, for asking how a graph holds up on shapes that are not clean remeshings. The
// connectivity and the vertex order stay, so ground truth by vertex index still applies.
#pragma once

#include "algorithms/geometry/surface.h"

#include <cstdint>

namespace isoring::perturb {

enum class Direction { any, normal };

struct Options {
  // Root mean square of the displacements, in mean edge lengths (0: the input's positions).
  double sigma = 0.0;
  // any: an isotropic 3D Gaussian (each coordinate sigma / sqrt(3)); normal: a 1D Gaussian along the
  // area-weighted vertex normal (a vertex in no face stays).
  Direction direction = Direction::any;
  std::uint64_t seed = 1;
};

struct Result {
  Surface surface;
  double rms_displacement = 0.0;  // measured, in the input's mean edge lengths
  int faces_turned = 0;           // faces whose normal now points against their old one (folds)
};

// Deterministic for a seed on every platform (std::mt19937_64 and a Box-Muller transform written out
// here; the standard's distributions differ between libraries). Throws std::invalid_argument for a
// negative or non-finite sigma.
Result perturb(const Surface& input, const Options& options);

}  // namespace isoring::perturb
