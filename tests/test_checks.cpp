// Checking before running, through the binary: validate checks the sweep block at the axis's line and
// column, sweep --dry-run lists the points, resolve prints the graph as it would run, missing inputs
// and bad ground-truth specs are refused before any node runs, naming the var; and the small slips
// (a tab, an abbreviation, a space after '=', a list given to run) get messages that say what to do.
#include "tests/node_runner.h"
#include "tests/process.h"

#include <doctest/doctest.h>
#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <fstream>
#include <vector>

namespace {

namespace fs = std::filesystem;
using isoring::testing::isoring_run;
using isoring::testing::Ran;
using isoring::testing::read_text;
using isoring::testing::sweep_rows;

}  // namespace

TEST_CASE("validate checks the sweep block: a bad axis name or value is reported at the axis's line and column") {
  const fs::path dir = isoring::testing::fresh_dir("checks-validate");
  const std::string base = isoring::testing::kSmallPairGraph;
  const int sweep_line = static_cast<int>(std::count(base.begin(), base.end(), '\n')) + 2;  // "sweep:" is here
  struct Case {
    std::string block, expected;
  };
  const std::vector<Case> cases = {
      {"sweep:\n  radiu: [0.05, 0.06]\n",
       fmt::format(":{}:10: error: sweep.radiu: value 0.05: radiu: unknown var \"radiu\" (did you mean \"radius\"?)",
                   sweep_line + 1)},
      {"sweep:\n  affinity.sd1: [0.1, -2]\n",
       fmt::format(":{}:17: error: sweep.affinity.sd1: value -2: nodes.affinity.params.sd1:", sweep_line + 1)},
      // A var's bad value is blamed on the axis, not on the node that uses it, and not on a command line.
      {"sweep:\n  affinity.sd1: [0.1]\n  radius: [0.05, abc]\n",
       fmt::format(":{}:11: error: sweep.radius: value abc: nodes.desc_src.params.radius: expected", sweep_line + 2)},
      {"sweep:\n  spectral.solver: [power, lanczo]\n",
       fmt::format(":{}:20: error: sweep.spectral.solver: value lanczo: nodes.spectral.params.solver: expected one of "
                   "[power, lanczos], got \"lanczo\" (did you mean \"lanczos\"?)",
                   sweep_line + 1)},
  };
  for (size_t k = 0; k < cases.size(); ++k) {
    const fs::path graph = dir / fmt::format("g{}.yaml", k);
    std::ofstream(graph) << base << "\n" << cases[k].block;
    const Ran r = isoring_run({"validate", graph.string()}, dir);
    CAPTURE(r.said);
    CHECK(r.code == 1);
    CHECK(r.said.find(graph.string() + cases[k].expected) == 0);
    CHECK(r.said.find("command line") == std::string::npos);
  }
  const fs::path good = dir / "good.yaml";
  std::ofstream(good) << base << "\nsweep:\n  radius: [0.05, 0.06]\n  affinity.sd1: [0.1, 0.2, 0.3]\n";
  const Ran r = isoring_run({"validate", good.string()}, dir);
  CHECK(r.code == 0);
  CHECK(r.said == good.string() + ": ok, 12 nodes; its sweep has 6 points over 2 axes\n");
}

TEST_CASE("sweep --dry-run lists the points and runs nothing, resolve prints the graph with every override applied") {
  const fs::path dir = isoring::testing::fresh_dir("checks-dry-run");
  const fs::path graph = dir / "sweep.yaml";
  std::ofstream(graph) << isoring::testing::kSmallPairGraph
                       << "\nsweep:\n  radius: [0.05, 0.06]\n  affinity.sd1: [0.1, 0.2]\n";
  Ran r = isoring_run(
      {"sweep", graph.string(), "feat_src.max_features=12", "--dry-run", "--out", (dir / "out").string()}, dir);
  CAPTURE(r.said);
  CHECK(r.code == 0);
  CHECK_FALSE(fs::exists(dir / "out"));
  CHECK(r.said.find(graph.string() + ": 4 points\n") == 0);
  CHECK(r.said.find("     0  radius=0.05;affinity.sd1=0.1\n        isoring run " + graph.string() +
                    " feat_src.max_features=12 radius=0.05 affinity.sd1=0.1\n") != std::string::npos);
  CHECK(r.said.find("     3  radius=0.06;affinity.sd1=0.2\n") != std::string::npos);

  r = isoring_run({"resolve", graph.string(), "radius=0.07", "affinity.sd2=0.3"}, dir);
  CAPTURE(r.said);
  CHECK(r.code == 0);
  CHECK(r.said.find("radius: 0.07") != std::string::npos);
  CHECK(r.said.find("desc_src:\n    type: descriptor\n    in: {geodesics: geo_src.geodesics}\n    params: {") !=
        std::string::npos);
  CHECK(r.said.find("sd2: 0.3") != std::string::npos);
  CHECK(r.said.find("${") == std::string::npos);
  // What resolve prints runs as it is.
  std::ofstream(dir / "resolved.yaml") << r.said;
  CHECK(isoring_run({"validate", (dir / "resolved.yaml").string()}, dir).code == 0);
}

