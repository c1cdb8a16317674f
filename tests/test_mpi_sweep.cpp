// Sweeps under mpirun (engine/cli/mpi_sweep.cpp): the rows of -np 2 and -np 3 are those of one process;
// a rank killed mid-sweep, SIGINT and a frozen rank keep every finished row and --resume finishes the
// rest; a shared --cache computes each entry once across the ranks; `run` under mpirun is refused. On
// the procedural pairs, so each takes seconds. Skipped, saying so, when isoring was built without MPI.
// Also the pieces that need no MPI: the batches, the dispatcher and the cache's per-key lock.
#include "engine/key_lock.h"
#include "engine/sweep_batches.h"
#include "tests/node_runner.h"
#include "tests/process.h"

#include <doctest/doctest.h>
#include <fmt/format.h>

#include <csignal>
#include <fstream>
#include <map>
#include <set>
#include <sys/wait.h>
#include <thread>

namespace {

namespace fs = std::filesystem;
using namespace isoring::engine;
using isoring::testing::read_text;

// Two procedural pairs (two groups: nothing expensive is shared across them) x 2 radii x `values` sd1,
// matched on `features` features (30 make a point about 30 ms on one thread, 15 about 3 ms).
std::string pairs_graph(int values, int features = 15) {
  std::string graph = isoring::testing::small_pair_graph_with_vars();
  const std::string from = "max_features: 15", to = "max_features: " + std::to_string(features);
  for (size_t at = 0; (at = graph.find(from, at)) != std::string::npos; at += to.size())
    graph.replace(at, from.size(), to);
  return graph + fmt::format(R"(sweep:
  pairs: {{file: pairs.txt, source: "builtin:{{a}}", target: "builtin:{{b}}", truth: identity, truth_sym: ""}}
  radius: [0.05, 0.06]
  affinity.sd1: {{linspace: [0.05, 0.5, {}]}}
)",
                             values);
}

// A folder with the graph and its pairs file; the sweeps run from inside it.
fs::path sweep_dir(const std::string& name, int values, int features = 15) {
  const fs::path dir = isoring::testing::fresh_dir(name);
  std::ofstream(dir / "sweep.yaml") << pairs_graph(values, features);
  std::ofstream(dir / "pairs.txt") << "creature creature-bent\ncreature-symmetric creature-symmetric-bent\n";
  return dir;
}

// `isoring ARGS` in `dir`, through a shell so the working folder is `dir`.
std::vector<std::string> in_dir(const fs::path& dir, const std::vector<std::string>& command) {
  std::string line = "cd '" + dir.string() + "' && exec";
  for (const auto& a : command) line += " '" + a + "'";
  return {"/bin/sh", "-c", line};
}

#ifdef ISORING_MPIEXEC
std::vector<std::string> mpirun(int ranks, std::vector<std::string> args) {
  std::vector<std::string> command{ISORING_MPIEXEC};
  if (::geteuid() == 0) command.push_back("--allow-run-as-root");  // containers and CI run as root
  for (const char* a : {"--oversubscribe", "-np"}) command.push_back(a);
  command.push_back(std::to_string(ranks));
  command.push_back(ISORING_BINARY);
  command.insert(command.end(), args.begin(), args.end());
  return command;
}
#endif

std::vector<std::string> one_process(std::vector<std::string> args) {
  args.insert(args.begin(), ISORING_BINARY);
  return args;
}

// A row without its timing: what must be the same however many processes ran it.
nlohmann::json untimed(nlohmann::json row) {
  row.erase("seconds");
  row.erase("node_seconds");
  return row;
}

std::map<int, nlohmann::json> rows_by_point(const fs::path& sweep) {
  std::map<int, nlohmann::json> rows;
  for (auto& r : isoring::testing::sweep_rows(sweep)) {
    const int point = r["point"].get<int>();
    CHECK_MESSAGE(rows.emplace(point, untimed(std::move(r))).second, "point " << point << " has two rows");
  }
  return rows;
}

