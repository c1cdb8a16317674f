// The thesis's all-pairs distance map: one propagation from every vertex, symmetrized to
// (D_ij + D_ji) / 2 (a propagation's distance from i to j and from j to i differ by its error), and the
// vicinities read off it, as a bounded propagation would give them.
#pragma once

#include "algorithms/geodesic/distance_oracle.h"

#include <functional>
#include <vector>

namespace isoring::all_pairs {

struct Options {
  double radius = 0;  // mesh units: every vertex's vicinity up to this is read off the map (0: none)
};

struct Result {
  std::vector<float> map;  // n * n, row i the distances from vertex i, symmetric
  geodesic::Balls balls;   // empty when options.radius is 0
};

// `poll` (may be empty) is called every few propagations, from the threads that run them; it throws to stop.
Result compute(const geodesic::DistanceOracle& oracle, const Surface& surface, const Options& options,
               const std::function<void()>& poll = {});

// Every vertex's vicinity read off an n x n distance map: the vertices within `radius`, then their
// neighbours just outside it (the front).
geodesic::Balls balls_from_map(const Surface& surface, const std::vector<float>& map, double radius);

}  // namespace isoring::all_pairs
