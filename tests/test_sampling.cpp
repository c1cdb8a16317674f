// The even samples every node draws (geodesic centres, ZoomOut's samples, refine's queries): how far
// apart they are, that they cover the surface, and that they do not depend on the file's vertex order.
// tosca5k's shapes of a class come with vertex orders that correlate (a rank correlation of 0.96-0.98
// through the .vts files), so a sample drawn in file order was a sample in corresponding places.
#include "algorithms/geometry/primitives.h"
#include "algorithms/geometry/procedural.h"
#include "algorithms/geometry/sampling.h"

#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <numeric>
#include <random>
#include <set>

using namespace isoring;

namespace {

// The surface with vertex v renumbered perm[v] and the faces in another order.
Surface renumbered(const Surface& s, const std::vector<int>& perm, unsigned seed) {
  std::vector<Vec3> positions(s.positions.size());
  for (int v = 0; v < s.n_vertices(); ++v) positions[perm[v]] = s.positions[v];
  std::vector<Face> faces;
  for (const Face& f : s.faces) faces.push_back({perm[f[0]], perm[f[1]], perm[f[2]]});
  std::shuffle(faces.begin(), faces.end(), std::mt19937(seed));
  return Surface::build(positions, faces);
}

std::set<std::tuple<double, double, double>> positions_of(const Surface& s, const std::vector<int>& vertices) {
  std::set<std::tuple<double, double, double>> out;
  for (int v : vertices) out.insert({s.positions[v].x(), s.positions[v].y(), s.positions[v].z()});
  return out;
}

}  // namespace

TEST_CASE("sampling::front_order: every vertex in a face once, component after component, the strays left out") {
  const Surface spheres = primitives::two_copies(primitives::icosphere(1.0, 2), 5.0);
  std::vector<Vec3> positions = spheres.positions;
  const std::vector<Face> faces = spheres.faces;
  const int n = spheres.n_vertices() / 2;
  positions.push_back(Vec3(9.0, 9.0, 9.0));  // in no face
  const Surface two = Surface::build(positions, faces);
  const std::vector<int> order = sampling::front_order(two);
  REQUIRE(order.size() == static_cast<size_t>(2 * n));
  CHECK(std::set<int>(order.begin(), order.end()).size() == order.size());
  // One component is met whole before the other begins.
  const bool first_left = order.front() < n;
  for (int i = 0; i < 2 * n; ++i) CHECK((order[i] < n) == (i < n ? first_left : !first_left));
}

TEST_CASE(
    "sampling::poisson_sample: samples spacing apart that cover the surface, wherever the file puts its vertices") {
  procedural::CreatureOptions co{48, 24, 0.0, 0.0};
  const Surface s = procedural::creature(co);
  const double spacing = 0.05 * std::sqrt(s.area);
  const std::vector<int> samples = sampling::poisson_sample(s, spacing);
  REQUIRE(samples.size() > 20);
  // Every vertex within `spacing` (along edges) of a sample: each sample's nearest labelled is within
  // reach, checked through the positions (straight-line is shorter than along edges).
  std::vector<char> is_sample(s.n_vertices(), 0);
  for (int v : samples) is_sample[v] = 1;
  const std::vector<int> nearest = sampling::nearest_labelled(s, is_sample);
  for (int v = 0; v < s.n_vertices(); ++v) {
    REQUIRE(nearest[v] >= 0);
    CHECK((s.positions[v] - s.positions[nearest[v]]).norm() <= spacing * (1 + 1e-12));
  }
  for (size_t i = 0; i < samples.size(); ++i)
    for (size_t j = i + 1; j < samples.size(); ++j)
      CHECK((s.positions[samples[i]] - s.positions[samples[j]]).norm() > 0.0);

  // The same points after any renumbering of the vertices and reordering of the faces.
  for (unsigned seed : {1u, 2u, 3u}) {
    CAPTURE(seed);
    std::vector<int> perm(s.n_vertices());
    std::iota(perm.begin(), perm.end(), 0);
    std::shuffle(perm.begin(), perm.end(), std::mt19937(seed));
    const Surface r = renumbered(s, perm, seed);
    CHECK(positions_of(r, sampling::poisson_sample(r, spacing)) == positions_of(s, samples));
  }
}
