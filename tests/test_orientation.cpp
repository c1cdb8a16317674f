// Orientation votes of point maps: +1 where a map keeps the surface's turning sense, -1 where it
// reverses it (a mirror symmetry), and the majority part of a mixed map.
#include "algorithms/matching/orientation.h"
#include "algorithms/geometry/primitives.h"
#include "algorithms/geometry/procedural.h"
#include "node_runner.h"
#include "nodes/types.h"

#include <doctest/doctest.h>
#include <nlohmann/json.hpp>
#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <stdexcept>
#include <vector>

using namespace isoring;

namespace {

// The vertex at the mirror image (x -> -x) of each vertex of a mirror-symmetric mesh.
std::vector<int> mirror_of(const Surface& s) {
  std::vector<int> out(s.positions.size(), -1);
  for (size_t i = 0; i < s.positions.size(); ++i) {
    const Vec3 m(-s.positions[i].x(), s.positions[i].y(), s.positions[i].z());
    double best = INFINITY;
    for (size_t j = 0; j < s.positions.size(); ++j) {
      const double d = (s.positions[j] - m).norm();
      if (d < best) {
        best = d;
        out[i] = static_cast<int>(j);
      }
    }
  }
  return out;
}

// The zoomout node's metrics of a run through the engine.
const nlohmann::json& zoomout_metrics(const testing::SnippetRun& run) { return run.metrics_of("zoomout"); }

std::vector<int> all_vertices(const Surface& s) {
  std::vector<int> v(s.positions.size());
  for (size_t i = 0; i < v.size(); ++i) v[i] = static_cast<int>(i);
  return v;
}

}  // namespace

TEST_CASE("orientation::vertex_normals: a sphere's are radial and all on one side") {
  const Surface s = primitives::icosphere(2.0, 2);
  const auto n = orientation::vertex_normals(s);
  double lowest = 1, highest = -1;
  for (size_t i = 0; i < n.size(); ++i) {
    CHECK(n[i].norm() == doctest::Approx(1.0).epsilon(1e-12));
    const double c = n[i].dot(s.positions[i].normalized());
    lowest = std::min(lowest, c);
    highest = std::max(highest, c);
  }
  // One side for all: a consistently oriented mesh.
  CHECK((lowest > 0.99 || highest < -0.99));
}

TEST_CASE("orientation::votes: +1 for the identity, also onto a moved copy, -1 for a mirror symmetry") {
  const Surface s = primitives::icosphere(1.0, 2);
  const std::vector<int> all = all_vertices(s);
  // Sources: every third vertex, so that neighbours are a few edges apart.
  std::vector<int> src;
  for (int v : all)
    if (v % 3 == 0) src.push_back(v);
  const auto identity = orientation::votes(s, s, src, src);
  std::vector<Vec3> moved = s.positions;
  const Eigen::Matrix3d r = Eigen::AngleAxisd(0.7, Vec3(1, 2, 3).normalized()).toRotationMatrix();
  for (auto& p : moved) p = 3.0 * (r * p) + Vec3(5, -1, 2);
  const Surface t = Surface::build(moved, s.faces);
  const auto rigid = orientation::votes(s, t, src, src);
  const std::vector<int> mirror = mirror_of(s);
  std::vector<int> mirrored;
  for (int v : src) mirrored.push_back(mirror[v]);
  const auto flipped = orientation::votes(s, s, src, mirrored);
  for (size_t i = 0; i < src.size(); ++i) {
    CHECK(identity[i] == 1.0);
    CHECK(rigid[i] == 1.0);
    CHECK(flipped[i] == -1.0);
  }
  CHECK(orientation::agreeing(flipped).size() == src.size());  // all on one side: nothing to drop
}

