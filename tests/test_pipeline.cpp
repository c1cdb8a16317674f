// Node-level tests through the engine: the feature graph, the error metric on known maps, the
// all-pairs mode, and the paper graph end to end on the procedural pair.
#include "node_runner.h"

#include "algorithms/geometry/primitives.h"
#include "engine/context.h"
#include "nodes/types.h"

#include <doctest/doctest.h>

#include <cmath>

using namespace isoring;

namespace {

constexpr engine::Input<Mesh> kMeshIn{"mesh", ""};
constexpr engine::Output<Mesh> kMeshOut{"mesh", ""};
constexpr engine::Output<Correspondences> kCorrespondences{"correspondences", ""};

// A flat 21 x 11 grid of unit spacing 0.1, for maps whose geodesic error is known exactly.
engine::NodeType test_grid() {
  engine::NodeType t;
  t.name = "test_grid";
  t.doc = "test: a flat grid";
  t.outputs = {kMeshOut};
  t.run = [](engine::NodeContext& ctx) {
    auto m = std::make_shared<Mesh>();
    m->name = "grid";
    m->surface = primitives::grid(21, 11, 2.0, 1.0);
    m->components = 1;
    ctx.out(kMeshOut, std::move(m));
  };
  return t;
}

// Maps grid vertex (i, j) to (i + shift, j) for the vertices where that exists.
engine::NodeType test_shift_map() {
  engine::NodeType t;
  t.name = "test_shift_map";
  t.doc = "test: a shifted map on a grid";
  t.inputs = {kMeshIn};
  t.outputs = {kCorrespondences};
  t.params = {engine::int_param("shift", 0, "")};
  t.run = [](engine::NodeContext& ctx) {
    auto mesh = ctx.in(kMeshIn);
    const int shift = static_cast<int>(ctx.params().integer("shift"));
    auto c = std::make_shared<Correspondences>();
    c->source = c->target = mesh;
    for (int j = 0; j < 11; ++j)
      for (int i = 0; i + shift < 21; ++i) c->matches.push_back({j * 21 + i, j * 21 + i + shift, 1.0});
    ctx.out(kCorrespondences, std::move(c));
  };
  return t;
}

const engine::Registry& fakes() {
  static const engine::Registry registry = isoring::testing::with_types({test_grid(), test_shift_map()});
  return registry;
}

isoring::testing::SnippetRun run_snippet(const std::string& yaml, const std::vector<std::string>& overrides = {},
                                         int threads = 0) {
  return isoring::testing::run_snippet(yaml, overrides, threads, {}, fakes());
}

const char* kErrorGraph = R"(
  grid:  {type: test_grid}
  geo:   {type: geodesic, in: {mesh: grid.mesh}, params: {radius: 0}}
  map:   {type: test_shift_map, in: {mesh: grid.mesh}}
  error: {type: error, in: {correspondences: map.correspondences, geodesics: geo.geodesics}, params: {truth: identity}}
)";

}  // namespace

TEST_CASE("error: the identity map has error 0, a shifted map the known error") {
  auto exact = run_snippet(kErrorGraph, {"map.shift=0"});
  REQUIRE(exact.result.ok);
  CHECK(exact.result.metrics["mean_error"].get<double>() == 0.0);
  CHECK(exact.result.metrics["hit_0.05"].get<double>() == 1.0);
  CHECK(exact.result.metrics["n_matches"].get<int>() == 21 * 11);

  // Shifting by 3 columns moves every match 0.3 along a grid line, where fast marching is exact;
  // over sqrt(area) = sqrt(2) that is 0.3 / 1.41421 = 0.2121.
  auto shifted = run_snippet(kErrorGraph, {"map.shift=3"});
  REQUIRE(shifted.result.ok);
  const double expected = 0.3 / std::sqrt(2.0);
  CHECK(shifted.result.metrics["mean_error"].get<double>() == doctest::Approx(expected).epsilon(1e-6));
  CHECK(shifted.result.metrics["mean_error_units"].get<double>() == doctest::Approx(0.3).epsilon(1e-6));
  CHECK(shifted.result.metrics["hit_0.10"].get<double>() == 0.0);
  CHECK(shifted.result.metrics["hit_0.25"].get<double>() == 1.0);
  CHECK(shifted.result.metrics["n_matches"].get<int>() == 18 * 11);
  // The longest geodesic of a 2 x 1 rectangle is its diagonal.
  CHECK(shifted.result.metrics["e_max"].get<double>() == doctest::Approx(std::sqrt(5.0)).epsilon(0.01));
}

TEST_CASE("error: a ground truth that cannot be read is refused naming the file") {
  auto run = run_snippet(kErrorGraph, {"error.truth=sym:/nonexistent/cat.sym"});
  CHECK_FALSE(run.result.ok);
  CHECK(run.result.error.find("/nonexistent/cat.sym: cannot open the ground-truth file") != std::string::npos);
  auto bad = run_snippet(kErrorGraph, {"error.truth=identitty"});
  CHECK(bad.result.error.find("unknown ground truth \"identitty\"") != std::string::npos);
}

