// Quadric decimation: exact vertex counts, kept vertices that map back to the input, area and
// orientation, non-manifold input, and the node through the engine.
#include "algorithms/geometry/decimate.h"
#include "algorithms/io/mesh_io.h"
#include "algorithms/geometry/primitives.h"
#include "nodes/types.h"
#include "node_runner.h"

#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

using namespace isoring;

namespace {

// Every kept vertex is an input vertex, at its exact position, each at most once.
void check_maps_back(const Surface& out, const std::vector<int>& original_index, const Surface& in) {
  REQUIRE(static_cast<int>(original_index.size()) == out.n_vertices());
  for (int i = 0; i < out.n_vertices(); ++i) {
    REQUIRE(original_index[i] >= 0);
    REQUIRE(original_index[i] < in.n_vertices());
    if (i > 0) REQUIRE(original_index[i - 1] < original_index[i]);  // ascending, hence distinct
    REQUIRE(out.positions[i] == in.positions[original_index[i]]);
  }
}

void check_clean(const Surface& s) {
  const mesh_io::Topology t = mesh_io::analyze(s);
  CHECK(t.components == 1);
  CHECK(t.boundary_edges == 0);
  CHECK(t.nonmanifold_edges == 0);
  CHECK(t.inconsistent_edges == 0);
  CHECK(t.isolated_vertices == 0);
}

decimate::Options target(int n) {
  decimate::Options o;
  o.target_vertices = n;
  return o;
}

}  // namespace

TEST_CASE("decimating an icosphere: exact count, kept vertices map back, area and topology preserved") {
  const Surface sphere = primitives::icosphere(1.0, 3);  // 642 vertices
  const decimate::Result r = decimate::decimate(sphere, target(200));
  // Each collapse removes exactly one vertex and a closed sphere never runs out of legal collapses.
  CHECK(r.surface.n_vertices() == 200);
  CHECK(r.surface.n_faces() == 2 * 200 - 4);
  CHECK(r.refused_faces == 0);
  check_maps_back(r.surface, r.original_index, sphere);
  CHECK(std::abs(r.surface.area - sphere.area) < 0.03 * sphere.area);  // -1.5% here
  check_clean(r.surface);
}

TEST_CASE("decimation is deterministic and scale-free") {
  const Surface sphere = primitives::icosphere(1.0, 3);
  const decimate::Result r = decimate::decimate(sphere, target(150));
  const decimate::Result again = decimate::decimate(sphere, target(150));
  CHECK(again.original_index == r.original_index);
  CHECK(again.surface.faces == r.surface.faces);
  std::vector<Vec3> big = sphere.positions;
  for (Vec3& p : big) p *= 64.0;  // a power of two keeps the normalized coordinates bit-identical
  CHECK(decimate::decimate(Surface::build(big, sphere.faces), target(150)).original_index == r.original_index);
}

TEST_CASE("decimation copes with inconsistently oriented faces") {
  const Surface sphere = primitives::icosphere(1.0, 3);  // 642 vertices
  std::vector<Face> faces = sphere.faces;
  for (size_t f = 3; f < faces.size(); f += 5) std::swap(faces[f][1], faces[f][2]);  // face 0 kept
  const Surface flipped = Surface::build(sphere.positions, faces);
  REQUIRE(mesh_io::analyze(flipped).inconsistent_edges > 0);
  const decimate::Result r = decimate::decimate(flipped, target(150));
  CHECK(r.refused_faces == 0);
  CHECK(r.surface.n_vertices() == 150);
  check_maps_back(r.surface, r.original_index, flipped);
  check_clean(r.surface);
  // Re-oriented from face 0, the faces are those of the clean sphere, and so is the result.
  CHECK(r.original_index == decimate::decimate(sphere, target(150)).original_index);
}