TEST_CASE("orientation::Voter: one voter scores many maps of its vertices as votes() does each") {
  const Surface s = primitives::icosphere(1.0, 2);
  std::vector<int> src;
  for (int v = 0; v < s.n_vertices(); v += 3) src.push_back(v);
  const std::vector<int> mirror = mirror_of(s);
  std::vector<int> mirrored, mixed;
  for (int v : src) {
    mirrored.push_back(mirror[v]);
    mixed.push_back(s.positions[v].x() > 0 ? v : mirror[v]);
  }
  const orientation::Voter voter(s, s, src);
  for (const auto& map : {src, mirrored, mixed, src}) {  // the identity twice: a vote leaves nothing behind
    CHECK(voter.votes(map) == orientation::votes(s, s, src, map));
    CHECK(voter.mean_vote(map) == orientation::mean_vote(s, s, src, map));
  }
  CHECK(voter.mean_vote(src) == 1.0);
  CHECK(voter.mean_vote(mirrored) == -1.0);
  CHECK(std::abs(voter.mean_vote(mixed)) < 0.5);
  CHECK_THROWS_AS(voter.votes({0, 1}), std::invalid_argument);
  CHECK_THROWS_AS(orientation::Voter(s, s, {0, 999}), std::invalid_argument);
}

TEST_CASE("orientation::agreeing keeps the larger, consistently oriented part of a mixed map") {
  const Surface s = primitives::icosphere(1.0, 3);
  const std::vector<int> mirror = mirror_of(s);
  // Direct where x > -0.3 (the larger part), mirrored elsewhere.
  std::vector<int> src, tgt;
  std::vector<char> direct;
  for (int v = 0; v < s.n_vertices(); v += 5) {
    src.push_back(v);
    const bool d = s.positions[v].x() > -0.3;
    tgt.push_back(d ? v : mirror[v]);
    direct.push_back(d);
  }
  const auto votes = orientation::votes(s, s, src, tgt);
  const auto keep = orientation::agreeing(votes);
  int kept_direct = 0, n_direct = 0;
  for (char d : direct) n_direct += d;
  for (int i : keep) kept_direct += direct[static_cast<size_t>(i)];
  MESSAGE(keep.size() << " kept of " << src.size() << ", " << kept_direct << " of the " << n_direct << " direct ones");
  CHECK(kept_direct >= 0.9 * n_direct);                   // the direct part stays
  CHECK(keep.size() - kept_direct <= 0.1 * keep.size());  // little of the mirrored part does
}

TEST_CASE("orientation::votes refuses mismatched or out-of-range input") {
  const Surface s = primitives::icosphere(1.0, 1);
  CHECK_THROWS_AS(orientation::votes(s, s, {0, 1}, {0}), std::invalid_argument);
  CHECK_THROWS_AS(orientation::votes(s, s, {0, 1}, {0, 999}), std::invalid_argument);
  CHECK_THROWS_AS(orientation::votes(s, s, {-1}, {0}), std::invalid_argument);
  orientation::Options o;
  o.neighbours = 1;
  CHECK_THROWS_AS(orientation::votes(s, s, {0, 1, 2}, {0, 1, 2}, o), std::invalid_argument);
  CHECK(orientation::votes(s, s, {}, {}).empty());
  CHECK(orientation::agreeing({}).empty());
}

