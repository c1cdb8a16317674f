// The on-disk forms of the port types (nodes/persisted.h): every kept node type reads back, bit for bit,
// what it computed, and an entry that does not fit its inputs is refused rather than used.
#include "engine/disk_cache.h"
#include "engine/executor.h"
#include "engine/graph_loader.h"
#include "nodes/persisted.h"
#include "tests/node_runner.h"

#include <doctest/doctest.h>

#include <cstring>
#include <sstream>

namespace fs = std::filesystem;
using namespace isoring;
using namespace isoring::engine;

namespace {

// Every node type that persists, on a decimated pair small enough to run in a second.
const char* kEveryKeptNode = R"(nodes:
  src:      {type: load, params: {path: builtin:creature}}
  tgt:      {type: load, params: {path: builtin:creature-bent}}
  dec_src:  {type: decimate, in: {mesh: src.mesh}, params: {vertices: 1200}}
  dec_tgt:  {type: decimate, in: {mesh: tgt.mesh}, params: {vertices: 1200}}
  geo_src:  {type: geodesic, in: {mesh: dec_src.mesh}, params: {radius: 0.1}}
  geo_tgt:  {type: geodesic, in: {mesh: dec_tgt.mesh}, params: {radius: 0.1}}
  desc_src: {type: descriptor, in: {geodesics: geo_src.geodesics}, params: {radius: 0.08, rings: 3}}
  desc_tgt: {type: descriptor, in: {geodesics: geo_tgt.geodesics}, params: {radius: 0.08, rings: 3}}
  feat_src: {type: nms, in: {descriptor: desc_src.descriptor}, params: {max_features: 12}}
  feat_tgt: {type: nms, in: {descriptor: desc_tgt.descriptor}, params: {max_features: 12}}
  affinity: {type: affinity, in: {source: feat_src.features, target: feat_tgt.features}}
  spectral: {type: spectral, in: {affinity: affinity.affinity}}
  match:    {type: discretize, in: {scores: spectral.scores}}
  refine:   {type: refine, in: {correspondences: match.correspondences, source: geo_src.geodesics, target: geo_tgt.geodesics}}
  lap_src:  {type: laplacian, in: {mesh: dec_src.mesh}, params: {eigenpairs: 16}}
  lap_tgt:  {type: laplacian, in: {mesh: dec_tgt.mesh}, params: {eigenpairs: 16}}
  zoomout:  {type: zoomout, in: {hypotheses: refine.hypotheses, source: lap_src.basis, target: lap_tgt.basis}, params: {k_start: 4, k_end: 16}}
  error:    {type: error, in: {correspondences: zoomout.dense_map, geodesics: geo_tgt.geodesics}, params: {truth: identity}}
)";

// Equal to the bit, NaN included (an error with no ground truth is NaN).
bool same_bits(const std::vector<double>& a, const std::vector<double>& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(double)) == 0;
}

// The same matches in the same order (the meshes are checked apart).
bool same_matches(const Correspondences& a, const Correspondences& b) {
  if (a.matches.size() != b.matches.size() || a.group != b.group) return false;
  for (size_t k = 0; k < a.matches.size(); ++k)
    if (a.matches[k].source_vertex != b.matches[k].source_vertex ||
        a.matches[k].target_vertex != b.matches[k].target_vertex || a.matches[k].score != b.matches[k].score)
      return false;
  return true;
}

}  // namespace

