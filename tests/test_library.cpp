// The library's front door (include/isoring/isoring.h): the same results as the engine, the reported
// maps found by the export nodes, own node types in an own registry, and errors as the command line's.
#include "engine/context.h"
#include "engine/executor.h"
#include "engine/graph_loader.h"
#include "isoring/isoring.h"
#include "tests/node_runner.h"

#include <doctest/doctest.h>

using namespace isoring;

namespace {

const std::string kGraph = testing::kSmallPairGraph + R"(
  export:   {type: export_correspondences, in: {correspondences: match.correspondences, metrics: error.metrics}}
)";

// A node type of one's own: counts a mesh's vertices.
constexpr engine::Input<Mesh> kMesh{"mesh", "the mesh"};

engine::NodeType vertex_count_type() {
  engine::NodeType t;
  t.name = "vertex_count";
  t.doc = "reports a mesh's vertex count as a metric";
  t.inputs = {kMesh};
  t.run = [](engine::NodeContext& ctx) { ctx.metric("vertex_count", ctx.in(kMesh)->surface.n_vertices()); };
  return t;
}

}  // namespace

TEST_CASE("library: a run gives the engine's metrics, the exported map and every node's record") {
  const Experiment e = Experiment::from_text(kGraph, "small.yaml", {"radius=0.06"});
  CHECK(e.node_ids().front() == "src");
  RunSettings settings;
  settings.threads = 2;
  const Result r = e.run(settings);
  REQUIRE_MESSAGE(r.ok(), r.error());
  const auto direct = testing::run_snippet(kGraph, {"radius=0.06"}, 2);
  CHECK(r.metrics() == direct.result.metrics);
  CHECK(r.nodes().size() == e.graph().nodes.size());
  auto corr = r.correspondences();
  REQUIRE(corr);
  CHECK(corr == r.output<Correspondences>("match", "correspondences"));
  CHECK(corr->matches.size() == direct.output<Correspondences>("match", "correspondences")->matches.size());
  CHECK_FALSE(r.dense_map());  // this graph makes none
  CHECK(r.dense_targets().empty());
  CHECK_FALSE(r.output<Mesh>("nosuch", "mesh"));
}

TEST_CASE("library: the paper graph's dense map has one target per source vertex") {
  const Experiment e = Experiment::from_file(testing::source_dir() / "graphs/paper.yaml", {"pictures=false"});
  const Result r = e.run();
  REQUIRE_MESSAGE(r.ok(), r.error());
  const auto targets = r.dense_targets();
  const auto source = r.output<Mesh>("src", "mesh");
  REQUIRE(source);
  REQUIRE(targets.size() == static_cast<size_t>(source->surface.n_vertices()));
  const int n_target = r.output<Mesh>("tgt", "mesh")->surface.n_vertices();
  for (int t : targets) REQUIRE((t >= 0 && t < n_target));
  CHECK(r.dense_map() == r.output<Correspondences>("zoomout", "dense_map"));
  CHECK(r.metrics().at("dense_mean_error").get<double>() < 0.05);
}

TEST_CASE("library: own node types live in an own registry, which the experiment keeps") {
  const std::string text =
      "nodes:\n  src: {type: load, params: {path: builtin:creature}}\n"
      "  count: {type: vertex_count, in: {mesh: src.mesh}}\n";
  CHECK_THROWS_WITH(Experiment::from_text(text, "own.yaml"), doctest::Contains("unknown node type"));
  std::optional<Experiment> e;
  {
    engine::Registry mine = builtin_registry();
    mine.add(vertex_count_type());
    e = Experiment::from_text(text, "own.yaml", {}, mine);
  }  // the registry is gone; the experiment has its own copy
  CHECK_FALSE(engine::Registry::global().find("vertex_count"));
  const Result r = e->run();
  REQUIRE_MESSAGE(r.ok(), r.error());
  CHECK(r.metrics().at("vertex_count").get<int>() > 1000);
}

TEST_CASE("library: errors are the command line's: a bad graph throws its position, a bad mesh fails the run") {
  CHECK_THROWS_WITH(Experiment::from_text(kGraph, "small.yaml", {"affinity.sd1=-1"}),
                    doctest::Contains("command line: error: nodes.affinity.params.sd1"));
  const std::string bad = testing::kSmallPairGraph + "  oops: {type: nms, in: {descriptor: desc_src.descriptr}}\n";
  try {
    Experiment::from_text(bad, "bad.yaml");
    FAIL("no error");
  } catch (const engine::GraphError& e) {
    CHECK(std::string(e.what()).find("bad.yaml:") == 0);
    CHECK(e.where().line > 1);
  }
  const Result r = Experiment::from_text(kGraph, "small.yaml", {"radius=0.06"}).run();
  CHECK(r.ok());
  const std::string missing = "nodes:\n  src: {type: load, params: {path: /nonexistent/a.off}}\n";
  const Result failed = Experiment::from_text(missing, "missing.yaml").run();
  CHECK_FALSE(failed.ok());
  CHECK(failed.error().find("/nonexistent/a.off") != std::string::npos);
}
