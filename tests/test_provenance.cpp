// Reproducing and comparing, through the binary: provenance.json in run and sweep folders (build,
// command line, threads, node type versions, inputs with SHA-256 as sha256sum gives them), compare on
// two runs and two sweeps, and the sweep's table per setting over the pairs (settings.csv), crossed
// axes and chosen metric in report.html.
#include "tests/node_runner.h"
#include "tests/process.h"

#include <doctest/doctest.h>
#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <fstream>
#include <map>
#include <regex>
#include <sstream>
#include <vector>

namespace {

namespace fs = std::filesystem;
using isoring::testing::isoring_run;
using isoring::testing::Ran;
using isoring::testing::read_text;
using isoring::testing::sweep_rows;

void check_build(const nlohmann::json& p) {
  CHECK(p["isoring_version"] == ISORING_VERSION);
  const std::string commit = p["git_commit"].get<std::string>();
  CHECK((commit == "unknown" || std::regex_match(commit, std::regex("[0-9a-f]{40}(-dirty)?"))));
}

}  // namespace

TEST_CASE("run and sweep folders record provenance: build, command line, threads, node versions, input hashes") {
  const fs::path dir = isoring::testing::fresh_dir("provenance");
  const fs::path graph = dir / "pair.yaml", vts = dir / "a.vts", run = dir / "run";
  std::ofstream(graph) << isoring::testing::small_pair_graph_with_vars();
  std::ofstream(vts) << "1\n2\n3\n";
  // A relative path as typed; the record makes it absolute.
  const fs::path cwd = fs::current_path();
  fs::current_path(dir);
  const Ran r = isoring_run(
      {"run", graph.string(), "truth_sym=vts:a.vts,a.vts", "--threads", "1", "--out", run.string(), "-q"}, dir);
  fs::current_path(cwd);
  CAPTURE(r.said);
  REQUIRE(r.code == 0);
  const auto p = nlohmann::json::parse(read_text(run / "provenance.json"));
  check_build(p);
  CHECK(p["command_line"].get<std::string>().find("truth_sym=vts:a.vts,a.vts --threads 1 --out") != std::string::npos);
  CHECK(p["working_directory"] == dir.string());
  CHECK(p["threads"]["requested"] == 1);
  CHECK(p["threads"]["used"] == 1);
  CHECK(p["node_types"]["load"].is_number_integer());
  CHECK(p["node_types"]["error"].is_number_integer());
  CHECK(p["graph_file"]["absolute"] == graph.string());
  REQUIRE(p["inputs"].size() == 1);
  const auto& input = p["inputs"][0];
  CHECK(input["path"] == "a.vts");
  CHECK(input["absolute"] == vts.string());
  CHECK(input["used_by"] == "error.truth_sym");
  const fs::path sha256sum = isoring::testing::find_program("sha256sum");
  if (sha256sum.empty()) {
    MESSAGE("sha256sum is not on PATH: the digest is not compared with it");
  } else {
    const Ran sum = isoring::testing::run_command({sha256sum.string(), vts.string(), graph.string()}, dir);
    CHECK(sum.said.find(input["sha256"].get<std::string>() + "  " + vts.string()) != std::string::npos);
    CHECK(sum.said.find(p["graph_file"]["sha256"].get<std::string>() + "  " + graph.string()) != std::string::npos);
  }

  const fs::path sweep = dir / "sweep";
  REQUIRE(isoring_run({"sweep", graph.string(), "radius=[0.05, 0.06]", "--out", sweep.string(), "-q"}, dir).code == 0);
  const auto s = nlohmann::json::parse(read_text(sweep / "provenance.json"));
  check_build(s);
  CHECK(s["threads"]["requested"] == 0);
  CHECK(s["threads"]["used"].get<int>() >= 1);
  CHECK(s["command_line"].get<std::string>().find("radius=[0.05, 0.06]") != std::string::npos);
}

