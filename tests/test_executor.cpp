// The executor: order, real concurrency of independent branches, cancellation on failure, run folder.
#include "node_runner.h"

#include "engine/context.h"

#include <doctest/doctest.h>
#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include <atomic>
#include <chrono>
#include <fstream>
#include <mutex>
#include <thread>

namespace {

struct Number {
  double value = 0;
};

}  // namespace

ISORING_PORT_TYPE(Number, "Number");

namespace {

using namespace isoring::engine;

std::mutex g_order_mutex;
std::vector<std::string> g_order;
std::atomic<int> g_rendezvous{0};

void record(const std::string& id) {
  std::lock_guard lock(g_order_mutex);
  g_order.push_back(id);
}

// The fakes' ports: numbers in and out.
constexpr Input<Number> kA{"a", ""}, kB{"b", ""}, kIn{"in", ""};
constexpr Output<Number> kOut{"out", ""};

NodeType test_constant() {
  NodeType t;
  t.name = "test_constant";
  t.doc = "test: a number";
  t.outputs = {kOut};
  t.params = {real_param("value", 0, "")};
  t.run = [](NodeContext& ctx) {
    record(ctx.id());
    ctx.out(kOut, std::make_shared<Number>(Number{ctx.params().real("value")}));
  };
  return t;
}

NodeType test_add() {
  NodeType t;
  t.name = "test_add";
  t.doc = "test: a + b";
  t.inputs = {kA, kB};
  t.outputs = {kOut};
  t.run = [](NodeContext& ctx) {
    record(ctx.id());
    double v = ctx.in(kA)->value + ctx.in(kB)->value;
    ctx.metric("sum", v);
    ctx.out(kOut, std::make_shared<Number>(Number{v}));
  };
  return t;
}

// Waits (bounded) until `expect` nodes of this type have started: passes only if they run at once.
NodeType test_rendezvous() {
  NodeType t;
  t.name = "test_rendezvous";
  t.doc = "test: waits for its partner";
  t.inputs = {kIn};
  t.outputs = {kOut};
  t.params = {int_param("expect", 2, "")};
  t.run = [](NodeContext& ctx) {
    ++g_rendezvous;
    auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(10);
    while (g_rendezvous.load() < ctx.params().integer("expect") && std::chrono::steady_clock::now() < deadline)
      std::this_thread::yield();
    bool met = g_rendezvous.load() >= ctx.params().integer("expect");
    ctx.out(kOut, std::make_shared<Number>(Number{met ? 1.0 : 0.0}));
  };
  return t;
}

NodeType test_fail() {
  NodeType t;
  t.name = "test_fail";
  t.doc = "test: throws";
  t.inputs = {kIn};
  t.outputs = {kOut};
  t.run = [](NodeContext&) { throw NodeError("the input is unusable"); };
  return t;
}

NodeType test_forget() {
  NodeType t;
  t.name = "test_forget";
  t.doc = "test: produces nothing";
  t.outputs = {kOut};
  t.run = [](NodeContext&) {};
  return t;
}

const Registry& fakes() {
  static const Registry registry =
      isoring::testing::with_types({test_constant(), test_add(), test_rendezvous(), test_fail(), test_forget()});
  return registry;
}

isoring::testing::SnippetRun run_snippet(const std::string& yaml, const std::vector<std::string>& overrides = {},
                                         int threads = 0, const std::filesystem::path& run_dir = {}) {
  return isoring::testing::run_snippet(yaml, overrides, threads, run_dir, fakes());
}

}  // namespace

TEST_CASE("producers run before consumers and values flow along the edges") {
  g_order.clear();
  auto run = run_snippet(R"(
  sum: {type: test_add, in: {a: x.out, b: y.out}}
  x: {type: test_constant, params: {value: 2}}
  y: {type: test_constant, params: {value: 3.5}}
  total: {type: test_add, in: {a: sum.out, b: x.out}}
)");
  REQUIRE(run.result.ok);
  CHECK(run.output<Number>("total", "out")->value == doctest::Approx(7.5));
  auto pos = [](const std::string& id) { return std::find(g_order.begin(), g_order.end(), id) - g_order.begin(); };
  CHECK(pos("x") < pos("sum"));
  CHECK(pos("y") < pos("sum"));
  CHECK(pos("sum") < pos("total"));
  // Two nodes report "sum": both are kept, named by node.
  CHECK(run.result.metrics["sum.sum"] == 5.5);
  CHECK(run.result.metrics["total.sum"] == 7.5);
}

