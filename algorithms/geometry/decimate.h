// Quadric edge collapse (Garland-Heckbert through OpenMesh's Decimater) that keeps a subset of the
// input's vertices at their exact positions, so every kept vertex maps back to the input (ground
// truth is given on the full-resolution mesh).
#pragma once

#include "algorithms/geometry/surface.h"

#include <vector>

namespace isoring::decimate {

struct Options {
  int target_vertices = 0;  // vertices to keep; 0 means use `ratio`
  double ratio = 0.0;       // used when target_vertices == 0: keep this fraction, in (0, 1]
};

struct Result {
  Surface surface;                  // consistently oriented; vertex i sits at input.positions[original_index[i]]
  std::vector<int> original_index;  // for each kept vertex, its index in the input (ascending)
  int refused_faces = 0;            // non-manifold input faces the halfedge mesh could not hold (at most 1%)
};

// The vertex count `options` asks of a mesh of n vertices, at most n. Throws std::invalid_argument
// for a target below 4 or a ratio outside (0, 1].
int resolve_target(int n_vertices, const Options& options);

// Collapses edges by increasing quadric error until target vertices remain, refusing collapses that
// turn a face by 90 degrees or more. Each collapse removes one vertex, so the count is exact unless no
// legal collapse is left (then more remain). A target at or above the input's vertex count returns the
// input unchanged with the identity original_index.
// Throws std::invalid_argument for a target below 4 or a ratio outside (0, 1], and std::runtime_error
// when more than 1% of the faces are non-manifold. Deterministic.
Result decimate(const Surface& input, const Options& options);

}  // namespace isoring::decimate
