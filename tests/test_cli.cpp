// The isoring binary as a child process: broken meshes and graphs exit 1 quickly with an error naming
// the file; a sweep stopped by SIGINT exits cleanly with its finished rows, and one killed outright
// (SIGKILL) loses no finished row; both resume to the full table.
#include "tests/node_runner.h"
#include "tests/process.h"

#include <doctest/doctest.h>
#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include <chrono>
#include <csignal>
#include <sstream>
#include <fstream>
#include <set>
#include <sys/stat.h>
#include <sys/wait.h>
#include <thread>

namespace {

namespace fs = std::filesystem;
using isoring::testing::read_text;
using isoring::testing::spawn;
using isoring::testing::wait_exit;

// 2 radii x 300 sd1 = 600 points on the procedural pair, one thread. Once the shared feature nodes are
// done (about 0.6 s) a point takes about 2 ms on a fast build, so the points after the third row leave
// about a second for the signal to arrive while the sweep still runs (40 points left 60 ms, and CI
// once finished them all first); under the sanitizers the whole sweep takes a few seconds.
const std::string kGraph = isoring::testing::kSmallPairGraph + R"(
sweep:
  radius: [0.05, 0.06]
  affinity.sd1: {linspace: [0.05, 0.5, 300]}
)";
constexpr int kPoints = 600;

int lines_in(const fs::path& p) {
  std::ifstream in(p);
  int n = 0;
  for (std::string l; std::getline(in, l);) n += !l.empty();
  return n;
}

// Waits until the sweep has finished `rows` points (or exited); false on a 120 s timeout.
bool wait_for_rows(pid_t pid, const fs::path& jsonl, int rows) {
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(120);
  while (std::chrono::steady_clock::now() < deadline) {
    if (lines_in(jsonl) >= rows) return true;
    int status = 0;
    if (waitpid(pid, &status, WNOHANG) == pid) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  return false;
}

// No point twice; at most `torn` lines cut short by a kill (resume drops them).
std::set<std::string> ids_in(const fs::path& jsonl, int torn) {
  std::set<std::string> ids;
  std::ifstream in(jsonl);
  int bad = 0;
  for (std::string l; std::getline(in, l);) {
    try {
      auto j = nlohmann::json::parse(l);
      CHECK(ids.insert(j["id"].get<std::string>()).second);
    } catch (const nlohmann::json::exception&) {
      ++bad;
    }
  }
  CHECK(bad <= torn);
  return ids;
}

void stop_and_resume(int signal, const std::string& name) {
  fs::path dir = fs::temp_directory_path() / ("isoring-test-signal-" + name);
  fs::remove_all(dir);
  fs::create_directories(dir);
  const fs::path graph = dir / "sweep.yaml", out = dir / "out";
  std::ofstream(graph) << kGraph;
  pid_t pid = spawn({ISORING_BINARY, "sweep", graph.string(), "--out", out.string(), "--threads", "1", "-q"});
  REQUIRE_MESSAGE(wait_for_rows(pid, out / "results.jsonl", 3), "the sweep ended before it could be stopped");
  kill(pid, signal);
  const int code = wait_exit(pid);
  if (signal == SIGINT) CHECK(code == 1);  // stopped cleanly: exit code 1, not a signal
  if (signal == SIGKILL) CHECK(code == 128 + SIGKILL);
  const auto before = ids_in(out / "results.jsonl", signal == SIGKILL ? 1 : 0);
  CHECK(before.size() >= 3);
  CHECK(before.size() < kPoints);
  // A clean stop leaves the report of the finished points; a kill leaves none to look complete.
  if (signal == SIGINT)
    CHECK(read_text(out / "report.html").find(std::to_string(before.size()) + " ok") != std::string::npos);
  if (signal == SIGKILL) CHECK_FALSE(fs::exists(out / "report.html"));

  pid = spawn({ISORING_BINARY, "sweep", graph.string(), "--resume", out.string(), "-q"});
  CHECK(wait_exit(pid) == 0);
  const auto after = ids_in(out / "results.jsonl", 0);
  CHECK(after.size() == kPoints);
  for (const auto& id : before) CHECK(after.count(id) == 1);
  CHECK(lines_in(out / "results.csv") == kPoints + 1);
  CHECK(read_text(out / "report.html").find(fmt::format("{} points: {} ok", kPoints, kPoints)) != std::string::npos);
}

}  // namespace

TEST_CASE("a sweep stopped by SIGINT keeps its rows, exits 1, and resumes") { stop_and_resume(SIGINT, "int"); }

TEST_CASE("a sweep killed by SIGKILL loses no finished row and resumes") { stop_and_resume(SIGKILL, "kill"); }

