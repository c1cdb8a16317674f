// Sweeps one can trust, through the binary: the folder pins the graph and the input files, so a resume
// after either changed is refused (and --force starts again); failed points run again on resume and the
// exit code stays 1 while one is failed; points finish in point order; progress lines reach a
// redirected stderr; sweep.log names the point of each line.
#include "tests/node_runner.h"
#include "tests/process.h"

#include <doctest/doctest.h>
#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <chrono>
#include <csignal>
#include <fstream>
#include <regex>
#include <sys/wait.h>
#include <thread>
#include <vector>

namespace {

namespace fs = std::filesystem;
using isoring::testing::isoring_run;
using isoring::testing::Ran;
using isoring::testing::read_text;
using isoring::testing::sweep_rows;

// The builtin creature's vertex count, from a run of the small pair graph.
int creature_vertices(const fs::path& dir) {
  const fs::path graph = dir / "pair.yaml";
  std::ofstream(graph) << isoring::testing::kSmallPairGraph;
  const Ran r = isoring_run({"run", graph.string(), "--out", (dir / "vertex-count").string(), "-q"}, dir);
  REQUIRE(r.code == 0);
  const auto metrics = nlohmann::json::parse(read_text(dir / "vertex-count" / "metrics.json"));
  return metrics.at("src.vertices").get<int>();
}

// A .sym file mapping each vertex to itself (1-based), or to the wrong count of vertices.
void write_sym(const fs::path& path, int lines) {
  std::ofstream out(path);
  for (int i = 1; i <= lines; ++i) out << i << "\n";
}

const std::string kSweep = isoring::testing::kSmallPairGraph + R"(
sweep:
  radius: [0.05, 0.06]
  affinity.sd1: [0.1, 0.2]
)";

}  // namespace

TEST_CASE("a resume after the graph file or an input file changed is refused, --force starts again") {
  const fs::path dir = isoring::testing::fresh_dir("trust-pins");
  const int n = creature_vertices(dir);
  const fs::path graph = dir / "sweep.yaml", sym = dir / "identity.sym", out = dir / "out";
  write_sym(sym, n);
  std::ofstream(graph) << kSweep;
  const std::string truth = "error.truth=sym:" + sym.string();
  Ran r = isoring_run({"sweep", graph.string(), truth, "--out", out.string(), "-q"}, dir);
  REQUIRE(r.code == 0);
  CHECK(read_text(out / "graph.yaml") == kSweep);
  const auto pins = nlohmann::json::parse(read_text(out / "sweep.json"));
  CHECK(pins["graph_sha256"].get<std::string>().size() == 64);
  bool pinned = false;
  for (const auto& f : pins["inputs"]) pinned = pinned || f["path"] == sym.string();
  CHECK(pinned);

  // An edited input: the rows kept were computed from the old one.
  std::string text = read_text(sym);
  std::swap(text[0], text[2]);  // "1\n2\n" -> "2\n1\n": vertices 0 and 1 swapped
  std::ofstream(sym) << text;
  r = isoring_run({"sweep", graph.string(), "--resume", out.string(), "-q"}, dir);
  CAPTURE(r.said);
  CHECK(r.code == 1);
  CHECK(r.said.find("the input file " + sym.string() + " (error.truth) changed") != std::string::npos);
  CHECK(r.said.find("--force") != std::string::npos);

  // An edited graph file (as in the report: k_end and max_features changed between stop and resume).
  write_sym(sym, n);
  std::string edited = kSweep;
  edited.replace(edited.find("max_features: 15"), 16, "max_features: 12");
  std::ofstream(graph) << edited;
  r = isoring_run({"sweep", graph.string(), "--resume", out.string(), "-q"}, dir);
  CAPTURE(r.said);
  CHECK(r.code == 1);
  CHECK(r.said.find("the graph file " + graph.string() + " changed since the sweep in " + out.string()) !=
        std::string::npos);
  CHECK(r.said.find((out / "graph.yaml").string()) != std::string::npos);
  CHECK(sweep_rows(out).size() == 4);  // a refused resume leaves the folder as it was

  // --force: the same folder, started again with the edited graph.
  r = isoring_run({"sweep", graph.string(), "--resume", out.string(), "--force", "-q"}, dir);
  CAPTURE(r.said);
  CHECK(r.code == 0);
  CHECK(sweep_rows(out).size() == 4);
  CHECK(read_text(out / "graph.yaml") == edited);
  // And a new sweep into a folder with results is refused with the ways on.
  r = isoring_run({"sweep", graph.string(), "--out", out.string(), "-q"}, dir);
  CHECK(r.code == 1);
  CHECK(r.said.find("--force") != std::string::npos);
}

