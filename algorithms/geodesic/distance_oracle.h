// A geodesic distance oracle: what the nodes ask of a mesh's geodesics, whatever computes them
// (fast marching, Dijkstra, exact MMP through CGAL). Thread-safe: every method may be called from
// several threads at once.
#pragma once

#include "algorithms/geodesic/geodesic.h"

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
  // The same when it is at most `within`, else +inf (a propagation stops at that radius).
  virtual double between_within(int a, int b, double within) const;
  // between_within(a, b, within) for each b of `targets`; a propagation reaches them all at once.
  virtual std::vector<double> many_within(int a, std::span<const int> targets, double within) const;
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

// A ball read off a full distance field `d` (d[v] for every vertex): the vertices within `radius`, then
// their neighbours beyond it, as a bounded propagation would give them. `seen` is scratch of #V
// entries, all zero, returned so.
template <class Field>
void ball_from_field(const Surface& s, const Field& d, double radius, std::vector<Reached>& out,
                     std::vector<char>& seen) {
  const size_t first = out.size();
  for (int v = 0; v < s.n_vertices(); ++v)
    if (d[v] <= radius) {
      out.push_back({v, static_cast<float>(d[v])});
      seen[v] = 1;
    }
  const size_t inside = out.size();
  for (size_t k = first; k < inside; ++k) {
    const int u = out[k].vertex;
    for (int e = s.vertex_neighbors.begin(u); e < s.vertex_neighbors.end(u); ++e) {
      const int w = s.vertex_neighbors.items[e];
      if (!seen[w]) {
        seen[w] = 1;
        out.push_back({w, static_cast<float>(d[w])});
      }
    }
  }
  for (size_t k = first; k < out.size(); ++k) seen[out[k].vertex] = 0;
}

// One ball per vertex, in parallel; rows come out in vertex order whatever the thread count.
// `poll` (may be empty) runs between blocks; it throws to interrupt a long computation.
Balls compute_balls(const DistanceOracle& oracle, int n_vertices, double radius,
                    const std::function<void()>& poll = {});
// The same for the given centres only (row r around centres[r]).
Balls compute_balls(const DistanceOracle& oracle, int n_vertices, std::vector<int> centres, double radius,
                    const std::function<void()>& poll = {});

}  // namespace isoring::geodesic
