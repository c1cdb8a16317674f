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
// Row r belongs to vertex centres[r], or to vertex r when centres is empty (every vertex a centre).
struct Balls {
  double radius = 0.0;
  int n_vertices = 0;
  std::vector<int> centres;
  std::vector<std::int64_t> offsets{0};
  std::vector<Reached> items;
  int rows() const { return static_cast<int>(offsets.size()) - 1; }
  int centre(int row) const { return centres.empty() ? row : centres[row]; }
  std::span<const Reached> row(int r) const {
    return {items.data() + offsets[r], static_cast<size_t>(offsets[r + 1] - offsets[r])};
  }
  bool empty() const { return items.empty(); }
  size_t bytes() const { return items.size() * sizeof(Reached) + offsets.size() * sizeof(std::int64_t); }
};

// One ball per vertex, in parallel; rows come out in vertex order whatever the thread count.
// `poll` (may be empty) runs between blocks; it throws to interrupt a long computation.
Balls compute_balls(const DistanceOracle& oracle, int n_vertices, double radius, const std::function<void()>& poll = {});
// The same for the given centres only (row r around centres[r]).
Balls compute_balls(const DistanceOracle& oracle, int n_vertices, std::vector<int> centres, double radius,
                    const std::function<void()>& poll = {});

}  // namespace isoring::geodesic