TEST_CASE("failed points run again on resume, and the exit code is 1 while one is failed") {
  const fs::path dir = isoring::testing::fresh_dir("trust-retry");
  const int n = creature_vertices(dir);
  const fs::path graph = dir / "sweep.yaml", sym = dir / "truth.sym", out = dir / "out";
  write_sym(sym, 3);  // too few lines: the error node fails when it runs
  std::ofstream(graph) << kSweep;
  const std::vector<std::string> args = {"sweep", graph.string(), "error.truth=[identity, 'sym:" + sym.string() + "']",
                                         "radius=0.05", "affinity.sd1=0.1"};
  auto with = [&](std::vector<std::string> more) {
    std::vector<std::string> all = args;
    all.insert(all.end(), more.begin(), more.end());
    return all;
  };
  Ran r = isoring_run(with({"--out", out.string(), "-q"}), dir);
  CAPTURE(r.said);
  CHECK(r.code == 1);
  CHECK(r.said.find("1 ok, 1 failed") != std::string::npos);
  CHECK(r.said.find("--resume") != std::string::npos);

  // Nothing fixed: the failed point runs again, fails again, and the exit code stays 1.
  r = isoring_run({"sweep", graph.string(), "--resume", out.string(), "-q"}, dir);
  CAPTURE(r.said);
  CHECK(r.code == 1);
  CHECK(r.said.find("0 ok, 1 failed (1 failed before, run again), 1 finished before") != std::string::npos);

  // Fixed (the file only the failed point reads may change): it runs again and succeeds.
  write_sym(sym, n);
  r = isoring_run({"sweep", graph.string(), "--resume", out.string(), "-q"}, dir);
  CAPTURE(r.said);
  CHECK(r.code == 0);
  CHECK(r.said.find("1 ok, 0 failed (1 failed before, run again), 1 finished before") != std::string::npos);
  const auto rows = sweep_rows(out);
  REQUIRE(rows.size() == 2);
  for (const auto& row : rows) CHECK(row["status"] == "ok");
  CHECK(read_text(out / "results.csv").find(",failed,") == std::string::npos);
}

TEST_CASE("with one thread, points finish in point order, so a stop keeps every row but the one running") {
  const fs::path dir = isoring::testing::fresh_dir("trust-order");
  const fs::path graph = dir / "sweep.yaml", out = dir / "out";
  std::ofstream(graph) << isoring::testing::kSmallPairGraph + R"(
sweep:
  radius: [0.05, 0.06, 0.07]
  affinity.sd1: [0.1, 0.2, 0.3]
)";
  const Ran r = isoring_run({"sweep", graph.string(), "--out", out.string(), "--threads", "1", "-q"}, dir);
  REQUIRE(r.code == 0);
  std::vector<int> order;
  for (const auto& row : sweep_rows(out)) order.push_back(row["point"].get<int>());
  CHECK(order == std::vector<int>{0, 1, 2, 3, 4, 5, 6, 7, 8});
}

TEST_CASE("without a terminal, a sweep writes progress lines at a steady interval, sweep.log names each line's point") {
  const fs::path dir = isoring::testing::fresh_dir("trust-progress");
  const fs::path graph = dir / "sweep.yaml", out = dir / "out";
  std::ofstream(graph) << isoring::testing::kSmallPairGraph + R"(
sweep:
  radius: [0.05, 0.06]
  affinity.sd1: {linspace: [0.05, 0.5, 40]}
)";
  // stderr is a file here, as under nohup or a job scheduler.
  const Ran r =
      isoring_run({"sweep", graph.string(), "--out", out.string(), "--threads", "1", "--progress-every", "0.05"}, dir);
  CAPTURE(r.said);
  REQUIRE(r.code == 0);
  const std::regex line(
      R"(isoring: sweep: (\d+)/80 points done(, [0-9.e+]+ points/s(, about \d+ (s|min) left)?|, \d+ s so far)\n)");
  int lines = 0;
  for (auto it = std::sregex_iterator(r.said.begin(), r.said.end(), line); it != std::sregex_iterator(); ++it) ++lines;
  CHECK(lines >= 2);
  CHECK(r.said.find("isoring: sweep: 80/80 points done") != std::string::npos);
  CHECK(r.said.find('\r') == std::string::npos);
  // -q: none.
  const Ran quiet =
      isoring_run({"sweep", graph.string(), "--out", (dir / "quiet").string(), "--progress-every", "0.05", "-q"}, dir);
  CHECK(quiet.said.find("points done") == std::string::npos);

  const std::string log = read_text(out / "sweep.log");
  CHECK(log.find("[point 0 and 79 more] [src] load computed") != std::string::npos);
  CHECK(log.find("[point 41] [affinity] affinity computed") != std::string::npos);
  CHECK(log.find("[point 0 and 39 more] [desc_src] descriptor computed") != std::string::npos);
}