TEST_CASE("features are the same at 1, 2 and 4 threads") {
  const std::string graph = R"(
  src:  {type: load, params: {path: "builtin:creature"}}
  geo:  {type: geodesic, in: {mesh: src.mesh}, params: {radius: 0.06}}
  desc: {type: descriptor, in: {geodesics: geo.geodesics}, params: {radius: 0.06, rings: 5, area: partial}}
  nms:  {type: nms, in: {descriptor: desc.descriptor}}
)";
  auto reference = run_snippet(graph, {}, 1);
  REQUIRE(reference.result.ok);
  auto f1 = reference.output<Features>("nms", "features");
  CHECK(f1->vertices.size() > 10);
  for (int threads : {2, 4}) {
    auto run = run_snippet(graph, {}, threads);
    REQUIRE(run.result.ok);
    auto f = run.output<Features>("nms", "features");
    CHECK(f->vertices == f1->vertices);
    CHECK((f->scores - f1->scores).cwiseAbs().maxCoeff() == 0.0);
  }
}

TEST_CASE("geodesic all_pairs: symmetric, agrees with local vicinities, refused over the memory budget") {
  const std::string graph = R"(
  src:   {type: load, params: {path: "builtin:creature"}}
  local: {type: geodesic, in: {mesh: src.mesh}, params: {radius: 0.05}}
  map:   {type: geodesic, in: {mesh: src.mesh}, params: {radius: 0.05, mode: all_pairs}}
  d1:    {type: descriptor, in: {geodesics: local.geodesics}, params: {radius: 0.05}}
  d2:    {type: descriptor, in: {geodesics: map.geodesics}, params: {radius: 0.05}}
)";
  auto run = run_snippet(graph);
  REQUIRE(run.result.ok);
  auto map = run.output<Geodesics>("map", "geodesics");
  const int n = map->n();
  for (int i = 0; i < n; i += 97)
    for (int j = 0; j < n; j += 89) CHECK(map->all_pairs[size_t(i) * n + j] == map->all_pairs[size_t(j) * n + i]);
  // The symmetrized map differs from one-way propagation by fast marching's small asymmetry only.
  auto d1 = run.output<Descriptor>("d1", "descriptor"), d2 = run.output<Descriptor>("d2", "descriptor");
  CHECK((d1->scores - d2->scores).cwiseAbs().mean() < 0.01);

  auto refused = run_snippet(graph, {"map.memory_budget_mib=1"});
  CHECK_FALSE(refused.result.ok);
  CHECK(refused.result.error.find("needs 56 MiB, over memory_budget_mib = 1") != std::string::npos);

  // Local vicinities are estimated and refused before they are allocated, too.
  auto wide = run_snippet(graph, {"local.radius=1.5", "local.memory_budget_mib=50"});
  CHECK_FALSE(wide.result.ok);
  CHECK(wide.result.error.find("node 'local' (geodesic): vicinities of radius") == 0);
  CHECK(wide.result.error.find("over memory_budget_mib = 50") != std::string::npos);
}

TEST_CASE("the paper graph recovers the planted correspondence of the procedural pair") {
  // The default vars of graphs/paper.yaml are the procedural creature and its bent copy.
  auto graph = engine::load_graph_file((isoring::testing::source_dir() / "graphs" / "paper.yaml").string());
  struct {
    engine::RunResult result;
  } run{engine::execute(graph)};
  REQUIRE_MESSAGE(run.result.ok, run.result.error);
  const auto& m = run.result.metrics;
  CHECK(m["n_matches"].get<int>() >= 50);
  CHECK_MESSAGE(m["best_error"].get<double>() < 0.03, "best_error " << m["best_error"].get<double>());
  CHECK(m["hit_0.10"].get<double>() >= 0.95);
}

TEST_CASE("through the engine, the relative-radius descriptor does not change when the mesh is scaled") {
  // The example `scale` node scales the creature by 3.5; relative radii scale with sqrt(area).
  auto run = run_snippet(R"(
  src:    {type: load, params: {path: "builtin:creature"}}
  big:    {type: scale, in: {mesh: src.mesh}, params: {factor: 3.5}}
  geo:    {type: geodesic, in: {mesh: src.mesh}, params: {radius: 0.06}}
  geo_b:  {type: geodesic, in: {mesh: big.mesh}, params: {radius: 0.06}}
  desc:   {type: descriptor, in: {geodesics: geo.geodesics}, params: {radius: 0.06, rings: 4}}
  desc_b: {type: descriptor, in: {geodesics: geo_b.geodesics}, params: {radius: 0.06, rings: 4}}
)");
  REQUIRE(run.result.ok);
  auto a = run.output<Descriptor>("desc", "descriptor"), b = run.output<Descriptor>("desc_b", "descriptor");
  CHECK(b->radii.back() == doctest::Approx(3.5 * a->radii.back()));
  CHECK((a->scores - b->scores).cwiseAbs().maxCoeff() < 1e-6);
}