// results.csv without its seconds column.
std::string csv_without_seconds(const fs::path& sweep) {
  std::istringstream in(read_text(sweep / "results.csv"));
  std::string out, line;
  int seconds_column = -1;
  while (std::getline(in, line)) {
    std::vector<std::string> cells;
    std::stringstream s(line);
    for (std::string c; std::getline(s, c, ',');) cells.push_back(c);
    if (seconds_column < 0)
      seconds_column = static_cast<int>(std::find(cells.begin(), cells.end(), "seconds") - cells.begin());
    if (seconds_column < static_cast<int>(cells.size())) cells.erase(cells.begin() + seconds_column);
    for (const auto& c : cells) out += c + ",";
    out += "\n";
  }
  return out;
}

bool skipped_without_mpi() {
#ifdef ISORING_MPIEXEC
  return false;
#else
  MESSAGE("skipped: isoring was built without MPI (ISORING_WITH_MPI; libopenmpi-dev openmpi-bin)");
  return true;
#endif
}

// The pid of the process of `rank` that `mpirun` started, or 0.
pid_t rank_pid(pid_t mpirun, int rank) {
  for (const auto& entry : fs::directory_iterator("/proc")) {
    const std::string name = entry.path().filename().string();
    if (name.find_first_not_of("0123456789") != std::string::npos) continue;
    std::istringstream stat(read_text(entry.path() / "stat"));
    std::string pid, comm, state;
    pid_t parent = 0;
    stat >> pid >> comm >> state >> parent;
    if (parent != mpirun) continue;
    const std::string environ = read_text(entry.path() / "environ");
    if (environ.find(fmt::format("OMPI_COMM_WORLD_RANK={}", rank) + '\0') != std::string::npos)
      return static_cast<pid_t>(std::stoi(name));
  }
  return 0;
}

int lines_with(const fs::path& file, const std::string& text) {
  std::ifstream in(file);
  int n = 0;
  for (std::string l; std::getline(in, l);) n += l.find(text) != std::string::npos;
  return n;
}