TEST_CASE("the binary refuses broken meshes and graphs within a second, with exit code 1 and the file named") {
  fs::path dir = fs::temp_directory_path() / "isoring-test-cli-broken";
  fs::remove_all(dir);
  fs::create_directories(dir / "a_directory.off");
  struct Case {
    std::string name, contents, expected;
  };
  const std::vector<Case> meshes = {
      {"empty.off", "", "the file is empty"},
      {"header_only.ply", "ply\nformat ascii 1.0\nend_header\n", ""},
      {"lying_counts.off", "OFF\n5 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n", "counts are wrong"},
      {"nan.off", "OFF\n3 1 0\n0 0 0\nnan 0 0\n0 1 0\n3 0 1 2\n", "not finite"},
      {"huge.off", "OFF\n2000000000 2000000000 0\n", "more than the limit"},
      {"random.off", std::string("\x13\x37\xfe\x00\x81garbage\x02", 14), ""},
      {"bad_index.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 -9\n", "vertex index"},
      {"degenerate.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n2 0 0\n3 0 1 2\n", "zero area"},
      {"mesh.xyz", "1 2 3\n", "unknown mesh format"},
      {"a_directory.off", "", "is a directory"},
      {"missing.off", "", "no such file"},
      {"fifo.off", "", "is a FIFO (named pipe), not a mesh file"},  // never opened: it would block
      {"noff_without_normals.off", "NOFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n", "line 3: vertex 0 has 3 numbers"},
  };
  REQUIRE(::mkfifo((dir / "fifo.off").c_str(), 0644) == 0);
  for (const auto& m : meshes) {
    const fs::path mesh = dir / m.name;
    if (m.name != "a_directory.off" && m.name != "missing.off" && m.name != "fifo.off")
      std::ofstream(mesh, std::ios::binary) << m.contents;
    const fs::path graph = dir / (m.name + ".yaml"), out = dir / (m.name + ".txt");
    std::ofstream(graph) << "nodes:\n  src: {type: load, params: {path: \"" << mesh.string() << "\"}}\n";
    const auto start = std::chrono::steady_clock::now();
    const int code =
        wait_exit(spawn({ISORING_BINARY, "run", graph.string(), "--out", (dir / "runs").string() + m.name, "-q"}, out));
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    const std::string said = read_text(out);
    CAPTURE(m.name);
    CAPTURE(said);
    CHECK(code == 1);
    CHECK(seconds < 1.0);
    CHECK(said.find(mesh.string()) != std::string::npos);
    CHECK(said.find(m.expected) != std::string::npos);
  }
  // A bad graph: exit 1, the file, line and column named.
  const fs::path graph = dir / "bad.yaml", out = dir / "bad.txt";
  std::ofstream(graph) << "nodes:\n  src: {type: laod}\n";
  CHECK(wait_exit(spawn({ISORING_BINARY, "validate", graph.string()}, out)) == 1);
  CHECK(read_text(out).find(graph.string() + ":2:") == 0);
  CHECK(read_text(out).find("did you mean \"load\"") != std::string::npos);
  // Bad usage: exit 2.
  CHECK(wait_exit(spawn({ISORING_BINARY, "run"}, dir / "usage.txt")) == 2);
}

namespace {

// Whether the running process `pid` has `entry` in its environment, polled for up to `seconds`.
bool environment_has(pid_t pid, const std::string& entry, double seconds) {
  const auto until = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
  do {
    std::ifstream in("/proc/" + std::to_string(pid) + "/environ", std::ios::binary);
    std::string item;
    while (std::getline(in, item, '\0'))
      if (item.find(entry) != std::string::npos) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  } while (std::chrono::steady_clock::now() < until);
  return false;
}

}  // namespace

