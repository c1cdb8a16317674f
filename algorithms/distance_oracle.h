// A geodesic distance oracle: what the nodes ask of a mesh's geodesics, whatever computes them
// (fast marching, Dijkstra, exact MMP through CGAL). Thread-safe: every method may be called from
// several threads at once.
#pragma once

#include "algorithms/geodesic.h"

#include <cstdint>
#include <functional>
#include <memory>
#include <span>
#include <vector>

namespace isoring::geodesic {

class DistanceOracle {
 public:
  virtual ~DistanceOracle() = default;
  // Distances from the nearest of `sources` to every vertex (+inf where unreachable).
  virtual std::vector<double> from(std::span<const int> sources) const = 0;
  // The vertices within `radius` of `center`, and the front just outside (see Propagator::propagate).
  virtual void ball(int center, double radius, std::vector<Reached>& out) const = 0;
  // Distance between two vertices; implementations may stop early.
  virtual double between(int a, int b) const;
  virtual Method method() const = 0;
};

std::unique_ptr<DistanceOracle> make_propagation_oracle(const Surface& surface, Method method);

// Exact polyhedral geodesics (CGAL Surface_mesh_shortest_path). Throws std::runtime_error when the
// build has no CGAL.
std::unique_ptr<DistanceOracle> make_exact_oracle(const Surface& surface);
bool exact_available();

// Radius-bounded neighbourhoods of every vertex, in compressed rows (vertex i's row is
// items[offsets[i] .. offsets[i+1])).
struct Balls {
  double radius = 0.0;
  std::vector<std::int64_t> offsets{0};
  std::vector<Reached> items;
  std::span<const Reached> row(int v) const {
    return {items.data() + offsets[v], static_cast<size_t>(offsets[v + 1] - offsets[v])};
  }
  bool empty() const { return items.empty(); }
  size_t bytes() const { return items.size() * sizeof(Reached) + offsets.size() * sizeof(std::int64_t); }
};

// One ball per vertex, in parallel; rows come out in vertex order whatever the thread count.
// `poll` (may be empty) runs between blocks; it throws to interrupt a long computation.
Balls compute_balls(const DistanceOracle& oracle, int n_vertices, double radius, const std::function<void()>& poll = {});

}  // namespace isoring::geodesic
