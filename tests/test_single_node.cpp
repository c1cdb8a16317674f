// Node types run alone through testing::SingleNode, on inputs handed in as values: no upstream chain
// of nodes to build for what a test wants of one node.
#include "tests/node_runner.h"

#include "algorithms/evaluation/map_error.h"
#include "nodes/types.h"

#include <doctest/doctest.h>

#include <cmath>
#include <fstream>
#include <iterator>
#include <utility>

using namespace isoring;
using isoring::testing::SingleNode;

namespace {

std::shared_ptr<const Mesh> procedural(const std::string& name) {
  SingleNode load("load");
  REQUIRE(load.param("path", "builtin:" + name).run().ok);
  return load.output<Mesh>("mesh");
}

// The identity map on the first `n` vertices, each moved by `shift` vertices.
std::shared_ptr<const Correspondences> map_of(const std::shared_ptr<const Mesh>& mesh, int n, int shift) {
  auto c = std::make_shared<Correspondences>();
  c->source = c->target = mesh;
  for (int v = 0; v < n; ++v) c->matches.push_back({v, v + shift, 1.0});
  return c;
}

}  // namespace

TEST_CASE("single node: alternatives passes two maps on as hypotheses, and refuses nested ones and other meshes") {
  const auto mesh = procedural("creature");
  SingleNode both("alternatives");
  both.input<Correspondences>("first", map_of(mesh, 10, 0)).input<Correspondences>("second", map_of(mesh, 4, 1));
  REQUIRE(both.run().ok);
  const auto hypotheses = both.output<Hypotheses>("hypotheses");
  REQUIRE(hypotheses->maps.size() == 2);
  CHECK(hypotheses->maps[0].size() == 10);
  REQUIRE(hypotheses->maps[1].size() == 4);
  CHECK(hypotheses->maps[1][0].target_vertex == 1);

  // A map holding consensus groups is several already.
  auto grouped = std::make_shared<Correspondences>(*map_of(mesh, 4, 0));
  grouped->group = {0, 0, 1, 1};
  SingleNode nested("alternatives");
  nested.input<Correspondences>("first", grouped).input<Correspondences>("second", map_of(mesh, 4, 0));
  CHECK_FALSE(nested.run().ok);
  CHECK(nested.outcome().error.find("already holds hypotheses") != std::string::npos);
  CHECK_FALSE(nested.output<Hypotheses>("hypotheses"));
  // The same groups as hypotheses, group 0 first, as a discretize node gives them.
  const auto split = hypotheses_of(*grouped);
  REQUIRE(split->maps.size() == 2);
  CHECK(split->maps[1].front().source_vertex == 2);
  CHECK(hypotheses_of(*map_of(mesh, 3, 0))->maps.size() == 1);

  SingleNode apart("alternatives");
  apart.input<Correspondences>("first", map_of(mesh, 4, 0))
      .input<Correspondences>("second", map_of(procedural("creature-bent"), 4, 0));
  CHECK_FALSE(apart.run().ok);
  CHECK(apart.outcome().error.find("between the same source and target meshes") != std::string::npos);
}

TEST_CASE("single node: join puts the second set of hypotheses after the first, and refuses other meshes") {
  const auto mesh = procedural("creature");
  auto two = [&](int n, int shift) {
    SingleNode pair("alternatives");
    pair.input<Correspondences>("first", map_of(mesh, n, shift)).input<Correspondences>("second", map_of(mesh, 3, 0));
    REQUIRE(pair.run().ok);
    return pair.output<Hypotheses>("hypotheses");
  };
  SingleNode join("join");
  join.input<Hypotheses>("first", two(10, 0)).input<Hypotheses>("second", two(6, 2));
  REQUIRE(join.run().ok);
  const auto joined = join.output<Hypotheses>("hypotheses");
  REQUIRE(joined->maps.size() == 4);
  CHECK(joined->maps[0].size() == 10);  // the first's maps first: zoomout places the first map's sources
  CHECK(joined->maps[1].size() == 3);
  REQUIRE(joined->maps[2].size() == 6);
  CHECK(joined->maps[2][0].target_vertex == 2);
  CHECK(joined->source == mesh);

  auto other = std::make_shared<Hypotheses>(*two(4, 0));
  other->target = procedural("creature-bent");
  SingleNode apart("join");
  apart.input<Hypotheses>("first", two(4, 0)).input<Hypotheses>("second", other);
  CHECK_FALSE(apart.run().ok);
  CHECK(apart.outcome().error.find("between the same source and target meshes") != std::string::npos);
}

TEST_CASE("single node: the error node scores a hand-made map against the identity") {
  const auto mesh = procedural("creature");
  SingleNode geodesic("geodesic");
  REQUIRE(geodesic.param("radius", "0").input<Mesh>("mesh", mesh).run().ok);
  const auto geodesics = geodesic.output<Geodesics>("geodesics");

  SingleNode exact("error");
  exact.param("truth", "identity").input<Correspondences>("correspondences", map_of(mesh, 50, 0));
  REQUIRE(exact.input<Geodesics>("geodesics", geodesics).run().ok);
  CHECK(exact.metrics()["best_error"].get<double>() == 0.0);
  CHECK(exact.metrics()["n_matches"].get<int>() == 50);

  // Each of 50 vertices matched to a neighbour: the error is the length of that edge, which a geodesic
  // along the surface cannot beat and a first-order FMM front overshoots by little.
  auto neighbours = std::make_shared<Correspondences>();
  neighbours->source = neighbours->target = mesh;
  double edges = 0;
  const Surface& s = mesh->surface;
  for (int v = 0; v < s.n_vertices() && neighbours->matches.size() < 50; v += s.n_vertices() / 50) {
    const int w = s.vertex_neighbors.items[s.vertex_neighbors.begin(v)];
    neighbours->matches.push_back({v, w, 1.0});
    edges += (s.positions[v] - s.positions[w]).norm();
  }
  const double mean_edge = edges / neighbours->matches.size() / std::sqrt(s.area);
  SingleNode shifted("error");
  shifted.param("truth", "identity").input<Correspondences>("correspondences", neighbours);
  REQUIRE(shifted.input<Geodesics>("geodesics", geodesics).run().ok);
  CHECK(shifted.metrics()["best_error"].get<double>() >= 0.999 * mean_edge);
  CHECK(shifted.metrics()["best_error"].get<double>() <= 1.2 * mean_edge);
}