TEST_CASE("the binary re-executes itself once with glibc's huge-page heap, unless ISORING_HUGE_PAGES=0") {
  std::ifstream thp("/sys/kernel/mm/transparent_hugepage/enabled");
  std::string modes;
  if (!std::getline(thp, modes) || modes.find("[never]") != std::string::npos) {
    MESSAGE("skipped: this kernel offers no transparent huge pages");
    return;
  }
  // The children inherit this environment: none of the variables involved may be set already.
  for (const char* name : {"GLIBC_TUNABLES", "ISORING_HUGE_PAGES", "ISORING_REEXECUTED"})
    if (std::getenv(name)) {
      MESSAGE("skipped: " << name << " is set in the test's environment");
      return;
    }
  const fs::path dir = isoring::testing::fresh_dir("cli-huge-pages");
  const fs::path graph = dir / "pair.yaml";
  std::ofstream(graph) << isoring::testing::kSmallPairGraph;
  const std::string tunable = "glibc.malloc.hugetlb=1";
  pid_t pid = spawn({ISORING_BINARY, "run", graph.string(), "--out", (dir / "on").string(), "-q"}, dir / "on.txt");
  // The environment the image was started with: the re-executed one has the tunable and the marker.
  CHECK(environment_has(pid, tunable, 5.0));
  CHECK(environment_has(pid, "ISORING_REEXECUTED=1", 0.0));
  CHECK(wait_exit(pid) == 0);
  CHECK(fs::exists(dir / "on" / "metrics.json"));
  setenv("ISORING_HUGE_PAGES", "0", 1);
  pid = spawn({ISORING_BINARY, "run", graph.string(), "--out", (dir / "off").string(), "-q"}, dir / "off.txt");
  unsetenv("ISORING_HUGE_PAGES");
  CHECK_FALSE(environment_has(pid, tunable, 0.3));
  CHECK_FALSE(environment_has(pid, "ISORING_REEXECUTED", 0.0));
  CHECK(wait_exit(pid) == 0);
  // The same results either way (only the times differ).
  auto results = [&](const char* run) {
    auto m = nlohmann::json::parse(read_text(dir / run / "metrics.json"));
    m.erase("timings");
    m.erase("total_seconds");
    return m;
  };
  CHECK(results("on") == results("off"));
  CHECK(results("on").contains("best_error"));
}

namespace {

// A bumpy 12 x 12 grid as OFF, each coordinate written with three decimals (so one can be edited in
// place without changing the file's size).
std::string grid_off() {
  std::string off = "OFF\n144 242 0\n";
  for (int j = 0; j < 12; ++j)
    for (int i = 0; i < 12; ++i) off += fmt::format("{:.3f} {:.3f} {:.3f}\n", i * 0.1, j * 0.1, 0.02 * ((i * j) % 3));
  for (int j = 0; j + 1 < 12; ++j)
    for (int i = 0; i + 1 < 12; ++i) {
      const int a = j * 12 + i, b = a + 1, c = a + 12, d = c + 1;
      off += fmt::format("3 {} {} {}\n3 {} {} {}\n", a, b, d, a, d, c);
    }
  return off;
}

// Whether node `id` of the run in `out` was read from a cache.
bool reused(const fs::path& out, const std::string& id) {
  for (const auto& n : nlohmann::json::parse(read_text(out / "nodes.json")))
    if (n["id"] == id) return n.contains("reused");
  throw std::runtime_error("no node " + id + " in " + out.string());
}

std::vector<fs::path> entries(const fs::path& cache) {
  std::vector<fs::path> out;
  for (const auto& e : fs::directory_iterator(cache)) out.push_back(e.path());
  std::sort(out.begin(), out.end(),
            [](const fs::path& a, const fs::path& b) { return fs::last_write_time(a) < fs::last_write_time(b); });
  return out;
}

}  // namespace

TEST_CASE("the disk cache reuses only what it can verify: corrupt, stale, foreign and empty entries are recomputed") {
  const fs::path dir = isoring::testing::fresh_dir("cli-cache");
  const fs::path mesh = dir / "grid.off", graph = dir / "g.yaml", cache = dir / "cache";
  std::ofstream(mesh, std::ios::binary) << grid_off();
  std::ofstream(graph) << "nodes:\n  src: {type: load, params: {path: \"" << mesh.string()
                       << "\"}}\n  geo: {type: geodesic, in: {mesh: src.mesh}, params: {radius: 0.3}}\n";
  int runs = 0;
  auto run = [&] {
    const fs::path out = dir / ("run" + std::to_string(++runs));
    CHECK(
        wait_exit(spawn({ISORING_BINARY, "run", graph.string(), "--out", out.string(), "--cache", cache.string(), "-q"},
                        dir / ("run" + std::to_string(runs) + ".txt"))) == 0);
    return out;
  };
  CHECK_FALSE(reused(run(), "geo"));
  CHECK(reused(run(), "geo"));
  REQUIRE(entries(cache).size() == 1);

  // A few flipped bits in the body: the checksum catches them, the node runs again and keeps a good entry.
  const fs::path entry = entries(cache)[0];
  std::string bytes = read_text(entry);
  for (size_t k = bytes.size() - 40; k < bytes.size(); k += 8) bytes[k] = static_cast<char>(bytes[k] ^ 0x10);
  std::ofstream(entry, std::ios::binary) << bytes;
  fs::path out = run();
  CHECK_FALSE(reused(out, "geo"));
  CHECK(read_text(out / "run.log").find("checksum does not match") != std::string::npos);
  CHECK(reused(run(), "geo"));

  // The mesh edited in place, its size and modification time kept: a new key, not the stale entry.
  const auto when = fs::last_write_time(mesh);
  std::string off = read_text(mesh);
  const size_t at = off.find("0.100 0.000");
  REQUIRE(at != std::string::npos);
  off.replace(at, 5, "0.130");
  std::ofstream(mesh, std::ios::binary) << off;
  fs::last_write_time(mesh, when);
  CHECK_FALSE(reused(run(), "geo"));
  REQUIRE(entries(cache).size() == 2);

  // The old mesh's entry under the new mesh's header: its checksum holds, but it is not this mesh's.
  const auto both = entries(cache);
  const std::string old_entry = read_text(both[0]), new_entry = read_text(both[1]);
  std::ofstream(both[1], std::ios::binary)
      << new_entry.substr(0, new_entry.find('\n')) + old_entry.substr(old_entry.find('\n'));
  out = run();
  CHECK_FALSE(reused(out, "geo"));
  const std::string log = read_text(out / "run.log");
  CHECK(log.find("ignoring cache entry") != std::string::npos);
  CHECK(log.find("it holds vicinities of radius") != std::string::npos);

  // An empty entry (a write cut short) says so.
  for (const auto& e : entries(cache)) fs::resize_file(e, 0);
  out = run();
  CHECK_FALSE(reused(out, "geo"));
  CHECK(read_text(out / "run.log").find("the file is empty") != std::string::npos);
}