TEST_CASE("every node type the cache keeps reads back what it computed, to the bit") {
  Graph g = load_graph_text(kEveryKeptNode, "kept.yaml", {});
  const fs::path dir = isoring::testing::fresh_dir("persisted-every");
  DiskCache cache(dir, 0, /*keep_all=*/true);
  RunOptions options;
  options.cache = &cache;
  const RunResult first = execute(g, options);
  REQUIRE(first.ok);
  const RunResult second = execute(g, options);
  REQUIRE(second.ok);
  for (size_t i = 0; i < g.nodes.size(); ++i) {
    CAPTURE(g.nodes[i].id);
    CHECK(first.nodes[i].reused.empty());
    CHECK(second.nodes[i].reused == (g.nodes[i].type->persistence ? "disk" : ""));
  }
  CHECK(second.metrics == first.metrics);

  const auto m1 = first.output<Mesh>(g, "dec_src", "mesh"), m2 = second.output<Mesh>(g, "dec_src", "mesh");
  REQUIRE(m1->surface.n_vertices() < first.output<Mesh>(g, "src", "mesh")->surface.n_vertices());
  CHECK(m1->surface.positions == m2->surface.positions);
  CHECK(m1->surface.faces == m2->surface.faces);
  CHECK(m1->surface.face_areas == m2->surface.face_areas);
  CHECK(m1->original_index == m2->original_index);
  CHECK(m2->original_surface.get() == &second.output<Mesh>(g, "src", "mesh")->surface);
  CHECK(m1->components == m2->components);
  CHECK(m1->boundary_loops == m2->boundary_loops);

  const auto d1 = first.output<Descriptor>(g, "desc_src", "descriptor"),
             d2 = second.output<Descriptor>(g, "desc_src", "descriptor");
  CHECK(d1->radii == d2->radii);
  CHECK(d1->spacing == d2->spacing);
  CHECK(d1->area == d2->area);
  CHECK(d1->scores == d2->scores);
  CHECK(d2->geodesics == second.output<Geodesics>(g, "geo_src", "geodesics"));

  const auto f1 = first.output<Features>(g, "feat_tgt", "features"),
             f2 = second.output<Features>(g, "feat_tgt", "features");
  CHECK(f1->vertices == f2->vertices);
  CHECK(f1->scores == f2->scores);

  const auto a1 = first.output<Affinity>(g, "affinity", "affinity"),
             a2 = second.output<Affinity>(g, "affinity", "affinity");
  REQUIRE(a1->candidates.size() == a2->candidates.size());
  for (size_t k = 0; k < a1->candidates.size(); ++k) {
    CHECK(a1->candidates[k].source == a2->candidates[k].source);
    CHECK(a1->candidates[k].target == a2->candidates[k].target);
    CHECK(a1->candidates[k].first_order == a2->candidates[k].first_order);
  }
  CHECK(a1->matrix.nonZeros() == a2->matrix.nonZeros());
  CHECK(Eigen::MatrixXd(a1->matrix) == Eigen::MatrixXd(a2->matrix));
  CHECK(a1->order == a2->order);
  CHECK(a1->source_distances == a2->source_distances);
  CHECK(a1->target_distances == a2->target_distances);

  const auto s1 = first.output<Scores>(g, "spectral", "scores"), s2 = second.output<Scores>(g, "spectral", "scores");
  CHECK(s1->vector == s2->vector);
  CHECK(s1->eigenvalue == s2->eigenvalue);
  CHECK(s1->iterations == s2->iterations);
  CHECK(s1->residual == s2->residual);

  for (const auto& node_port : {std::pair{"match", "correspondences"},
                                {"refine", "correspondences"},
                                {"zoomout", "correspondences"},
                                {"zoomout", "dense_map"}}) {
    // Named, not a structured binding: clang 14 cannot capture one (CAPTURE is a lambda).
    const char* node = node_port.first;
    const char* port = node_port.second;
    CAPTURE(node);
    CAPTURE(port);
    const auto c1 = first.output<Correspondences>(g, node, port), c2 = second.output<Correspondences>(g, node, port);
    CHECK(c2->source == second.output<Mesh>(g, "dec_src", "mesh"));
    CHECK(c2->target == second.output<Mesh>(g, "dec_tgt", "mesh"));
    CHECK(same_matches(*c1, *c2));
  }

  const auto e1 = first.output<Metrics>(g, "error", "metrics"), e2 = second.output<Metrics>(g, "error", "metrics");
  CHECK(e1->values == e2->values);
  CHECK(same_bits(e1->errors, e2->errors));
}

TEST_CASE("an entry that does not fit its inputs is refused, not used") {
  const auto run = isoring::testing::run_snippet(R"(
  a:      {type: load, params: {path: builtin:creature}}
  b:      {type: decimate, in: {mesh: a.mesh}, params: {vertices: 800}}
  geo_a:  {type: geodesic, in: {mesh: a.mesh}, params: {radius: 0.1}}
  geo_b:  {type: geodesic, in: {mesh: b.mesh}, params: {radius: 0.1}}
  desc_a: {type: descriptor, in: {geodesics: geo_a.geodesics}, params: {radius: 0.08, rings: 3}}
  desc_b: {type: descriptor, in: {geodesics: geo_b.geodesics}, params: {radius: 0.08, rings: 3}}
  feat_a: {type: nms, in: {descriptor: desc_a.descriptor}}
)");
  REQUIRE(run.result.ok);
  const auto desc_a = run.output<Descriptor>("desc_a", "descriptor");
  const auto desc_b = run.output<Descriptor>("desc_b", "descriptor");
  std::stringstream descriptor;
  nodes::persisted::write_descriptor(descriptor, *desc_a);
  CHECK_THROWS_WITH(nodes::persisted::read_descriptor(descriptor, run.output<Geodesics>("geo_b", "geodesics")),
                    doctest::Contains("which the inputs do not give"));

  // Features of the whole mesh name vertices the decimated one lacks.
  std::stringstream features;
  nodes::persisted::write_features(features, *run.output<Features>("feat_a", "features"));
  CHECK_THROWS_WITH(nodes::persisted::read_features(features, desc_b), doctest::Contains("names vertex"));

  // A stream cut short.
  std::stringstream whole;
  nodes::persisted::write_descriptor(whole, *desc_a);
  std::stringstream cut(whole.str().substr(0, whole.str().size() / 2));
  CHECK_THROWS_WITH(nodes::persisted::read_descriptor(cut, run.output<Geodesics>("geo_a", "geodesics")),
                    doctest::Contains("truncated"));

  // A decimated mesh reads back against its input.
  std::stringstream mesh;
  nodes::persisted::write_decimated(mesh, *run.output<Mesh>("b", "mesh"));
  const auto back = nodes::persisted::read_decimated(mesh, run.output<Mesh>("a", "mesh"));
  CHECK(back->surface.positions == run.output<Mesh>("b", "mesh")->surface.positions);
  // Passed on unchanged when it has as many vertices as its input.
  std::stringstream same;
  nodes::persisted::write_decimated(same, *run.output<Mesh>("a", "mesh"));
  CHECK(nodes::persisted::read_decimated(same, run.output<Mesh>("a", "mesh")) == run.output<Mesh>("a", "mesh"));
}
