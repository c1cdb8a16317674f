// Sweeps: planning (axes, ranges, pairs files, errors), the shared computations and their keys, the
// on-disk cache, failures, stops and resuming.
#include "engine/disk_cache.h"
#include "engine/executor.h"
#include "engine/graph_loader.h"
#include "engine/node_key.h"
#include "engine/sweep.h"
#include "nodes/types.h"
#include "tests/node_runner.h"

#include <doctest/doctest.h>

#include <fstream>
#include <map>
#include <sstream>

namespace {

namespace fs = std::filesystem;
using namespace isoring::engine;

// A light matching graph on the procedural pair: 2 radii x 3 sd1 = 6 points.
const char* kSweepGraph = R"(graph: small_sweep
vars:
  source: builtin:creature
  target: builtin:creature-bent
  radius: 0.05
  reach: 0.08
nodes:
  src:      {type: load, params: {path: "${source}"}}
  tgt:      {type: load, params: {path: "${target}"}}
  geo_src:  {type: geodesic, in: {mesh: src.mesh}, params: {radius: "${reach}", centres: sample, spacing: 0.03}}
  geo_tgt:  {type: geodesic, in: {mesh: tgt.mesh}, params: {radius: "${reach}", centres: sample, spacing: 0.03}}
  desc_src: {type: descriptor, in: {geodesics: geo_src.geodesics}, params: {radius: "${radius}", rings: 3}}
  desc_tgt: {type: descriptor, in: {geodesics: geo_tgt.geodesics}, params: {radius: "${radius}", rings: 3}}
  feat_src: {type: nms, in: {descriptor: desc_src.descriptor}, params: {max_features: 20}}
  feat_tgt: {type: nms, in: {descriptor: desc_tgt.descriptor}, params: {max_features: 20}}
  affinity: {type: affinity, in: {source: feat_src.features, target: feat_tgt.features}, params: {order: double, sd2: 0.1}}
  spectral: {type: spectral, in: {affinity: affinity.affinity}}
  match:    {type: discretize, in: {scores: spectral.scores}}
  error:    {type: error, in: {correspondences: match.correspondences, geodesics: geo_tgt.geodesics}, params: {truth: identity}}
sweep:
  radius: [0.05, 0.07]
  affinity.sd1: [0.05, 0.1, 0.2]
)";

SweepSummary sweep(const SweepPlan& plan, const fs::path& dir, SweepOptions options = {}) {
  options.out_dir = dir;
  return run_sweep(plan, options);
}

std::map<std::string, nlohmann::json> rows_by_id(const fs::path& dir) {
  std::map<std::string, nlohmann::json> rows;
  std::ifstream in(dir / "results.jsonl");
  std::string line;
  while (std::getline(in, line)) {
    auto j = nlohmann::json::parse(line);
    rows[j["id"].get<std::string>()] = j;
  }
  return rows;
}