TEST_CASE("a second writer into a run or sweep folder is refused at once, naming the process that holds it") {
  const fs::path dir = isoring::testing::fresh_dir("cli-lock");
  const fs::path graph = dir / "sweep.yaml", pair = dir / "pair.yaml", out = dir / "out";
  // Every point computes its own geodesics (about 0.1 s): the sweep outlasts the attempts below.
  constexpr int kSlowPoints = 300;
  std::ofstream(graph) << isoring::testing::kSmallPairGraph << "sweep:\n  geo_src.radius: {linspace: [0.08, 0.12, "
                       << kSlowPoints << "]}\n";
  std::ofstream(pair) << isoring::testing::kSmallPairGraph;
  const pid_t holder = spawn({ISORING_BINARY, "sweep", graph.string(), "--out", out.string(), "--threads", "1", "-q"});
  REQUIRE_MESSAGE(wait_for_rows(holder, out / "results.jsonl", 3), "the sweep ended before the others could try");
  const std::string named = "is in use by process " + std::to_string(holder) + " (";
  const std::vector<std::vector<std::string>> others = {
      {ISORING_BINARY, "sweep", graph.string(), "--out", out.string(), "-q"},
      {ISORING_BINARY, "sweep", graph.string(), "--resume", out.string(), "-q"},
      {ISORING_BINARY, "run", pair.string(), "--out", out.string(), "-q"},
  };
  for (size_t k = 0; k < others.size(); ++k) {
    const fs::path said = dir / ("other" + std::to_string(k) + ".txt");
    const auto start = std::chrono::steady_clock::now();
    const int code = wait_exit(spawn(others[k], said));
    CAPTURE(read_text(said));
    CHECK(code == 1);
    // At once: 0.2 to 0.7 s here (a sweep reads its graph first), against the holder's 30 s of points;
    // the bound leaves room for the sanitizer builds CI runs this in.
    CHECK(std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count() < 5.0);
    CHECK(read_text(said).find(named) != std::string::npos);
  }
  kill(holder, SIGINT);
  CHECK(wait_exit(holder) == 1);
  const auto rows = ids_in(out / "results.jsonl", 0);  // no point twice, no torn line
  CHECK(rows.size() < kSlowPoints);
  // Released with its holder: another writer may now use the folder.
  CHECK(wait_exit(spawn({ISORING_BINARY, "run", pair.string(), "--out", out.string(), "-q"}, dir / "after.txt")) == 0);
}