TEST_CASE("missing inputs and bad ground-truth specs are refused before any node runs, naming the var") {
  const fs::path dir = isoring::testing::fresh_dir("checks-inputs");
  const fs::path graph = dir / "pair.yaml";
  std::ofstream(graph) << isoring::testing::small_pair_graph_with_vars();
  Ran r = isoring_run(
      {"run", graph.string(), "target=" + (dir / "nosuch.off").string(), "--out", (dir / "run1").string(), "-q"}, dir);
  CAPTURE(r.said);
  CHECK(r.code == 1);
  CHECK(r.said.find(graph.string() + ":") == 0);
  CHECK(r.said.find("nodes.tgt.params.path: no such file \"" + (dir / "nosuch.off").string() +
                    "\" (var target, set to") != std::string::npos);
  CHECK_FALSE(fs::exists(dir / "run1" / "nodes.json"));  // nothing ran

  r = isoring_run({"run", graph.string(), "truth=garbage", "--out", (dir / "run2").string(), "-q"}, dir);
  CAPTURE(r.said);
  CHECK(r.code == 1);
  CHECK(r.said.find("nodes.error.params.truth: expected ground truth identity, sym:FILE, vts:A.vts,B.vts or empty, got "
                    "\"garbage\" (var truth") != std::string::npos);
  r = isoring_run({"run", graph.string(), "truth=vts:" + (dir / "a.vts").string() + "," + (dir / "b.vts").string(),
                   "-q", "--out", (dir / "run3").string()},
                  dir);
  CHECK(r.code == 1);
  CHECK(r.said.find("no such file \"" + (dir / "a.vts").string() + "\" (in the ground truth") != std::string::npos);

  // A pairs file naming a mesh that is not there: refused before the first point runs.
  fs::create_directories(dir / "meshes");
  std::ofstream(dir / "meshes" / "pairs.txt") << "cat0 cat1\n";
  r = isoring_run({"sweep", graph.string(), "pairs=" + (dir / "meshes" / "pairs.txt").string(), "--out",
                   (dir / "sweep").string(), "-q"},
                  dir);
  CAPTURE(r.said);
  CHECK(r.code == 1);
  CHECK(r.said.find("nodes.src.params.path: sweep point pairs=cat0->cat1: no such file \"" +
                    (dir / "meshes" / "cat0.off").string() + "\" (var source") != std::string::npos);
  CHECK(r.said.find("pairs='{file: FILE, dir: FOLDER}'") != std::string::npos);
  CHECK_FALSE(fs::exists(dir / "sweep" / "results.jsonl"));
}

TEST_CASE("small slips get messages that say what to do") {
  const fs::path dir = isoring::testing::fresh_dir("checks-slips");
  const fs::path graph = dir / "pair.yaml";
  std::ofstream(graph) << isoring::testing::small_pair_graph_with_vars();
  auto said = [&](std::vector<std::string> args) {
    const Ran r = isoring_run(args, dir);
    CHECK(r.code == 1);
    return r.said;
  };
  // An unknown node in an override lists the graph's nodes.
  CHECK(said({"validate", graph.string(), "nosuch.param=1"})
            .find("unknown node \"nosuch\"; the graph's nodes are [src, tgt, geo_src, geo_tgt, desc_src,") !=
        std::string::npos);
  // An abbreviated choice gets its word.
  CHECK(said({"validate", graph.string(), "desc_src.spacing=lin"}).find("(did you mean \"linear\"?)") !=
        std::string::npos);
  // A space after '=' made two arguments.
  CHECK(said({"validate", graph.string(), "affinity.sd2=", "0.1"})
            .find("a space after the '=' of \"affinity.sd2=\" made two arguments: write affinity.sd2=0.1") !=
        std::string::npos);
  // A list given to run points to sweep.
  CHECK(said({"run", graph.string(), "radius=[0.05, 0.06]", "-q"})
            .find("`isoring sweep " + graph.string() + " 'radius=[0.05, 0.06]'` runs one point per value") !=
        std::string::npos);
  // A tab in the indentation is named.
  const fs::path tabbed = dir / "tabbed.yaml";
  std::ofstream(tabbed) << "nodes:\n  src:\n\ttype: load\n";
  CHECK(said({"validate", tabbed.string()}).find("line 3 is indented with a tab, and YAML indents with spaces only") !=
        std::string::npos);
  // run on a graph with a sweep block says that it ignores the block.
  const fs::path swept = dir / "swept.yaml";
  std::ofstream(swept) << isoring::testing::small_pair_graph_with_vars() << "sweep:\n  radius: [0.05, 0.06]\n";
  const Ran r = isoring_run({"run", swept.string(), "--out", (dir / "run").string()}, dir);
  CHECK(r.code == 0);
  CHECK(r.said.find(swept.string() + " has a sweep: block, which run ignores") != std::string::npos);
  // sweep --help names the pairs mapping.
  CHECK(isoring_run({"sweep", "--help"}, dir).said.find("pairs='{file: FILE, dir: FOLDER}'") != std::string::npos);
}

TEST_CASE("describe lists the metrics a node writes, and a run of graphs/paper.yaml writes no undeclared one") {
  const fs::path dir = isoring::testing::fresh_dir("checks-metrics");
  const Ran r = isoring_run({"describe", "error"}, dir);
  CHECK(r.code == 0);
  CHECK(r.said.find("\nmetrics:\n") != std::string::npos);
  CHECK(r.said.find("  best_error             the lower of mean_error and mean_error_sym\n") != std::string::npos);

  std::ifstream in(isoring::testing::source_dir() / "graphs" / "paper.yaml");
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const auto run = isoring::testing::run_snippet(text);
  REQUIRE_MESSAGE(run.result.ok, run.result.error);
  for (size_t i = 0; i < run.graph.nodes.size(); ++i) {
    const auto& node = run.graph.nodes[i];
    const std::string prefix = node.params.has("prefix") ? node.params.string("prefix") : "";
    for (const auto& item : run.result.nodes[i].metrics.items()) {
      const std::string key = item.key();  // a named copy: clang 14 cannot capture a structured binding
      CAPTURE(node.id);
      CAPTURE(key);
      const bool declared = std::any_of(node.type->metrics.begin(), node.type->metrics.end(),
                                        [&](const auto& m) { return prefix + m.name == key; });
      CHECK(declared);
    }
  }
}