std::string plan_error(const std::string& text, const std::vector<std::string>& args = {}) {
  try {
    plan_sweep_text(text, "sweep.yaml", args);
  } catch (const GraphError& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST_CASE("sweep plan: the cartesian product, last axis fastest, with ids and overrides") {
  SweepPlan plan = plan_sweep_text(kSweepGraph, "sweep.yaml", {});
  REQUIRE(plan.points.size() == 6);
  CHECK(plan.points[0].id == "radius=0.05;affinity.sd1=0.05");
  CHECK(plan.points[1].id == "radius=0.05;affinity.sd1=0.1");
  CHECK(plan.points[5].id == "radius=0.07;affinity.sd1=0.2");
  const auto& g = plan.points[5].graph;
  CHECK(g.nodes[g.index_of("affinity")].params.real("sd1") == doctest::Approx(0.2));
  CHECK(g.nodes[g.index_of("desc_src")].params.real("radius") == doctest::Approx(0.07));
}

TEST_CASE("sweep plan: ranges expand as numpy's linspace and logspace") {
  CHECK(expand_values("[a, b]", "x") == std::vector<std::string>{"a", "b"});
  CHECK(expand_values("{linspace: [0.1, 0.9, 9]}", "x") ==
        std::vector<std::string>{"0.1", "0.2", "0.3", "0.4", "0.5", "0.6", "0.7", "0.8", "0.9"});
  CHECK(expand_values("{linspace: [1, 9, 9]}", "x").back() == "9");
  CHECK(expand_values("{logspace: [-2, 0, 3]}", "x") == std::vector<std::string>{"0.01", "0.1", "1"});
  CHECK(expand_values("{linspace: [3, 5, 1]}", "x") == std::vector<std::string>{"3"});
  auto refused = [](const std::string& v) {
    try {
      expand_values(v, "x");
    } catch (const GraphError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  CHECK(refused("{linspace: [0, 1]}").find("expected [first, last, count]") != std::string::npos);
  CHECK(refused("{linspace: [0, 1, 2.5]}").find("whole number") != std::string::npos);
  CHECK(refused("{linspace: [0, x, 3]}").find("expected a number") != std::string::npos);
  CHECK(refused("{arange: [0, 1, 3]}").find("unknown range \"arange\"") != std::string::npos);
  CHECK(refused("[]").find("at least one value") != std::string::npos);
}

TEST_CASE("sweep plan: the command line adds, replaces and pins axes") {
  SweepPlan plan = plan_sweep_text(kSweepGraph, "sweep.yaml", {"radius=0.06", "affinity.sd2=[0.1, 0.2]"});
  REQUIRE(plan.axes.size() == 2);
  CHECK(plan.axes[0].name == "affinity.sd1");
  CHECK(plan.axes[1].name == "affinity.sd2");
  CHECK(plan.points.size() == 6);
  CHECK(plan.points[0].graph.vars.at("radius") == "0.06");
  // nodes.X.params.P names the same axis as X.P.
  SweepPlan replaced =
      plan_sweep_text(kSweepGraph, "sweep.yaml", {"nodes.affinity.params.sd1={linspace: [0.1, 0.3, 5]}"});
  CHECK(replaced.points.size() == 10);
  // One axis may set several keys together, such as both halves of the graph.
  SweepPlan both = plan_sweep_text(kSweepGraph, "sweep.yaml", {"desc_src.rings,desc_tgt.rings=[1, 5]"});
  REQUIRE(both.points.size() == 12);
  const auto& g = both.points[1].graph;
  CHECK(g.nodes[g.index_of("desc_src")].params.integer("rings") == 5);
  CHECK(g.nodes[g.index_of("desc_tgt")].params.integer("rings") == 5);
  CHECK(both.points[1].id == "radius=0.05;affinity.sd1=0.05;desc_src.rings,desc_tgt.rings=5");
  SweepPlan pinned = plan_sweep_text(kSweepGraph, "sweep.yaml", {"desc_src.rings,desc_tgt.rings=4"});
  const auto& p = pinned.points[0].graph;
  CHECK(p.nodes[p.index_of("desc_src")].params.integer("rings") == 4);
  CHECK(p.nodes[p.index_of("desc_tgt")].params.integer("rings") == 4);
}

TEST_CASE("sweep plan: a bad axis is refused where it is written") {
  std::string text = kSweepGraph;
  text.replace(text.find("  radius: [0.05, 0.07]"), 22, "  radiu: [0.05, 0.07]");
  std::string e = plan_error(text);
  CHECK(e.find("sweep.yaml:21:") == 0);
  CHECK(e.find("unknown var \"radiu\"") != std::string::npos);
  CHECK(e.find("did you mean \"radius\"") != std::string::npos);

  std::string bad_value = kSweepGraph;
  bad_value.replace(bad_value.find("[0.05, 0.1, 0.2]"), 16, "[0.05, -1]");
  e = plan_error(bad_value);
  CHECK(e.find("sweep.yaml:22:") == 0);
  CHECK(e.find("value -1") != std::string::npos);

  CHECK(plan_error(kSweepGraph, {"affinity.sd1=[0.1"}).find("invalid YAML value") != std::string::npos);
  CHECK(plan_error(kSweepGraph, {"nothing"}).find("NAME=VALUE") != std::string::npos);
  std::string not_map = std::string(kSweepGraph).substr(0, std::string(kSweepGraph).find("sweep:")) + "sweep: [1, 2]\n";
  CHECK(plan_error(not_map).find("expected a mapping of axis: values") != std::string::npos);
}

TEST_CASE("sweep plan: a pairs file sets the four vars per line, with the TOSCA layout by default") {
  fs::path dir = isoring::testing::fresh_dir("sweep-pairs");
  fs::create_directories(dir);
  { std::ofstream(dir / "pairs.txt") << "cat0\tcat1\n# a comment\n\ncat0 cat2\n"; }
  std::string graph = std::string(kSweepGraph).substr(0, std::string(kSweepGraph).find("sweep:"));
  graph.replace(graph.find("  reach: 0.08\n"), 14, "  reach: 0.08\n  truth: identity\n  truth_sym: \"\"\n");
  SweepPlan plan = plan_sweep_text(graph, "sweep.yaml", {"pairs=" + (dir / "pairs.txt").string()});
  REQUIRE(plan.points.size() == 2);
  CHECK(plan.points[1].id == "pairs=cat0->cat2");
  const auto& vars = plan.points[1].graph.vars;
  CHECK(vars.at("source") == (dir / "cat0.off").string());
  CHECK(vars.at("target") == (dir / "cat2.off").string());
  CHECK(vars.at("truth") == "vts:" + (dir / "corres/cat0.vts").string() + "," + (dir / "corres/cat2.vts").string());
  CHECK(vars.at("truth_sym").find("cat2.sym.vts") != std::string::npos);

  SweepPlan templated = plan_sweep_text(
      graph + "sweep:\n  pairs: {file: " + (dir / "pairs.txt").string() + ", source: \"{dir}/{a}.ply\"}\n",
      "sweep.yaml", {});
  CHECK(templated.points[0].graph.vars.at("source") == (dir / "cat0.ply").string());

  { std::ofstream(dir / "bad.txt") << "cat0 cat1 cat2\n"; }
  std::string e = plan_error(graph, {"pairs=" + (dir / "bad.txt").string()});
  CHECK(e.find("bad.txt:1:1: error") != std::string::npos);
  CHECK(e.find("two mesh names") != std::string::npos);
  CHECK(plan_error(graph, {"pairs=" + (dir / "none.txt").string()}).find("cannot read the pairs file") !=
        std::string::npos);
}

TEST_CASE("node keys change exactly where a param that matters changes") {
  std::string base = std::string(kSweepGraph).substr(0, std::string(kSweepGraph).find("sweep:"));
  auto keys = [&](const std::vector<std::string>& overrides) {
    Graph g = load_graph_text(base, "g.yaml", overrides);
    std::map<std::string, std::string> by_id;
    auto k = node_keys(g);
    for (size_t i = 0; i < g.nodes.size(); ++i) by_id[g.nodes[i].id] = k[i];
    return by_id;
  };
  auto a = keys({}), same = keys({}), radius = keys({"radius=0.06"}), sd1 = keys({"affinity.sd1=0.3"});
  CHECK(a == same);
  for (const char* id : {"src", "tgt", "geo_src", "geo_tgt"}) CHECK(radius[id] == a[id]);
  for (const char* id : {"desc_src", "desc_tgt", "feat_src", "feat_tgt", "affinity", "spectral", "match", "error"})
    CHECK(radius[id] != a[id]);
  for (const char* id : {"src", "geo_tgt", "desc_src", "feat_tgt"}) CHECK(sd1[id] == a[id]);
  for (const char* id : {"affinity", "spectral", "match", "error"}) CHECK(sd1[id] != a[id]);
  // Only the target side depends on the target mesh.
  auto target = keys({"target=builtin:creature-fine"});
  CHECK(target["geo_src"] == a["geo_src"]);
  CHECK(target["geo_tgt"] != a["geo_tgt"]);

  Graph g1 = load_graph_text(base, "g.yaml", {}), g2 = load_graph_text(base, "g.yaml", {"affinity.sd1=0.3"});
  const int i = g1.index_of("affinity");
  CHECK(key_difference(g2.nodes[i], g1.nodes[i], {}, {}) == "sd1 0.1 -> 0.3");
}

TEST_CASE("a sweep computes each distinct node once and matches a run without the cache") {
  SweepPlan plan = plan_sweep_text(kSweepGraph, "sweep.yaml", {});
  const fs::path cached_dir = isoring::testing::fresh_dir("sweep-cached"),
                 uncached_dir = isoring::testing::fresh_dir("sweep-uncached");
  SweepSummary cached = sweep(plan, cached_dir);
  CHECK(cached.ok == 6);
  // load 2 + geodesic 2 (the reach is fixed) + descriptor 4 + nms 4 + 6 each of affinity, spectral, match, error.
  CHECK(cached.computed == 2 + 2 + 4 + 4 + 4 * 6);
  SweepOptions off;
  off.cache = false;
  SweepSummary uncached = sweep(plan, uncached_dir, off);
  CHECK(uncached.computed == 6 * 12);
  auto a = rows_by_id(cached_dir), b = rows_by_id(uncached_dir);
  REQUIRE(a.size() == 6);
  REQUIRE(b.size() == 6);
  for (const auto& [id, row] : a) {
    CHECK(row["status"] == "ok");
    CHECK(row["metrics"] == b.at(id)["metrics"]);
  }
  // The table: one row per point, the swept values first.
  std::ifstream csv(cached_dir / "results.csv");
  std::string header;
  std::getline(csv, header);
  CHECK(header.rfind("point,radius,affinity.sd1,status,n_matches,best_error,mean_error", 0) == 0);
  int lines = 0;
  for (std::string l; std::getline(csv, l);) ++lines;
  CHECK(lines == 6);
}

TEST_CASE("a failing point is recorded and the others go on, --fail-fast stops") {
  // A radius beyond the geodesics' reach fails in the descriptor node at run time.
  SweepPlan plan = plan_sweep_text(kSweepGraph, "sweep.yaml", {"radius=[0.05, 0.2]", "affinity.sd1=[0.1, 0.2]"});
  fs::path dir = isoring::testing::fresh_dir("sweep-failing");
  SweepSummary s = sweep(plan, dir);
  CHECK(s.ok == 2);
  CHECK(s.failed == 2);
  CHECK(s.unfinished == 0);
  auto rows = rows_by_id(dir);
  CHECK(rows.at("radius=0.05;affinity.sd1=0.2")["status"] == "ok");
  const auto& bad = rows.at("radius=0.2;affinity.sd1=0.1");
  CHECK(bad["status"] == "failed");
  CHECK(bad["error"].get<std::string>().find("node 'desc_") == 0);
  CHECK(bad["error"].get<std::string>().find("give the geodesic node a radius at least as large") != std::string::npos);

  SweepOptions fast;
  fast.fail_fast = true;
  fast.threads = 1;
  SweepSummary f = sweep(plan, isoring::testing::fresh_dir("sweep-fail-fast"), fast);
  CHECK(f.failed >= 1);
  CHECK(f.ok + f.failed + f.unfinished == 4);
}

TEST_CASE("a stopped sweep keeps its rows and resumes where it stopped") {
  SweepPlan plan = plan_sweep_text(kSweepGraph, "sweep.yaml", {});
  fs::path full = isoring::testing::fresh_dir("sweep-full");
  REQUIRE(sweep(plan, full).ok == 6);

  // Killed while writing: two whole rows and a torn third.
  fs::path killed = isoring::testing::fresh_dir("sweep-killed");
  fs::create_directories(killed);
  {
    std::ifstream in(full / "results.jsonl");
    std::ofstream out(killed / "results.jsonl");
    std::string line;
    for (int i = 0; i < 2 && std::getline(in, line); ++i) out << line << "\n";
    std::getline(in, line);
    out << line.substr(0, line.size() / 2);
  }
  // Without --resume the folder is refused rather than mixed.
  CHECK_THROWS_WITH_AS(sweep(plan, killed), doctest::Contains("--resume"), std::runtime_error);
  SweepOptions resume;
  resume.resume = true;
  SweepSummary r = sweep(plan, killed, resume);
  CHECK(r.resumed == 2);
  CHECK(r.ok == 4);
  auto a = rows_by_id(full), b = rows_by_id(killed);
  REQUIRE(b.size() == 6);
  for (const auto& [id, row] : a) CHECK(row["metrics"] == b.at(id)["metrics"]);

  // A stop request before anything ran: no row is written, and a resume does all of it.
  fs::path stopped = isoring::testing::fresh_dir("sweep-stopped");
  std::atomic<bool> stop{true};
  SweepOptions stopping;
  stopping.stop = &stop;
  SweepSummary st = sweep(plan, stopped, stopping);
  CHECK(st.unfinished == 6);
  CHECK(rows_by_id(stopped).empty());
  SweepSummary again = sweep(plan, stopped, resume);
  CHECK(again.ok == 6);
  // Resuming with other axes would mix two sweeps in one folder.
  SweepPlan other = plan_sweep_text(kSweepGraph, "sweep.yaml", {"radius=[0.05, 0.06]"});
  CHECK_THROWS_WITH_AS(sweep(other, stopped, resume), doctest::Contains("holds another sweep"), std::runtime_error);
  // A sweep.json cut short or edited into no object is named, not a JSON library's type error.
  for (const char* broken : {"", "[1, 2]", "\"text\"", "{\"file\": "}) {
    CAPTURE(broken);
    std::ofstream(stopped / "sweep.json") << broken;
    CHECK_THROWS_WITH_AS(sweep(plan, stopped, resume), doctest::Contains("sweep.json is not a sweep's record"),
                         std::runtime_error);
  }
}

TEST_CASE("the disk cache keeps geodesics between runs and shrugs off a corrupt entry") {
  std::string base = std::string(kSweepGraph).substr(0, std::string(kSweepGraph).find("sweep:"));
  Graph g = load_graph_text(base, "g.yaml", {});
  fs::path dir = isoring::testing::fresh_dir("sweep-disk-cache");
  DiskCache cache(dir);
  RunOptions options;
  options.cache = &cache;
  RunResult first = execute(g, options);
  REQUIRE(first.ok);
  const int geo = g.index_of("geo_src");
  CHECK(first.nodes[geo].reused.empty());
  RunResult second = execute(g, options);
  REQUIRE(second.ok);
  CHECK(second.nodes[geo].reused == "disk");
  CHECK(second.nodes[g.index_of("affinity")].reused.empty());  // only nodes that persist are kept
  CHECK(second.metrics == first.metrics);

  for (const auto& f : fs::directory_iterator(dir)) {
    std::fstream out(f.path(), std::ios::in | std::ios::out | std::ios::binary);
    out.seekp(-16, std::ios::end);
    out << "garbage!garbage!";
    std::ofstream(f.path(), std::ios::app) << "trailing";
    fs::resize_file(f.path(), fs::file_size(f.path()) / 2);
  }
  RunResult third = execute(g, options);
  REQUIRE(third.ok);
  CHECK(third.nodes[geo].reused.empty());
  CHECK(third.metrics == first.metrics);
}

TEST_CASE("the disk cache keeps Laplace-Beltrami bases too, read back exactly") {
  const std::string graph = R"(nodes:
  src: {type: load, params: {path: builtin:creature}}
  lap: {type: laplacian, in: {mesh: src.mesh}, params: {eigenpairs: 12}}
)";
  Graph g = load_graph_text(graph, "g.yaml", {});
  fs::path dir = isoring::testing::fresh_dir("sweep-disk-cache-basis");
  DiskCache cache(dir);
  RunOptions options;
  options.cache = &cache;
  RunResult first = execute(g, options);
  REQUIRE(first.ok);
  RunResult second = execute(g, options);
  REQUIRE(second.ok);
  const int lap = g.index_of("lap");
  CHECK(first.nodes[lap].reused.empty());
  CHECK(second.nodes[lap].reused == "disk");
  const auto a = first.output<isoring::LaplaceBasis>(g, "lap", "basis"),
             b = second.output<isoring::LaplaceBasis>(g, "lap", "basis");
  REQUIRE(a);
  REQUIRE(b);
  CHECK(a->eigenvalues == b->eigenvalues);
  CHECK(a->vectors == b->vectors);
  CHECK(second.metrics == first.metrics);
  // Another eigenpair count is another key: computed, not read.
  Graph other = load_graph_text(graph, "g.yaml", {"lap.eigenpairs=10"});
  CHECK(execute(other, options).nodes[lap].reused.empty());
}