TEST_CASE("symbolic links planted in a run or sweep folder are not written through") {
  const fs::path dir = isoring::testing::fresh_dir("cli-links");
  const fs::path outside = dir / "outside";
  fs::create_directories(outside);
  std::ofstream(outside / "victim.txt") << "keep\n";
  const fs::path pair = dir / "pair.yaml";
  std::ofstream(pair) << isoring::testing::kSmallPairGraph
                      << "  export: {type: export_correspondences, in: {correspondences: match.correspondences, "
                         "metrics: error.metrics}, params: {csv: sub/c.csv}}\n";
  auto planted = [&](const std::string& name, const fs::path& link, const fs::path& to) {
    const fs::path out = dir / name;
    fs::create_directories(out);
    fs::create_symlink(to, out / link);
    return out;
  };
  // run.log through a link: refused before anything runs.
  fs::path out = planted("run-log", "run.log", outside / "victim.txt");
  CHECK(wait_exit(spawn({ISORING_BINARY, "run", pair.string(), "--out", out.string(), "-q"}, dir / "a.txt")) == 1);
  CHECK(read_text(dir / "a.txt").find("it is a symbolic link") != std::string::npos);
  // An export into a linked subfolder: the export node fails, nothing lands outside.
  out = planted("export", "sub", outside);
  CHECK(wait_exit(spawn({ISORING_BINARY, "run", pair.string(), "--out", out.string(), "-q"}, dir / "b.txt")) == 1);
  CHECK(read_text(dir / "b.txt").find("is a symbolic link; isoring does not write through links") != std::string::npos);
  CHECK_FALSE(fs::exists(outside / "c.csv"));
  // sweep.log and results.jsonl through links.
  const fs::path sweep = dir / "sweep.yaml";
  std::ofstream(sweep) << isoring::testing::kSmallPairGraph << "sweep:\n  radius: [0.05, 0.06]\n";
  for (const char* name : {"sweep.log", "results.jsonl"}) {
    out = planted(fmt::format("sweep-{}", name), name, outside / "victim.txt");
    const fs::path said = dir / fmt::format("{}.txt", name);
    CHECK(wait_exit(spawn({ISORING_BINARY, "sweep", sweep.string(), "--out", out.string(), "-q"}, said)) == 1);
    CHECK(read_text(said).find("symbolic link") != std::string::npos);
  }
  CHECK(read_text(outside / "victim.txt") == "keep\n");
}

TEST_CASE("export names that would overwrite the run's own files, or each other, are refused by validate") {
  const fs::path dir = isoring::testing::fresh_dir("cli-export-names");
  struct Case {
    std::string nodes, expected;
  };
  const std::string features =
      "  f: {type: nms, in: {descriptor: d.descriptor}}\n"
      "  d: {type: descriptor, in: {geodesics: g.geodesics}}\n"
      "  g: {type: geodesic, in: {mesh: m.mesh}}\n  m: {type: load, params: {path: builtin:creature}}\n";
  const std::vector<Case> cases = {
      {"  x: {type: export_features, in: {features: f.features}, params: {csv: graph.yaml}}\n",
       "nodes.x.params.csv: output file \"graph.yaml\": is one of the run folder's own files"},
      {"  x: {type: export_features, in: {features: f.features}, params: {csv: metrics.json}}\n", "metrics.json"},
      {"  x: {type: export_features, in: {features: f.features}, params: {csv: run.log}}\n", "own files (run.log)"},
      {"  x: {type: export_features, in: {features: f.features}, params: {csv: out.txt, ply: out.txt}}\n",
       "output file \"out.txt\" is written by nodes.x.params.csv already"},
      {"  x: {type: export_features, in: {features: f.features}}\n  y: {type: export_features, in: {features: "
       "f.features}}\n",
       "output file \"features.csv\" is written by nodes.x.params.csv already"},
      {"  x: {type: export_features, in: {features: f.features}, params: {csv: .lock}}\n", "starting with '.'"},
      {"  x: {type: export_features, in: {features: f.features}, params: {csv: ../up.csv}}\n", "no \"..\""},
  };
  for (size_t k = 0; k < cases.size(); ++k) {
    const fs::path graph = dir / fmt::format("g{}.yaml", k), said = dir / fmt::format("g{}.txt", k);
    std::ofstream(graph) << "nodes:\n" << features << cases[k].nodes;
    CHECK(wait_exit(spawn({ISORING_BINARY, "validate", graph.string()}, said)) == 1);
    CAPTURE(read_text(said));
    CHECK(read_text(said).find(graph.string() + ":") == 0);
    CHECK(read_text(said).find(cases[k].expected) != std::string::npos);
  }
  // Two pictures with the same file are fine while one of them does not draw.
  const fs::path graph = dir / "ok.yaml";
  std::ofstream(graph)
      << "nodes:\n"
      << features
      << "  x: {type: export_features, in: {features: f.features}, params: {csv: a.csv}}\n"
         "  y: {type: export_features, in: {features: f.features}, params: {csv: b.csv, ply: sub/a.csv}}\n";
  CHECK(wait_exit(spawn({ISORING_BINARY, "validate", graph.string()}, dir / "ok.txt")) == 0);
}

