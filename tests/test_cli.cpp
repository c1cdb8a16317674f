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
  if (signal == SIGINT) CHECK(read_text(out / "report.html").find(std::to_string(before.size()) + " ok") != std::string::npos);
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
    const int code = wait_exit(spawn({ISORING_BINARY, "run", graph.string(), "--out", (dir / "runs").string() + m.name, "-q"}, out));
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
  std::sort(out.begin(), out.end(), [](const fs::path& a, const fs::path& b) {
    return fs::last_write_time(a) < fs::last_write_time(b);
  });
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
    CHECK(wait_exit(spawn({ISORING_BINARY, "run", graph.string(), "--out", out.string(), "--cache", cache.string(), "-q"},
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