// Waits (up to 60 s) until `done` holds or the process ended; whether `done` held.
template <class Done>
bool wait_until(pid_t pid, Done done) {
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(60);
  while (std::chrono::steady_clock::now() < deadline) {
    if (done()) return true;
    int status = 0;
    if (waitpid(pid, &status, WNOHANG) == pid) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  return false;
}

// Waits for `pid` at most `seconds`; its exit code, or -1 after killing it when it did not end.
int wait_at_most(pid_t pid, int seconds) {
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(seconds);
  while (std::chrono::steady_clock::now() < deadline) {
    int status = 0;
    if (waitpid(pid, &status, WNOHANG) == pid) return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  ::kill(pid, SIGKILL);
  isoring::testing::wait_exit(pid);
  return -1;
}

}  // namespace

TEST_CASE("mpi sweep: -np 2 and -np 3 give the rows of one process, and the report lists each rank") {
  if (skipped_without_mpi()) return;
#ifdef ISORING_MPIEXEC
  const fs::path dir = sweep_dir("mpi-same-rows", 6);
  auto ran =
      isoring::testing::run_command(in_dir(dir, one_process({"sweep", "sweep.yaml", "--out", "one", "-q"})), dir);
  REQUIRE_MESSAGE(ran.code == 0, ran.said);
  const auto one = rows_by_point(dir / "one");
  REQUIRE(one.size() == 24);
  for (int ranks : {2, 3}) {
    CAPTURE(ranks);
    const std::string out = fmt::format("np{}", ranks);
    ran = isoring::testing::run_command(in_dir(dir, mpirun(ranks, {"sweep", "sweep.yaml", "--out", out})), dir);
    REQUIRE_MESSAGE(ran.code == 0, ran.said);
    CHECK(rows_by_point(dir / out) == one);
    CHECK(csv_without_seconds(dir / out) == csv_without_seconds(dir / "one"));
    CHECK(read_text(dir / out / "settings.csv") == read_text(dir / "one" / "settings.csv"));
    // Rank 0 reports the ranks and what the split cost in node computations.
    CHECK(ran.said.find(fmt::format("on {} MPI ranks", ranks)) != std::string::npos);
    CHECK(ran.said.find("node computations over " + std::to_string(ranks) + " ranks against") != std::string::npos);
    const std::string report = read_text(dir / out / "report.html");
    for (int r = 0; r < ranks; ++r) CHECK(report.find(fmt::format("<tr><td>rank {}</td>", r)) != std::string::npos);
    CHECK(report.find(fmt::format("<tr><td>rank {}</td>", ranks)) == std::string::npos);
    // Rank 0 alone writes the results; the others keep their own logs.
    CHECK(fs::exists(dir / out / "sweep.rank-1.log"));
  }
#endif
}

TEST_CASE("mpi sweep: a rank killed mid-sweep keeps every finished row, and --resume on 3 ranks finishes the rest") {
  if (skipped_without_mpi()) return;
#ifdef ISORING_MPIEXEC
  const fs::path dir = sweep_dir("mpi-killed-rank", 40, 30);
  const fs::path out = dir / "out";
  const pid_t pid = isoring::testing::spawn(
      in_dir(dir, mpirun(2, {"sweep", "sweep.yaml", "--out", "out", "--threads", "1", "-q"})), dir / "said.txt");
  pid_t worker = 0;
  // Once rank 1 is finishing points of its own (its log names the per-point nodes), it is killed.
  REQUIRE_MESSAGE(wait_until(pid,
                             [&] {
                               if (!worker) worker = rank_pid(pid, 1);
                               return worker && lines_with(out / "sweep.rank-1.log", "[error] error computed") >= 3;
                             }),
                  "the sweep ended before rank 1 could be killed");
  ::kill(worker, SIGKILL);
  const int code = wait_at_most(pid, 30);
  CHECK(code != -1);  // mpirun ends, no rank hangs
  CHECK(code != 0);
  const auto kept = isoring::testing::sweep_rows(out);  // rank 0 writes whole rows: none is torn
  CHECK(kept.size() >= 3);
  CHECK(kept.size() < 160);

  auto ran =
      isoring::testing::run_command(in_dir(dir, mpirun(3, {"sweep", "sweep.yaml", "--resume", "out", "-q"})), dir);
  CHECK_MESSAGE(ran.code == 0, ran.said);
  const auto after = rows_by_point(out);
  CHECK(after.size() == 160);
  for (const auto& row : kept) CHECK(after.at(row["point"].get<int>()) == untimed(row));
  ran = isoring::testing::run_command(in_dir(dir, one_process({"sweep", "sweep.yaml", "--out", "one", "-q"})), dir);
  REQUIRE(ran.code == 0);
  CHECK(after == rows_by_point(dir / "one"));
#endif
}

TEST_CASE("mpi sweep: SIGINT to mpirun stops every rank with the finished rows kept, and one process resumes it") {
  if (skipped_without_mpi()) return;
#ifdef ISORING_MPIEXEC
  const fs::path dir = sweep_dir("mpi-sigint", 40, 30);
  const fs::path out = dir / "out";
  const pid_t pid = isoring::testing::spawn(
      in_dir(dir, mpirun(2, {"sweep", "sweep.yaml", "--out", "out", "--threads", "1", "-q"})), dir / "said.txt");
  REQUIRE_MESSAGE(wait_until(pid, [&] { return isoring::testing::sweep_rows(out).size() >= 20; }),
                  "the sweep ended before it could be stopped");
  ::kill(pid, SIGINT);
  const int code = wait_at_most(pid, 30);
  CHECK(code != -1);
  CHECK(code != 0);
  const auto kept = isoring::testing::sweep_rows(out);
  CHECK(kept.size() < 160);
  const auto ran =
      isoring::testing::run_command(in_dir(dir, one_process({"sweep", "sweep.yaml", "--resume", "out", "-q"})), dir);
  CHECK_MESSAGE(ran.code == 0, ran.said);
  const auto after = rows_by_point(out);
  CHECK(after.size() == 160);
  for (const auto& row : kept) CHECK(after.at(row["point"].get<int>()) == untimed(row));
#endif
}

TEST_CASE("mpi sweep: a rank that stops answering is taken for dead and its points go to the others") {
  if (skipped_without_mpi()) return;
#ifdef ISORING_MPIEXEC
  const fs::path dir = sweep_dir("mpi-frozen-rank", 40, 30);
  const fs::path out = dir / "out";
  const pid_t pid = isoring::testing::spawn(
      in_dir(dir, mpirun(2, {"sweep", "sweep.yaml", "--out", "out", "--threads", "1", "--rank-timeout", "2"})),
      dir / "said.txt");
  pid_t worker = 0;
  REQUIRE_MESSAGE(wait_until(pid,
                             [&] {
                               if (!worker) worker = rank_pid(pid, 1);
                               return worker && lines_with(out / "sweep.rank-1.log", "[error] error computed") >= 3;
                             }),
                  "the sweep ended before rank 1 could be frozen");
  ::kill(worker, SIGSTOP);  // alive but silent: mpirun sees nothing wrong, only the heartbeats stop
  const int code = wait_at_most(pid, 60);
  ::kill(worker, SIGKILL);
  CHECK(code != -1);
  const std::string said = read_text(dir / "said.txt");
  CHECK(said.find("rank 1 (") != std::string::npos);
  CHECK(said.find("taking it for dead") != std::string::npos);
  // Rank 0 ran what rank 1 had not finished: every point has its row.
  CHECK(rows_by_point(out).size() == 160);
#endif
}

TEST_CASE("mpi sweep: ranks sharing a --cache folder compute each geodesic once, waiting for each other") {
  if (skipped_without_mpi()) return;
#ifdef ISORING_MPIEXEC
  const fs::path dir = sweep_dir("mpi-shared-cache", 6);
  const auto ran = isoring::testing::run_command(
      in_dir(dir, mpirun(3, {"sweep", "sweep.yaml", "--out", "out", "--cache", "cache", "--verbose"})), dir);
  REQUIRE_MESSAGE(ran.code == 0, ran.said);
  // 2 pairs: 4 meshes, one geodesic node each; over every rank's log, each computed once.
  int computed = 0;
  for (const char* log : {"sweep.log", "sweep.rank-1.log", "sweep.rank-2.log"})
    computed += lines_with(dir / "out" / log, "geodesic computed in");
  CHECK(computed == 4);
  int geodesic_entries = 0;
  for (const auto& f : fs::directory_iterator(dir / "cache")) {
    const std::string name = f.path().filename().string();
    CHECK_MESSAGE(name.size() == 36, name << " is left in the cache folder");  // no lock or temporary file
    // The first line of an entry names its node type: "isoring-cache 2 geodesic 1 KEY".
    std::ifstream entry(f.path());
    std::string head;
    std::getline(entry, head);
    geodesic_entries += head.rfind("isoring-cache 2 geodesic ", 0) == 0;
  }
  CHECK(geodesic_entries == 4);
#endif
}

TEST_CASE("mpi sweep: under mpirun, run is refused at once, and a bad sweep or a dry run releases every rank") {
  if (skipped_without_mpi()) return;
#ifdef ISORING_MPIEXEC
  const fs::path dir = sweep_dir("mpi-refused", 2);
  auto ran = isoring::testing::run_command(in_dir(dir, mpirun(2, {"run", "sweep.yaml", "--out", "r"})), dir);
  CHECK(ran.code == 2);
  CHECK(ran.said.find("only `isoring sweep` spreads over MPI processes") != std::string::npos);
  CHECK(ran.seconds < 30);
  // A sweep rank 0 refuses (a misspelled axis) lets the other ranks go: no rank waits for points.
  ran = isoring::testing::run_command(in_dir(dir, mpirun(3, {"sweep", "sweep.yaml", "radiu=[1, 2]", "--out", "bad"})),
                                      dir);
  CHECK(ran.code == 1);
  CHECK(ran.said.find("radiu") != std::string::npos);
  CHECK(ran.seconds < 30);
  ran = isoring::testing::run_command(in_dir(dir, mpirun(2, {"sweep", "sweep.yaml", "--dry-run"})), dir);
  CHECK(ran.code == 0);
#endif
}

TEST_CASE("sweep batches: points sharing a geodesic are one group, cut into consecutive batches") {
  const fs::path dir = sweep_dir("batches", 6);
  const fs::path here = fs::current_path();
  fs::current_path(dir);  // the pairs file is relative
  const SweepPlan plan = plan_sweep_text(pairs_graph(6), "sweep.yaml", {});
  fs::current_path(here);
  REQUIRE(plan.points.size() == 24);
  std::vector<int> todo(24);
  for (int i = 0; i < 24; ++i) todo[i] = i;
  SweepOptions options;
  const auto batches = plan_batches(plan, todo, options, 2);
  // Two pairs, two groups of 12; about 4 batches a rank: batches of 3.
  std::set<int> seen;
  for (const auto& b : batches) {
    CHECK(b.group == (b.points.front() < 12 ? 0 : 1));
    CHECK(b.points.size() == 3);
    for (size_t i = 1; i < b.points.size(); ++i) CHECK(b.points[i] == b.points[i - 1] + 1);
    for (int p : b.points) CHECK(seen.insert(p).second);
  }
  CHECK(seen.size() == 24);
  // Without the cache nothing is shared: 24 groups.
  options.cache = false;
  CHECK(plan_batches(plan, todo, options, 2).back().group == 23);

  // The dispatcher keeps a rank on its group, starts idle ranks on a fresh one, and takes batches back.
  BatchDispatcher d(batches, 2);
  CHECK(d.next(0)->group == 0);
  CHECK(d.next(1)->group == 1);
  CHECK(d.next(0)->group == 0);
  auto given = d.next(1);
  CHECK(given->group == 1);
  d.give_back(*given);
  CHECK(d.next(1)->points == given->points);
  int left = d.left();
  CHECK(left == 8 - 4);
  while (d.next(0)) --left;
  CHECK(left == 0);
  CHECK_FALSE(d.next(1).has_value());
}

TEST_CASE(
    "the cache's key lock: a second holder waits for the first, and a lock left by a killed process holds nobody") {
  const fs::path dir = isoring::testing::fresh_dir("key-lock");
  const fs::path path = dir / "0123.lock";
  std::atomic<bool> second_held{false};
  std::string holder;
  {
    auto first = KeyLock::acquire(path, nullptr);
    REQUIRE(first.has_value());
    std::thread second([&] {
      auto lock = KeyLock::acquire(path, nullptr, [&](const std::string& h) { holder = h; });
      second_held = lock.has_value();
    });
    std::this_thread::sleep_for(std::chrono::milliseconds(200));
    CHECK_FALSE(second_held.load());
    first.reset();
    second.join();
  }
  CHECK(second_held.load());
  CHECK(holder.find(std::to_string(::getpid())) != std::string::npos);  // the waiter was told who holds it
  CHECK_FALSE(fs::exists(path));                                        // the holder removes it

  // A stop request ends the wait.
  auto held = KeyLock::acquire(path, nullptr);
  std::atomic<bool> stop{true};
  CHECK_FALSE(KeyLock::acquire(path, &stop).has_value());
  held.reset();

  // A child takes the lock and is killed holding it: the file stays, the lock does not.
  const pid_t child = ::fork();
  if (child == 0) {
    auto lock = KeyLock::acquire(path, nullptr);
    ::pause();
    std::_Exit(0);
  }
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(10);
  while (!fs::exists(path) && std::chrono::steady_clock::now() < deadline)
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  std::this_thread::sleep_for(std::chrono::milliseconds(100));
  ::kill(child, SIGKILL);
  isoring::testing::wait_exit(child);
  CHECK(fs::exists(path));
  const auto start = std::chrono::steady_clock::now();
  CHECK(KeyLock::acquire(path, nullptr).has_value());
  CHECK(std::chrono::steady_clock::now() - start < std::chrono::seconds(2));
}
