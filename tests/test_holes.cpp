// Cutting holes: which faces go, what stays (every vertex, so ground truth by index), the seed, and the
// node through the engine.
#include "algorithms/geometry/holes.h"
#include "algorithms/geometry/primitives.h"
#include "nodes/types.h"
#include "node_runner.h"

#include <doctest/doctest.h>

#include <cmath>
#include <stdexcept>

using namespace isoring;

namespace {

holes::Options holes_of(int count, double radius, std::uint64_t seed = 1) {
  holes::Options o;
  o.count = count;
  o.radius = radius;
  o.seed = seed;
  return o;
}

}  // namespace

TEST_CASE("holes::cut: exactly the faces whose centroid lies within the radius of a centre go, every vertex stays") {
  const Surface sphere = primitives::icosphere(1.0, 3);
  const holes::Result r = holes::cut(sphere, holes_of(3, 0.4, 5));
  REQUIRE(r.centres.size() == 3);
  CHECK(r.surface.n_vertices() == sphere.n_vertices());
  CHECK(r.surface.positions == sphere.positions);
  CHECK(r.faces_removed > 0);
  CHECK(r.surface.n_faces() + r.faces_removed == sphere.n_faces());
  auto near_a_centre = [&](const Face& f) {
    const Vec3 c = (sphere.positions[f[0]] + sphere.positions[f[1]] + sphere.positions[f[2]]) / 3.0;
    for (int v : r.centres)
      if ((c - sphere.positions[v]).norm() <= 0.4) return true;
    return false;
  };
  int removed = 0;
  for (const Face& f : sphere.faces) removed += near_a_centre(f);
  CHECK(removed == r.faces_removed);
  for (const Face& f : r.surface.faces) CHECK_FALSE(near_a_centre(f));
  CHECK(r.surface.area < sphere.area);
  // The same seed, the same holes; another seed, others.
  CHECK(holes::cut(sphere, holes_of(3, 0.4, 5)).centres == r.centres);
  CHECK(holes::cut(sphere, holes_of(3, 0.4, 6)).centres != r.centres);
  // No hole, or a zero radius: every face stays.
  CHECK(holes::cut(sphere, holes_of(0, 0.4)).surface.faces == sphere.faces);
  CHECK(holes::cut(sphere, holes_of(2, 0.0)).surface.n_faces() == sphere.n_faces());
  CHECK_THROWS_AS(holes::cut(sphere, holes_of(-1, 0.4)), std::invalid_argument);
  CHECK_THROWS_AS(holes::cut(sphere, holes_of(1, -0.4)), std::invalid_argument);
  CHECK_THROWS_AS(holes::cut(sphere, holes_of(1, std::nan(""))), std::invalid_argument);
}

TEST_CASE("cut_holes node: through the engine, a hole with its boundary loop, and a cut of every face refused") {
  auto run = isoring::testing::run_snippet(R"(
  src:   {type: load, params: {path: "builtin:creature"}}
  holed: {type: cut_holes, in: {mesh: src.mesh}, params: {holes: 1, radius: 0.05, seed: 3}}
  same:  {type: cut_holes, in: {mesh: src.mesh}, params: {holes: 0}}
  geo:   {type: geodesic, in: {mesh: holed.mesh}, params: {method: fmm, radius: 0.05, centres: sample, spacing: 0.1}}
)");
  REQUIRE_MESSAGE(run.result.ok, run.result.error);
  auto src = run.output<Mesh>("src", "mesh");
  auto holed = run.output<Mesh>("holed", "mesh");
  CHECK(holed->surface.n_vertices() == src->surface.n_vertices());
  CHECK(holed->surface.n_faces() < src->surface.n_faces());
  CHECK(holed->boundary_loops == src->boundary_loops + 1);
  CHECK(run.metrics_of("holed").at("faces_removed").get<int>() == src->surface.n_faces() - holed->surface.n_faces());
  CHECK(run.metrics_of("holed").at("boundary_loops").get<int>() == holed->boundary_loops);
  CHECK(run.output<Mesh>("same", "mesh") == src);

  const auto all = isoring::testing::run_snippet(R"(
  src: {type: load, params: {path: "builtin:creature"}}
  bad: {type: cut_holes, in: {mesh: src.mesh}, params: {holes: 1, radius: 10}}
)");
  CHECK_FALSE(all.result.ok);
  CHECK(all.result.error.find("the holes cut every face") != std::string::npos);
}

TEST_CASE("holes::cut: the same holes in a renumbered file") {
  const Surface sphere = primitives::icosphere(1.0, 3);
  const int n = sphere.n_vertices();
  std::vector<int> perm(n);
  for (int v = 0; v < n; ++v) perm[v] = (v * 7919) % n;  // 7919 is prime to 642
  std::vector<Vec3> positions(n);
  for (int v = 0; v < n; ++v) positions[perm[v]] = sphere.positions[v];
  std::vector<Face> faces;
  for (const Face& f : sphere.faces) faces.push_back({perm[f[0]], perm[f[1]], perm[f[2]]});
  const Surface renumbered = Surface::build(positions, faces);
  const holes::Result a = holes::cut(sphere, holes_of(2, 0.4, 9));
  const holes::Result b = holes::cut(renumbered, holes_of(2, 0.4, 9));
  REQUIRE(a.centres.size() == b.centres.size());
  for (size_t i = 0; i < a.centres.size(); ++i) CHECK(perm[a.centres[i]] == b.centres[i]);
  CHECK(a.faces_removed == b.faces_removed);
}