TEST_CASE("contracts among params and across nodes are checked by validate, at the param's line") {
  const fs::path dir = isoring::testing::fresh_dir("cli-contracts");
  struct Case {
    std::string first, rest, expected;
  };
  const std::string chain =
      "  m: {type: load, params: {path: builtin:creature}}\n"
      "  g: {type: geodesic, in: {mesh: m.mesh}}\n"
      "  d: {type: descriptor, in: {geodesics: g.geodesics}}\n"
      "  f: {type: nms, in: {descriptor: d.descriptor}}\n";
  const std::vector<Case> cases = {
      {"  x: {type: load, params: {path: \"\"}}\n", "", "nodes.x.params.path: param path is empty"},
      {"  x: {type: decimate, in: {mesh: m.mesh}, params: {vertices: 3}}\n", chain,
       "nodes.x.params.vertices: param vertices = 3 is below 4"},
      {"  x: {type: discretize, in: {scores: s.scores}, params: {method: consensus}}\n",
       chain + "  a: {type: affinity, in: {source: f.features, target: f.features}, params: {order: first}}\n"
               "  s: {type: spectral, in: {affinity: a.affinity}}\n",
       "nodes.x.params.method: method consensus needs geodesic distances among the features, and the affinity "
       "upstream has order first"},
      {"  x: {type: zoomout, in: {hypotheses: c.hypotheses, source: l.basis, target: l.basis}, "
       "params: {k_start: 30, k_end: 20}}\n",
       chain + "  a: {type: affinity, in: {source: f.features, target: f.features}}\n"
               "  s: {type: spectral, in: {affinity: a.affinity}}\n  c: {type: discretize, in: {scores: s.scores}}\n"
               "  l: {type: laplacian, in: {mesh: m.mesh}}\n",
       "nodes.x.params.k_start: k_start = 30 exceeds k_end = 20"},
      {"  x: {type: picture_descriptor, in: {source: d.descriptor, target: d.descriptor}, params: {file: heat.jpg}}\n",
       chain, "nodes.x.params.file: picture file name \"heat.jpg\" must end in .png"},
  };
  for (size_t k = 0; k < cases.size(); ++k) {
    const fs::path graph = dir / fmt::format("g{}.yaml", k), said = dir / fmt::format("g{}.txt", k);
    std::ofstream(graph) << "nodes:\n" << cases[k].first << cases[k].rest;
    CHECK(wait_exit(spawn({ISORING_BINARY, "validate", graph.string()}, said)) == 1);
    CAPTURE(read_text(said));
    CHECK(read_text(said).find(graph.string() + ":2:") == 0);  // the line of the node under test
    CHECK(read_text(said).find(cases[k].expected) != std::string::npos);
  }
  // The same consensus with second-order distances upstream is fine.
  const fs::path ok = dir / "ok.yaml";
  std::ofstream(ok) << "nodes:\n"
                    << chain
                    << "  a: {type: affinity, in: {source: f.features, target: f.features}, params: {order: double}}\n"
                       "  s: {type: spectral, in: {affinity: a.affinity}}\n"
                       "  x: {type: discretize, in: {scores: s.scores}, params: {method: consensus}}\n";
  CHECK(wait_exit(spawn({ISORING_BINARY, "validate", ok.string()}, dir / "ok.txt")) == 0);
#if !ISORING_HAVE_SPECTRA
  CHECK(wait_exit(spawn({ISORING_BINARY, "validate", "graphs/paper.yaml", "spectral.solver=lanczos"},
                        dir / "lanczos.txt")) == 1);
  CHECK(read_text(dir / "lanczos.txt").find("lanczos needs Spectra") != std::string::npos);
#endif
}