TEST_CASE("--point-folders gives each point a folder with the files its exports write, as `isoring run` writes them") {
  const fs::path dir = isoring::testing::fresh_dir("trust-point-folders");
  const fs::path graph = dir / "sweep.yaml", out = dir / "out";
  std::ofstream(graph) << isoring::testing::kSmallPairGraph
                       << "  export:   {type: export_correspondences, in: {correspondences: match.correspondences, "
                          "metrics: error.metrics}}\n"
                       << "sweep:\n  affinity.sd1: [0.1, 0.3]\n";
  Ran r = isoring_run({"sweep", graph.string(), "--point-folders", "--out", out.string(), "-q"}, dir);
  CAPTURE(r.said);
  REQUIRE(r.code == 0);
  const auto rows = sweep_rows(out);
  REQUIRE(rows.size() == 2);
  for (const auto& row : rows) {
    const fs::path folder = out / row["folder"].get<std::string>();
    CHECK(folder == out / "points" / fmt::format("{:04d}", row["point"].get<int>()));
    REQUIRE(fs::exists(folder / "correspondences.csv"));
    // The point rerun on its own, with the overrides its row gives, writes the same file.
    std::vector<std::string> args = {"run", graph.string()};
    for (const auto& o : row["overrides"]) args.push_back(o.get<std::string>());
    const fs::path alone = dir / fmt::format("alone-{}", row["point"].get<int>());
    args.insert(args.end(), {"--out", alone.string(), "-q"});
    REQUIRE(isoring_run(args, dir).code == 0);
    CHECK(read_text(folder / "correspondences.csv") == read_text(alone / "correspondences.csv"));
  }
  CHECK(read_text(out / "points" / "0000" / "correspondences.csv") !=
        read_text(out / "points" / "0001" / "correspondences.csv"));
  // Without the option, points write no files.
  r = isoring_run({"sweep", graph.string(), "--out", (dir / "plain").string(), "-q"}, dir);
  CHECK(r.code == 0);
  CHECK_FALSE(fs::exists(dir / "plain" / "points"));
}