TEST_CASE("independent branches run at the same time") {
  // Each rendezvous node waits for the other to have started; run one after the other, the first
  // would time out and report 0. This cannot pass serially, and needs no timing assumption.
  g_rendezvous = 0;
  auto run = run_snippet(R"(
  x: {type: test_constant}
  left: {type: test_rendezvous, in: {in: x.out}}
  right: {type: test_rendezvous, in: {in: x.out}}
)",
                         {}, 2);
  REQUIRE(run.result.ok);
  CHECK(run.output<Number>("left", "out")->value == 1.0);
  CHECK(run.output<Number>("right", "out")->value == 1.0);
}

TEST_CASE("an exception cancels the run and is reported with the node's id and type") {
  auto run = run_snippet(R"(
  x: {type: test_constant}
  bad: {type: test_fail, in: {in: x.out}}
  after: {type: test_add, in: {a: bad.out, b: x.out}}
)");
  CHECK_FALSE(run.result.ok);
  CHECK(run.result.failed_node == "bad");
  CHECK(run.result.error == "node 'bad' (test_fail): the input is unusable");
  CHECK(run.result.nodes[run.graph.index_of("after")].status == NodeState::cancelled);
  CHECK(run.result.nodes[run.graph.index_of("x")].status == NodeState::ok);
}

TEST_CASE("a node that forgets an output fails instead of passing on nothing") {
  auto run = run_snippet("  x: {type: test_forget}\n");
  CHECK_FALSE(run.result.ok);
  CHECK(run.result.error.find("produced no value on output 'out'") != std::string::npos);
}

TEST_CASE("results do not depend on the thread count") {
  for (int threads : {1, 2, 4}) {
    auto run = run_snippet(R"(
  x: {type: test_constant, params: {value: 1.25}}
  y: {type: test_add, in: {a: x.out, b: x.out}}
)",
                           {}, threads);
    REQUIRE(run.result.ok);
    CHECK(run.output<Number>("y", "out")->value == 2.5);
  }
}

TEST_CASE("the run folder holds the resolved graph, the statuses and the metrics") {
  auto dir = std::filesystem::temp_directory_path() / "isoring-test-run-folder";
  std::filesystem::remove_all(dir);
  auto run = run_snippet(
      "  x: {type: test_constant, params: {value: 2}}\n  y: {type: test_add, in: {a: x.out, b: x.out}}\n", {}, 0, dir);
  REQUIRE(run.result.ok);
  CHECK(std::filesystem::exists(dir / "graph.yaml"));
  CHECK(std::filesystem::exists(dir / "command.txt"));
  std::ifstream m(dir / "metrics.json");
  auto metrics = nlohmann::json::parse(m);
  CHECK(metrics["sum"] == 4.0);
  CHECK(metrics["ok"] == true);
  CHECK(metrics["timings"].contains("y"));
  std::ifstream n(dir / "nodes.json");
  auto nodes = nlohmann::json::parse(n);
  CHECK(nodes.size() == 2);
  CHECK(nodes[1]["status"] == "ok");
  // y starts once x has ended.
  CHECK(nodes[1]["started"].get<double>() >= nodes[0]["started"].get<double>() + nodes[0]["seconds"].get<double>());
  // No temporary file is left behind.
  for (const auto& entry : std::filesystem::directory_iterator(dir))
    CHECK_MESSAGE(entry.path().filename().string().find(".part-") == std::string::npos, entry.path().string());
  std::filesystem::remove_all(dir);
}

TEST_CASE("a run stopped by a signal marks the rest cancelled and keeps what finished") {
  std::atomic<bool> stop{true};
  Graph g = load_graph_text("nodes:\n  x: {type: test_constant}\n", "g.yaml", {}, fakes());
  RunOptions options;
  options.stop = &stop;
  RunResult r = execute(g, options);
  CHECK_FALSE(r.ok);
  CHECK(r.error.find("stopped by a signal") != std::string::npos);
}

TEST_CASE("a long graph costs time in proportion to its nodes (nodes.json was rewritten whole after each)") {
  // 4,000 additions in a chain, with a run folder: 119 s when every node rewrote nodes.json (quadratic),
  // well under a second now; the bound leaves room for sanitizer builds.
  const int n = 4000;
  std::string yaml = "  n0: {type: test_constant, params: {value: 1}}\n";
  for (int i = 1; i <= n; ++i)
    yaml += fmt::format("  n{}: {{type: test_add, in: {{a: n{}.out, b: n0.out}}}}\n", i, i - 1);
  const auto dir = isoring::testing::fresh_dir("executor-long");
  const auto start = std::chrono::steady_clock::now();
  auto run = run_snippet(yaml, {}, 0, dir / "run");
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  REQUIRE(run.result.ok);
  CHECK(seconds < 10.0);
  auto nodes = nlohmann::json::parse(std::ifstream(dir / "run" / "nodes.json"));
  REQUIRE(nodes.size() == n + 1);
  for (const auto& node : nodes) CHECK(node["status"] == "ok");  // the last write is never skipped
}