TEST_CASE("graph and ground-truth inputs that are not regular files, too large or too deep are refused at once") {
  const fs::path dir = isoring::testing::fresh_dir("cli-inputs");
  const fs::path fifo = dir / "graph.yaml";
  REQUIRE(::mkfifo(fifo.c_str(), 0644) == 0);
  const fs::path big = dir / "big.yaml";
  std::ofstream(big) << "nodes:\n  src: {type: load, params: {path: builtin:creature}}\n" << std::string(5 << 20, '#');
  const fs::path deep = isoring::testing::source_dir() / "tests" / "fuzz" / "corpus" / "graph" / "deep_flow.yaml";
  struct Case {
    std::string graph, expected;
  };
  const std::vector<Case> cases = {
      {fifo.string(), "is a FIFO (named pipe), not a graph file"},
      {"/dev/zero", "is not a regular file (a device or a socket)"},
      {big.string(), "over the limit of 4 MiB"},
      {deep.string(), ":2:94: error: the YAML is nested more than 64 levels deep"},
  };
  for (size_t k = 0; k < cases.size(); ++k) {
    const fs::path said = dir / fmt::format("said{}.txt", k);
    const auto start = std::chrono::steady_clock::now();
    CHECK(wait_exit(spawn({ISORING_BINARY, "validate", cases[k].graph}, said)) == 1);
    CHECK(std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count() < 2.0);
    CAPTURE(read_text(said));
    CHECK(read_text(said).find(cases[k].graph) == 0);
    CHECK(read_text(said).find(cases[k].expected) != std::string::npos);
  }
  // A FIFO as the ground truth, through an error node: refused, not waited on.
  const fs::path truth = dir / "truth.sym", graph = dir / "pair.yaml";
  REQUIRE(::mkfifo(truth.c_str(), 0644) == 0);
  std::ofstream(graph) << isoring::testing::kSmallPairGraph;
  const fs::path said = dir / "truth.txt";
  CHECK(wait_exit(spawn({ISORING_BINARY, "run", graph.string(), "error.truth=sym:" + truth.string(), "--out",
                         (dir / "run").string(), "--cache", (dir / "cache").string(), "-q"},
                        said)) == 1);
  CHECK(read_text(said).find("the ground-truth file is not a regular file") != std::string::npos);
  // An empty folder name (an unset shell variable) is bad usage, not runs/ in the working folder.
  for (const std::vector<std::string>& args :
       {std::vector<std::string>{ISORING_BINARY, "run", graph.string(), "--out", ""},
        std::vector<std::string>{ISORING_BINARY, "sweep", graph.string(), "--out", ""},
        std::vector<std::string>{ISORING_BINARY, "sweep", graph.string(), "--resume", ""},
        std::vector<std::string>{ISORING_BINARY, "run", graph.string(), "--cache", ""}}) {
    CHECK(wait_exit(spawn(args, dir / "empty.txt")) == 2);
    CHECK(read_text(dir / "empty.txt").find("is empty; give a folder") != std::string::npos);
  }
}

TEST_CASE(
    "a stop reaches inside the laplacian's Lanczos, and a second signal right after still leaves the folder whole") {
  const fs::path dir = isoring::testing::fresh_dir("cli-stop-lanczos");
  const fs::path graph = dir / "lap.yaml";
  // 600 eigenpairs of the 3,842-vertex creature: seconds of Lanczos restarts, no other node of note.
  std::ofstream(graph) << "nodes:\n  src: {type: load, params: {path: builtin:creature}}\n"
                          "  lap: {type: laplacian, in: {mesh: src.mesh}, params: {eigenpairs: 600}}\n";
  auto seconds_since = [](std::chrono::steady_clock::time_point t) {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - t).count();
  };
  auto start = std::chrono::steady_clock::now();
  REQUIRE(wait_exit(spawn({ISORING_BINARY, "run", graph.string(), "--out", (dir / "full").string(), "-q"})) == 0);
  const double full = seconds_since(start);
  start = std::chrono::steady_clock::now();
  const fs::path out = dir / "stopped";
  const pid_t pid = spawn({ISORING_BINARY, "run", graph.string(), "--out", out.string(), "-q"}, dir / "stopped.txt");
  const double at = full / 4;  // well inside the solver
  std::this_thread::sleep_for(std::chrono::duration<double>(at));
  const auto signalled = std::chrono::steady_clock::now();
  kill(pid, SIGTERM);  // as timeout(1) may: to the child, then again to its group
  std::this_thread::sleep_for(std::chrono::milliseconds(20));
  kill(pid, SIGTERM);
  CHECK(wait_exit(pid) == 1);
  const double latency = seconds_since(signalled);
  CAPTURE(full);
  CAPTURE(latency);
  // Without the check the run went on to the end of the solve (about full - at).
  CHECK(latency < 0.5 * (full - at));
  const auto metrics = nlohmann::json::parse(read_text(out / "metrics.json"));
  CHECK(metrics["ok"] == false);
  CHECK(metrics["error"].get<std::string>().find("stopped by a signal") != std::string::npos);
  CHECK(fs::exists(out / "report.html"));
  for (const auto& n : nlohmann::json::parse(read_text(out / "nodes.json")))
    if (n["id"] == "lap") CHECK(n["status"] == "failed");
}

