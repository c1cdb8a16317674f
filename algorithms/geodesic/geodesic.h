// Geodesic distance propagation on triangle meshes: fast marching (Kimmel-Sethian 1998, with the
// unfolding of obtuse triangles) and Dijkstra on the edge graph as the baseline.
//
// A Propagator holds what depends only on the mesh (edge lengths, the unfolded "virtual"
// neighbours of obtuse corners) and is shared by all threads. Each thread brings its own
// Scratch, whose reset costs O(vertices touched), not O(n), so many small radius-bounded
// propagations stay cheap.
#pragma once

#include "algorithms/geometry/surface.h"

#include <limits>
#include <span>
#include <string_view>
#include <utility>
#include <vector>

namespace isoring::geodesic {

enum class Method { fmm, dijkstra, exact };

std::string_view method_name(Method m);

struct Reached {
  int vertex;
  float distance;
};

class Propagator {
 public:
  struct Options {
    // Split obtuse corners by unfolding across the opposite edge (Kimmel-Sethian). When false,
    // obtuse triangles are used as they are, which is only useful to measure what unfolding buys.
    bool unfold_obtuse = true;
    int max_unfold_steps = 20;  // triangles crossed before giving up and keeping edge updates only
  };

  // What the constructor found at the obtuse corners (fmm only).
  struct UnfoldStats {
    int obtuse_corners = 0;
    int split = 0;    // split by a vertex in the acute section (both virtual angles <= 90 degrees)
    int sector = 0;   // split by a vertex of the sector CA..CB only (one virtual angle obtuse)
    int unsplit = 0;  // no vertex found: the corner gets edge updates only
  };

  // The surface must outlive the propagator. Method::exact is not handled here (see make_exact_oracle in
  // distance_oracle.h) and throws std::invalid_argument.
  Propagator(const Surface& surface, Method method);
  Propagator(const Surface& surface, Method method, const Options& options);

  struct Scratch {
    std::vector<double> distance;  // +inf where not reached
    std::vector<unsigned char> state;
    std::vector<int> touched;
    // heap and other per-run storage are implementation details
    std::vector<std::pair<double, int>> heap;  // (distance, vertex) of the trial vertices
    std::vector<int> heap_pos;                 // slot of each vertex in heap, -1 if none
    std::vector<unsigned char> goal;           // 1 at the vertices a run stops after (all zero between runs)
  };
  Scratch make_scratch() const;

  // Propagates from `sources` (distance 0 each) until every vertex within `max_distance` is final.
  // Appends to `out` every vertex whose final distance is <= max_distance, and also the vertices
  // just outside (the front) with their tentative distance (> max_distance), so that a caller can
  // interpolate along edges that cross the isoline. Order of `out`: increasing distance for the
  // final ones, then the front in no particular order. Distances are rounded to float on the side of
  // max_distance where they belong. The scratch is left clean for the next call.
  void propagate(std::span<const int> sources, double max_distance, Scratch& scratch, std::vector<Reached>& out) const;

  // Distances from `sources` to every vertex (+inf where unreachable, e.g. another component).
  std::vector<double> distances_from(std::span<const int> sources, Scratch& scratch) const;

  // Distance from a to b, stopping the propagation as soon as b is final, or (+inf) once the front
  // passes `within`.
  double distance(int a, int b, Scratch& scratch, double within = std::numeric_limits<double>::infinity()) const;

  // Distances from a to each of `targets` (+inf beyond `within`), by one propagation that stops once
  // all of them are final: the same values as distance(a, b) for each b, for the cost of the farthest.
  std::vector<double> distances_to(int a, std::span<const int> targets, Scratch& scratch,
                                   double within = std::numeric_limits<double>::infinity()) const;

  const Surface& surface() const { return surface_; }
  Method method() const { return method_; }
  const UnfoldStats& unfold_stats() const { return unfold_stats_; }

 private:
  // Edge of the graph, for Dijkstra.
  struct Edge {
    int to;
    double length;
  };
  // When `from` becomes final, `to` is updated along the (possibly virtual) edge of length
  // `length` and, if `other` >= 0 is final too, from the triangle (from, other, to). The other
  // fields are the triangle's precomputed coefficients (see make_update); k1 = s1 k3 is formed where
  // it is used, which keeps a record at 64 bytes (fast marching waits on these records).
  struct Update {
    int to = -1;
    int other = -1;
    double length = 0.0;
    double k2 = 0.0, k3 = 0.0;
    double s0 = 0.0, q01 = 0.0, s1 = 0.0, q11 = 0.0;
  };

  // A vertex D found by unfolding across the edge opposite an obtuse corner, in the corner's
  // plane frame (C at the origin, A on the x axis).
  struct Split {
    int vertex = -1;
    double x = 0.0, y = 0.0;
    bool in_section = false;
  };

  void build_edges();
  void build_fmm(const Options& options);
  static Update make_update(int c, int y, double xx, double xy, double yy);
  static Update make_edge(int c, double length);
  int across(int face, int p, int q) const;
  Split unfold(int face, int c, int a, int b, int max_steps) const;
  void run(std::span<const int> sources, double max_distance, std::span<const int> stop_after, Scratch& scratch,
           std::vector<Reached>* out) const;
  void reset(Scratch& scratch) const;

  const Surface& surface_;
  Method method_;
  std::vector<int> edge_offsets_;  // row v of edges_ is [edge_offsets_[v], edge_offsets_[v + 1])
  std::vector<Edge> edges_;
  std::vector<int> update_offsets_;  // row v of updates_: the updates triggered when v becomes final
  std::vector<Update> updates_;
  UnfoldStats unfold_stats_;
};

inline constexpr double kInf = std::numeric_limits<double>::infinity();

}  // namespace isoring::geodesic