TEST_CASE("decimation targets: ratio, nothing to do, and refused targets") {
  const Surface sphere = primitives::icosphere(1.0, 3);
  SUBCASE("ratio keeps that fraction") {
    decimate::Options o;
    o.ratio = 0.25;
    CHECK(decimate::resolve_target(642, o) == 161);  // 160.5 rounded
    CHECK(decimate::decimate(sphere, o).surface.n_vertices() == 161);
  }
  SUBCASE("a target at or above the vertex count returns the input") {
    for (int n : {642, 10000}) {
      const decimate::Result r = decimate::decimate(sphere, target(n));
      CHECK(r.surface.faces == sphere.faces);
      check_maps_back(r.surface, r.original_index, sphere);
      CHECK(r.original_index.size() == 642);
    }
  }
  SUBCASE("refused targets") {
    CHECK_THROWS_AS(decimate::decimate(sphere, target(3)), std::invalid_argument);
    CHECK_THROWS_AS(decimate::decimate(sphere, target(-5)), std::invalid_argument);
    CHECK_THROWS_AS(decimate::decimate(sphere, decimate::Options{}), std::invalid_argument);  // neither given
    decimate::Options o;
    o.ratio = 1.5;
    CHECK_THROWS_AS(decimate::decimate(sphere, o), std::invalid_argument);
    o.ratio = 0.001;  // 1 vertex
    CHECK_THROWS_AS(decimate::decimate(sphere, o), std::invalid_argument);
  }
}

TEST_CASE("decimation: non-manifold faces are counted, and refused beyond 1%") {
  const Surface sphere = primitives::icosphere(1.0, 3);  // 1280 faces
  SUBCASE("a fin on an edge is left out and counted") {
    std::vector<Vec3> positions = sphere.positions;
    std::vector<Face> faces = sphere.faces;
    positions.push_back(1.5 * (positions[faces[0][0]] + positions[faces[0][1]]) / 2);
    faces.push_back({faces[0][0], faces[0][1], static_cast<int>(positions.size()) - 1});  // a third face on an edge
    const Surface fin = Surface::build(positions, faces);
    const decimate::Result r = decimate::decimate(fin, target(200));
    CHECK(r.refused_faces == 1);
    CHECK(r.surface.n_vertices() == 200);  // the fin's tip is kept, isolated
    check_maps_back(r.surface, r.original_index, fin);
  }
  SUBCASE("every face twice is refused") {
    std::vector<Face> faces = sphere.faces;
    faces.insert(faces.end(), sphere.faces.begin(), sphere.faces.end());
    CHECK_THROWS_AS(decimate::decimate(Surface::build(sphere.positions, faces), target(200)), std::runtime_error);
  }
}

TEST_CASE("decimate node: counts, the map to the file, chaining and passing small meshes through") {
  auto run = isoring::testing::run_snippet(R"(
  src: {type: load, params: {path: "builtin:creature"}}
  dec: {type: decimate, in: {mesh: src.mesh}, params: {vertices: 2000}}
  again: {type: decimate, in: {mesh: dec.mesh}, params: {vertices: 0, ratio: 0.5}}
  same: {type: decimate, in: {mesh: src.mesh}}
)");
  REQUIRE_MESSAGE(run.result.ok, run.result.error);
  auto src = run.output<Mesh>("src", "mesh");
  auto dec = run.output<Mesh>("dec", "mesh");
  CHECK(dec->name == src->name);
  CHECK(dec->path == src->path);
  CHECK(dec->surface.n_vertices() == 2000);
  CHECK(dec->components == 1);
  CHECK(run.result.metrics["dec.vertices"] == 2000);
  check_maps_back(dec->surface, dec->original_index, src->surface);
  CHECK(dec->original_surface.get() == &src->surface);  // shared, not copied

  // Decimating again composes the maps: indices still point into the file's mesh.
  auto again = run.output<Mesh>("again", "mesh");
  CHECK(again->surface.n_vertices() == 1000);
  CHECK(again->original_surface == dec->original_surface);
  check_maps_back(again->surface, again->original_index, *again->original_surface);
  CHECK(std::includes(dec->original_index.begin(), dec->original_index.end(), again->original_index.begin(),
                      again->original_index.end()));

  // The default (6000, the thesis's scale) is above the creature's 3842 vertices: passed through.
  CHECK(run.output<Mesh>("same", "mesh") == src);
}

TEST_CASE("decimate node: a target below 4 is refused at load, at the param") {
  CHECK_THROWS_WITH(
      isoring::testing::run_snippet(R"(
  src: {type: load, params: {path: "builtin:creature"}}
  dec: {type: decimate, in: {mesh: src.mesh}, params: {vertices: 2}}
)"),
      doctest::Contains("snippet.yaml:4:66: error: nodes.dec.params.vertices: param vertices = 2 is below 4"));
}