TEST_CASE("single node: landmarks makes the error nodes' fields ahead, passes the geodesics on, and changes no error") {
  const auto mesh = procedural("creature");
  auto geodesics_of = [&] {
    SingleNode geodesic("geodesic");
    REQUIRE(geodesic.param("radius", "0.1").input<Mesh>("mesh", mesh).run().ok);
    return geodesic.output<Geodesics>("geodesics");
  };
  const auto ahead = geodesics_of();
  CHECK(ahead->memo->landmarks.fields.empty());
  SingleNode marks("landmarks");
  REQUIRE(marks.param("truth", "identity").input<Geodesics>("geodesics", ahead).run().ok);
  CHECK(marks.output<Geodesics>("geodesics") == ahead);
  CHECK(ahead->memo->landmarks.fields.size() == static_cast<size_t>(map_error::kLandmarks));

  // Without ground truth the error nodes measure nothing: no fields are made.
  const auto idle = geodesics_of();
  SingleNode no_truth("landmarks");
  REQUIRE(no_truth.input<Geodesics>("geodesics", idle).run().ok);
  CHECK(idle->memo->landmarks.fields.empty());

  // The same errors from geodesics whose fields were made ahead and from those that make them on demand.
  auto dense_error = [&](const std::shared_ptr<const Geodesics>& g) {
    SingleNode error("error");
    error.param("truth", "identity").param("exact_within", "0.02");
    REQUIRE(error.input<Correspondences>("correspondences", map_of(mesh, mesh->surface.n_vertices() - 40, 40))
                .input<Geodesics>("geodesics", g)
                .run()
                .ok);
    return error.metrics();
  };
  const auto made_ahead = dense_error(ahead), on_demand = dense_error(geodesics_of());
  CHECK(made_ahead["errors_estimated"].get<int>() > 0);
  CHECK(made_ahead["mean_error"].get<double>() == on_demand["mean_error"].get<double>());
  CHECK(made_ahead["e_max"].get<double>() == on_demand["e_max"].get<double>());
}

TEST_CASE("single node: bad params, missing or mistyped inputs and broken contracts are refused before running") {
  CHECK_THROWS_WITH_AS(SingleNode("no_such_type"), "no node type no_such_type", std::invalid_argument);
  SingleNode decimate("decimate");
  CHECK_THROWS_WITH_AS(decimate.param("vertexes", "10"), "decimate has no param vertexes", std::invalid_argument);
  CHECK_THROWS_WITH_AS(decimate.param("ratio", "2"), doctest::Contains("ratio: "), std::invalid_argument);
  CHECK_THROWS_WITH_AS(decimate.run(), "input mesh is not given", std::invalid_argument);
  CHECK_THROWS_WITH_AS(decimate.input<Geodesics>("mesh", nullptr), "input mesh of decimate takes Mesh",
                       std::invalid_argument);
  decimate.input<Mesh>("mesh", procedural("creature")).param("vertices", "2");
  // The type's contract, as `isoring validate` would say it.
  CHECK_THROWS_WITH_AS(decimate.run(), doctest::Contains("vertices: param vertices = 2 is below 4"),
                       std::invalid_argument);
  REQUIRE(decimate.param("vertices", "500").run().ok);
  CHECK(decimate.output<Mesh>("mesh")->surface.n_vertices() <= 500);
}

TEST_CASE("single node: descriptor, the base radius in mean edge lengths, with a warning on a coarse mesh") {
  // Through the engine, for the run log: radius 0.08 spans about 5 mean edges of the creature, 0.02
  // about 1.
  const auto dir = isoring::testing::fresh_dir("radius-edges");
  const auto run = isoring::testing::run_snippet(
      "  mesh:   {type: load, params: {path: builtin:creature}}\n"
      "  geo:    {type: geodesic, in: {mesh: mesh.mesh}, params: {radius: 0.08, centres: sample, spacing: 0.03}}\n"
      "  wide:   {type: descriptor, in: {geodesics: geo.geodesics}, params: {radius: 0.08, rings: 3}}\n"
      "  narrow: {type: descriptor, in: {geodesics: geo.geodesics}, params: {radius: 0.02, rings: 3}}\n",
      {}, 0, dir / "run");
  REQUIRE(run.result.ok);
  const auto mesh = procedural("creature");
  const Surface& s = mesh->surface;
  for (const auto& id_radius : {std::pair{"wide", 0.08}, std::pair{"narrow", 0.02}}) {
    // Not a structured binding: CAPTURE's lambda cannot name one before C++20 on clang.
    const char* id = id_radius.first;
    const double radius = id_radius.second;
    CAPTURE(id);
    const auto& node = run.result.nodes[static_cast<size_t>(run.graph.index_of(id))];
    CHECK(node.metrics["radius_edges"].get<double>() ==
          doctest::Approx(radius * std::sqrt(s.area) / s.mean_edge_length));
  }
  std::ifstream in(dir / "run" / "run.log");
  const std::string log((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  CHECK(log.find("[narrow] warning: the descriptor radius spans") != std::string::npos);
  CHECK(log.find("[wide] warning") == std::string::npos);
}