TEST_CASE("compare prints two runs' metrics side by side with the differences, and two sweeps point by point") {
  const fs::path dir = isoring::testing::fresh_dir("compare");
  const fs::path graph = dir / "pair.yaml", a = dir / "a", b = dir / "b";
  std::ofstream(graph) << isoring::testing::kSmallPairGraph;
  REQUIRE(isoring_run({"run", graph.string(), "affinity.sd1=0.1", "--out", a.string(), "-q"}, dir).code == 0);
  REQUIRE(
      isoring_run({"run", graph.string(), "affinity.sd1=0.4", "radius=0.06", "--out", b.string(), "-q"}, dir).code ==
      0);
  const Ran r = isoring_run({"compare", a.string(), b.string()}, dir);
  CAPTURE(r.said);
  REQUIRE(r.code == 0);
  const auto ma = nlohmann::json::parse(read_text(a / "metrics.json")),
             mb = nlohmann::json::parse(read_text(b / "metrics.json"));
  const double ea = ma["best_error"].get<double>(), eb = mb["best_error"].get<double>();
  const std::regex row("  best_error +" + fmt::format("{:.6g}", ea) + " +" + fmt::format("{:.6g}", eb) + " +" +
                       std::regex_replace(fmt::format("{:+.6g}", eb - ea), std::regex(R"([+.])"), R"(\$&)") + "\n");
  CHECK(std::regex_search(r.said, row));
  CHECK(r.said.find("  metric") != std::string::npos);
  CHECK(r.said.find("A: " + a.string() + "\nB: " + b.string() + "\n") == 0);
  // The benchmark's metrics come first.
  CHECK(r.said.find("n_matches") < r.said.find("total_seconds"));

  const fs::path s1 = dir / "s1", s2 = dir / "s2";
  REQUIRE(isoring_run({"sweep", graph.string(), "affinity.sd1=[0.1, 0.4]", "--out", s1.string(), "-q"}, dir).code == 0);
  REQUIRE(
      isoring_run({"sweep", graph.string(), "affinity.sd1=[0.1, 0.4]", "radius=0.06", "--out", s2.string(), "-q"}, dir)
          .code == 0);
  const Ran s = isoring_run({"compare", s1.string(), s2.string(), "--metric", "mean_error"}, dir);
  CAPTURE(s.said);
  CHECK(s.code == 0);
  CHECK(std::regex_search(s.said, std::regex("\n  point +A mean_error +B mean_error +B - A\n")));
  CHECK(s.said.find("  affinity.sd1=0.1") != std::string::npos);
  CHECK(s.said.find("2 points in both (2 with the metric in both), 0 only in A, 0 only in B") != std::string::npos);
  CHECK(s.said.find("  mean mean_error") != std::string::npos);
  // Two of a kind only.
  const Ran mixed = isoring_run({"compare", a.string(), s1.string()}, dir);
  CHECK(mixed.code == 1);
  CHECK(mixed.said.find("is a run folder and " + s1.string() + " a sweep folder") != std::string::npos);
  CHECK(isoring_run({"compare", a.string(), (dir / "nothing").string()}, dir).said.find("neither a run folder") !=
        std::string::npos);
}

TEST_CASE("the sweep report aggregates each setting over the pairs, crosses two axes and plots a chosen metric") {
  const fs::path dir = isoring::testing::fresh_dir("settings-table");
  const fs::path graph = dir / "pair.yaml", pairs = dir / "pairs.txt", out = dir / "out";
  std::ofstream(graph) << isoring::testing::small_pair_graph_with_vars();
  std::ofstream(pairs) << "creature creature-bent\ncreature creature\ncreature-bent creature-bent\n";
  const std::string pairs_arg = "pairs={file: " + pairs.string() +
                                ", source: \"builtin:{a}\", target: \"builtin:{b}\", truth: identity, truth_sym: \"\"}";
  const Ran r = isoring_run({"sweep", graph.string(), "radius=[0.05, 0.06]", "affinity.sd1=[0.1, 0.3]", pairs_arg,
                             "--metric", "mean_error", "--out", out.string(), "-q"},
                            dir);
  CAPTURE(r.said);
  REQUIRE(r.code == 0);
  // By hand: the mean, median and worst of mean_error over the three pairs of each setting.
  std::map<std::pair<std::string, std::string>, std::vector<double>> by_setting;
  for (const auto& row : sweep_rows(out))
    by_setting[{row["values"]["radius"], row["values"]["affinity.sd1"]}].push_back(
        row["metrics"]["mean_error"].get<double>());
  REQUIRE(by_setting.size() == 4);
  std::istringstream csv(read_text(out / "settings.csv"));
  std::string line;
  std::getline(csv, line);
  CHECK(line ==
        "radius,affinity.sd1,points,failed,mean_mean_error,median_mean_error,worst_mean_error,at_or_under_0.10");
  int lines = 0;
  for (; std::getline(csv, line); ++lines) {
    std::vector<std::string> cells;
    std::stringstream cut(line);
    for (std::string c; std::getline(cut, c, ',');) cells.push_back(c);
    REQUIRE(cells.size() == 8);
    auto v = by_setting.at({cells[0], cells[1]});
    std::sort(v.begin(), v.end());
    CHECK(cells[2] == "3");
    CHECK(cells[3] == "0");
    CHECK(std::stod(cells[4]) == doctest::Approx((v[0] + v[1] + v[2]) / 3).epsilon(1e-5));
    CHECK(std::stod(cells[5]) == doctest::Approx(v[1]).epsilon(1e-5));
    CHECK(std::stod(cells[6]) == doctest::Approx(v[2]).epsilon(1e-5));
    CHECK(std::stoi(cells[7]) == std::count_if(v.begin(), v.end(), [](double x) { return x <= 0.10; }));
  }
  CHECK(lines == 4);
  const std::string html = read_text(out / "report.html");
  CHECK(html.find("mean_error per setting, over the pairs") != std::string::npos);
  CHECK(html.find("Mean mean_error, radius by affinity.sd1") != std::string::npos);
  CHECK(html.find("mean_error against radius") != std::string::npos);
  CHECK(html.find("best_error against") == std::string::npos);

  // --cross names two axes of the sweep, checked before anything runs.
  const Ran bad = isoring_run({"sweep", graph.string(), "radius=[0.05, 0.06]", "--cross", "radius,radus", "--out",
                               (dir / "bad").string(), "-q"},
                              dir);
  CHECK(bad.code == 1);
  CHECK(bad.said.find("--cross radius,radus: give two different axes of the sweep") != std::string::npos);
  CHECK_FALSE(fs::exists(dir / "bad"));
}