TEST_CASE("zoomout node: orientation agreeing starts from the majority part and still recovers the procedural pair") {
  // A dense but poor start (the votes compare small triangles): the 15 features' matches placed by
  // trilateration, about half of them far from their true image.
  const std::string graph =
      testing::kSmallPairGraph + testing::kRefineAndBases +
      "  zoomout:  {type: zoomout, in: {hypotheses: refine.hypotheses, source: lap_src.basis, "
      "target: lap_tgt.basis}, params: {k_end: 30, step: 2, orientation: agreeing, regions: 0, "
      "descriptor_start: false, flipped_starts: false, direction: either}}\n"
      "  zo_error: {type: error, in: {correspondences: zoomout.correspondences, geodesics: geo_tgt.geodesics}, "
      "params: {truth: identity}}\n";
  // Centres 0.025 apart: with the small graph's own 0.03 the trilaterated map is closer (0.17) and votes
  // 94% one way, a start whose agreeing part ends in a wrong basin (0.19); the map as given, which
  // `both` adds, then recovers it (0.008).
  const std::vector<std::string> poor = {"geo_src.spacing=0.025", "geo_tgt.spacing=0.025"};
  auto run = testing::run_snippet(graph, poor);
  REQUIRE_MESSAGE(run.result.ok, run.result.error);
  const auto& metrics = zoomout_metrics(run);
  REQUIRE(metrics.contains("orientation_agreeing"));
  const double agreeing = metrics["orientation_agreeing"].get<double>();
  const double error = run.output<Metrics>("zo_error", "metrics")->values["best_error"].get<double>();
  MESSAGE("agreeing " << agreeing << ", best_error after zoomout " << error);
  CHECK(agreeing > 0.2);
  CHECK(agreeing < 1.0);  // the poor start has a minority that votes against
  CHECK(error < 0.03);
  // Only the agreeing part ran (3 starts); with `both` the map as given runs too; with `any` no votes.
  CHECK(metrics["zoomout_runs"].get<int>() == 3);
  CHECK(metrics["zoomout_oriented"].get<int>() == 1);
  CHECK(metrics["zoomout_hypothesis"].get<int>() == 0);
  std::vector<std::string> with_both = poor, with_any = poor;
  with_both.push_back("zoomout.orientation=both");
  with_any.push_back("zoomout.orientation=any");
  auto both = testing::run_snippet(graph, with_both);
  REQUIRE_MESSAGE(both.result.ok, both.result.error);
  CHECK(zoomout_metrics(both)["zoomout_runs"].get<int>() == 6);
  auto any = testing::run_snippet(graph, with_any);
  REQUIRE_MESSAGE(any.result.ok, any.result.error);
  const auto& a = zoomout_metrics(any);
  CHECK(a["zoomout_runs"].get<int>() == 3);
  CHECK_FALSE(a.contains("orientation_agreeing"));
}

TEST_CASE("zoomout node: a mesh with half its faces turned over is re-oriented and gives the clean mesh's map") {
  // The creature with the faces of its x > 0 half turned over: the load node makes them agree again.
  const Surface c = procedural::builtin("creature");
  const auto dir = testing::fresh_dir("orientation-inconsistent");
  const auto file = dir / "creature-half-flipped.off";
  {
    std::ofstream out(file);
    out.precision(17);
    out << "OFF\n" << c.n_vertices() << " " << c.n_faces() << " 0\n";
    for (const Vec3& p : c.positions) out << p.x() << " " << p.y() << " " << p.z() << "\n";
    for (const Face& f : c.faces) {
      const bool flip = (c.positions[f[0]] + c.positions[f[1]] + c.positions[f[2]]).x() > 0;
      out << "3 " << f[0] << " " << (flip ? f[2] : f[1]) << " " << (flip ? f[1] : f[2]) << "\n";
    }
  }
  const std::string graph = testing::kSmallPairGraph +
                            "  lap_src:  {type: laplacian, in: {mesh: src.mesh}, params: {eigenpairs: 30}}\n"
                            "  lap_tgt:  {type: laplacian, in: {mesh: tgt.mesh}, params: {eigenpairs: 30}}\n"
                            "  zoomout:  {type: zoomout, in: {hypotheses: match.hypotheses, source: lap_src.basis, "
                            "target: lap_tgt.basis}, params: {k_end: 30, step: 2, orientation: both}}\n";
  auto flipped = testing::run_snippet(graph, {"src.path=" + file.string()});
  REQUIRE_MESSAGE(flipped.result.ok, flipped.result.error);
  auto clean = testing::run_snippet(graph);
  REQUIRE_MESSAGE(clean.result.ok, clean.result.error);
  CHECK(flipped.output<Mesh>("src", "mesh")->inconsistent_edges == 0);
  CHECK(flipped.output<Mesh>("src", "mesh")->surface.faces == c.faces);
  CHECK(zoomout_metrics(flipped)["orientation_trusted"].get<int>() == 1);
  const auto a = flipped.output<Correspondences>("zoomout", "dense_map");
  const auto b = clean.output<Correspondences>("zoomout", "dense_map");
  REQUIRE(a->matches.size() == b->matches.size());
  bool same = true;
  for (size_t v = 0; v < a->matches.size(); ++v) same &= a->matches[v].target_vertex == b->matches[v].target_vertex;
  CHECK_MESSAGE(same, "the re-oriented mesh's dense map is the clean mesh's");
}