TEST_CASE("a triangle soup is named at load and refused by the laplacian before its solve") {
  const fs::path dir = isoring::testing::fresh_dir("cli-soup");
  // 2,000 triangles that share no vertex (the issue's 10,000-face soup took 672 s in paper.yaml).
  std::string off = "OFF\n6000 2000 0\n";
  for (int f = 0; f < 2000; ++f) {
    const double x = f % 50, y = f / 50;
    off += fmt::format("{} {} 0\n{} {} 0\n{} {} 0\n", x, y, x + 0.9, y, x, y + 0.9);
  }
  for (int f = 0; f < 2000; ++f) off += fmt::format("3 {} {} {}\n", 3 * f, 3 * f + 1, 3 * f + 2);
  const fs::path mesh = dir / "soup.off", graph = dir / "g.yaml", out = dir / "run";
  std::ofstream(mesh) << off;
  std::ofstream(graph) << "nodes:\n  src: {type: load, params: {path: \"" << mesh.string()
                       << "\"}}\n  lap: {type: laplacian, in: {mesh: src.mesh}}\n";
  const auto start = std::chrono::steady_clock::now();
  CHECK(wait_exit(spawn({ISORING_BINARY, "run", graph.string(), "--out", out.string(), "-q"}, dir / "said.txt")) == 1);
  CHECK(std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count() < 2.0);
  const std::string said = read_text(dir / "said.txt"), log = read_text(out / "run.log");
  CHECK(said.find("soup has 2000 components, as many as the 60 eigenpairs") != std::string::npos);
  CHECK(log.find("2000 components for 2000 faces looks like a triangle soup") != std::string::npos);
}

TEST_CASE("--memory-budget refuses a node's big allocation that would take the whole process past it") {
  const fs::path dir = isoring::testing::fresh_dir("cli-memory-budget");
  const fs::path graph = dir / "g.yaml";
  // The all-pairs map of the 3,842-vertex creature is 56 MiB, well within the node's own 4096 MiB budget.
  std::ofstream(graph) << "nodes:\n  src: {type: load, params: {path: builtin:creature}}\n"
                          "  geo: {type: geodesic, in: {mesh: src.mesh}, params: {mode: all_pairs, radius: 0}}\n";
  CHECK(wait_exit(spawn({ISORING_BINARY, "run", graph.string(), "--out", (dir / "free").string(), "-q"})) == 0);
  // What the process holds before any node runs, as a budget of 1 MiB is refused at the load: sanitizer
  // builds start near 80 MiB, release builds far lower. The budget leaves room for the load, not the map.
  const fs::path probe = dir / "probe.txt";
  CHECK(wait_exit(spawn(
            {ISORING_BINARY, "run", graph.string(), "--out", (dir / "probe").string(), "--memory-budget", "1", "-q"},
            probe)) == 1);
  const std::string probed = read_text(probe);
  const size_t at = probed.find("the process holds ");
  REQUIRE_MESSAGE(at != std::string::npos, probed);
  const long holds = std::stol(probed.substr(at + 18));
  const std::string budget = std::to_string(holds + 30);
  const fs::path said = dir / "said.txt";
  CHECK(wait_exit(spawn({ISORING_BINARY, "run", graph.string(), "--out", (dir / "capped").string(), "--memory-budget",
                         budget, "-q"},
                        said)) == 1);
  CAPTURE(read_text(said));
  CHECK(read_text(said).find("node 'geo' (geodesic): the all_pairs map of creature (3842 vertices) needs about 56 MiB "
                             "and the process holds") != std::string::npos);
  CHECK(read_text(said).find("over --memory-budget " + budget + " MiB") != std::string::npos);
  // The same refusal in a sweep, as the failed point's error.
  std::ofstream(dir / "s.yaml") << read_text(graph) << "sweep:\n  geo.method: [fmm, dijkstra]\n";
  CHECK(wait_exit(spawn({ISORING_BINARY, "sweep", (dir / "s.yaml").string(), "--out", (dir / "sweep").string(),
                         "--memory-budget", budget, "-q"},
                        dir / "sweep.txt")) == 1);
  CHECK(read_text(dir / "sweep" / "results.csv").find("over --memory-budget " + budget + " MiB") != std::string::npos);
}

TEST_CASE("OpenMesh's own messages stay off stderr under -q and go to run.log as the load's warnings") {
  const fs::path dir = isoring::testing::fresh_dir("cli-openmesh-messages");
  const fs::path mesh = dir / "m.obj", graph = dir / "g.yaml", out = dir / "run";
  std::ofstream(mesh) << "mtllib nowhere.mtl\nusemtl skin\nv 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n";
  std::ofstream(graph) << "nodes:\n  src: {type: load, params: {path: \"" << mesh.string() << "\"}}\n";
  CHECK(wait_exit(spawn({ISORING_BINARY, "run", graph.string(), "--out", out.string(), "-q"}, dir / "said.txt")) == 0);
  CHECK(read_text(dir / "said.txt").find("nowhere.mtl") == std::string::npos);
  CHECK(read_text(out / "run.log").find("[src] warning: " + mesh.string() + ": OpenMesh: Warning! Material file") !=
        std::string::npos);
}