TEST_CASE("the disk cache is bounded by --cache-max-mib, and `isoring cache` shows, trims and clears it") {
  const fs::path dir = isoring::testing::fresh_dir("trust-cache");
  const fs::path graph = dir / "pair.yaml", cache = dir / "cache";
  std::ofstream(graph) << isoring::testing::kSmallPairGraph;
  REQUIRE(isoring_run({"run", graph.string(), "--cache", cache.string(), "--out", (dir / "run1").string(), "-q"}, dir)
              .code == 0);
  std::vector<fs::path> entries;
  fs::path largest;
  for (const auto& f : fs::directory_iterator(cache)) {
    entries.push_back(f.path());
    if (largest.empty() || f.file_size() > fs::file_size(largest)) largest = f.path();
  }
  // Every node that computes something, two each of geodesic, descriptor and nms, then spectral,
  // discretize and error; not the loads (a file read) nor the affinity (kept only with --cache-all).
  REQUIRE(entries.size() == 9);
  std::ofstream(cache / "notes.txt") << "not an entry\n";
  Ran r = isoring_run({"cache", cache.string()}, dir);
  CHECK(r.said.find(cache.string() + ": 9 entries, ") == 0);

  // Trimmed: the least recently used go first, so with room for one, the newest stays.
  for (const auto& e : entries)
    if (e != largest) fs::last_write_time(e, fs::last_write_time(largest) - std::chrono::hours(1));
  const std::uintmax_t largest_bytes = fs::file_size(largest);
  const std::string room_for_one = fmt::format("{}", (largest_bytes + 100) / (1024.0 * 1024.0));
  r = isoring_run({"cache", cache.string(), "--max-mib", room_for_one}, dir);
  CAPTURE(r.said);
  CHECK(r.said.find(": 1 entry, ") != std::string::npos);
  CHECK(r.said.find("(8 removed)") != std::string::npos);
  CHECK(fs::exists(largest));
  r = isoring_run({"cache", cache.string(), "--clear"}, dir);
  CHECK(r.said.find(": 0 entries, 0.0 MiB (1 removed)") != std::string::npos);
  CHECK(fs::exists(cache / "notes.txt"));

  // Bounded while it runs: what stays fits in the bound.
  REQUIRE(isoring_run({"run", graph.string(), "--cache", cache.string(), "--cache-max-mib", room_for_one, "--out",
                       (dir / "run2").string(), "-q"},
                      dir)
              .code == 0);
  std::uintmax_t kept = 0;
  int n_kept = 0;
  for (const auto& f : fs::directory_iterator(cache))
    if (f.path().extension() == ".bin") kept += f.file_size(), ++n_kept;
  CHECK(n_kept >= 1);
  CHECK(n_kept < 9);
  CHECK(kept <= largest_bytes + 100);

  // --cache-all keeps the affinity matrix too, and a run from the full cache computes nothing it kept.
  REQUIRE(isoring_run({"cache", cache.string(), "--clear"}, dir).code == 0);
  REQUIRE(isoring_run(
              {"run", graph.string(), "--cache", cache.string(), "--cache-all", "--out", (dir / "run3").string(), "-q"},
              dir)
              .code == 0);
  CHECK(isoring_run({"cache", cache.string()}, dir).said.find(": 10 entries, ") != std::string::npos);
  REQUIRE(isoring_run(
              {"run", graph.string(), "--cache", cache.string(), "--cache-all", "--out", (dir / "run4").string(), "-q"},
              dir)
              .code == 0);
  const std::string log = read_text(dir / "run4" / "run.log");
  size_t from_disk = 0;
  for (size_t at = log.find("from the disk cache"); at != std::string::npos;
       at = log.find("from the disk cache", at + 1))
    ++from_disk;
  CHECK(from_disk == 10);
  auto metrics = [&](const char* run) { return nlohmann::json::parse(read_text(dir / run / "metrics.json")); };
  CHECK(metrics("run3")["best_error"] == metrics("run4")["best_error"]);
  CHECK(metrics("run3")["eigen_residual"] == metrics("run4")["eigen_residual"]);
}

TEST_CASE("a sweep stopped, its graph edited, then resumed: the resume is refused and the kept rows stay") {
  const fs::path dir = isoring::testing::fresh_dir("trust-stop-edit");
  const fs::path graph = dir / "sweep.yaml", out = dir / "out";
  const std::string text =
      isoring::testing::kSmallPairGraph + "\nsweep:\n  affinity.sd1: {linspace: [0.05, 0.5, 600]}\n";
  std::ofstream(graph) << text;
  const pid_t pid =
      isoring::testing::spawn({ISORING_BINARY, "sweep", graph.string(), "--out", out.string(), "--threads", "1", "-q"});
  // Stopped once a few rows are in.
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(120);
  while (sweep_rows(out).size() < 3 && std::chrono::steady_clock::now() < deadline) {
    int status = 0;
    if (waitpid(pid, &status, WNOHANG) == pid) FAIL("the sweep ended before it could be stopped");
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  kill(pid, SIGINT);
  CHECK(isoring::testing::wait_exit(pid) == 1);
  const std::string kept = read_text(out / "results.jsonl");
  const size_t rows = sweep_rows(out).size();
  REQUIRE(rows >= 3);
  REQUIRE(rows < 600);
  std::string edited = text;
  edited.replace(edited.find("max_features: 15"), 16, "max_features: 14");
  std::ofstream(graph) << edited;
  const Ran r = isoring_run({"sweep", graph.string(), "--resume", out.string(), "-q"}, dir);
  CAPTURE(r.said);
  CHECK(r.code == 1);
  CHECK(r.said.find("changed since the sweep in " + out.string() + " started") != std::string::npos);
  CHECK(read_text(out / "results.jsonl") == kept);
  // Restored, it resumes where it stopped.
  std::ofstream(graph) << text;
  const Ran resumed = isoring_run({"sweep", graph.string(), "--resume", out.string(), "-q"}, dir);
  CAPTURE(resumed.said);
  CHECK(resumed.code == 0);
  CHECK(resumed.said.find(fmt::format("{} finished before", rows)) != std::string::npos);
  CHECK(sweep_rows(out).size() == 600);
}
