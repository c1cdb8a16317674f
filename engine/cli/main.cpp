// The isoring command line: run, validate, nodes, describe.
// Exit codes: 0 success, 1 a user error (bad file, bad graph, a failed node), 2 bad usage.
#include "engine/cli/bench_descriptor.h"
#include "engine/cli/bench_geodesic.h"
#include "engine/describe.h"
#include "engine/executor.h"
#include "engine/graph_loader.h"
#include "engine/run_folder.h"
#include "engine/suggest.h"

#include <CLI/CLI.hpp>
#include <fmt/format.h>

#include <atomic>
#include <csignal>
#include <iostream>

namespace {

using namespace isoring::engine;

std::atomic<bool> g_stop{false};

extern "C" void on_signal(int) { g_stop.store(true); }

std::string join_command_line(int argc, char** argv) {
  std::string s;
  for (int i = 0; i < argc; ++i) {
    std::string a = argv[i];
    bool quote = a.find_first_of(" \t\"'$") != std::string::npos;
    s += (i ? " " : "") + (quote ? "'" + a + "'" : a);
  }
  return s;
}

void print_metrics(const nlohmann::json& metrics) {
  for (const auto& [key, value] : metrics.items()) {
    if (value.is_object() || value.is_array()) continue;
    if (value.is_number_float())
      std::cout << fmt::format("  {:<22} {:.6g}\n", key, value.get<double>());
    else
      std::cout << fmt::format("  {:<22} {}\n", key, value.dump());
  }
}

int run_graph(const std::string& file, const std::vector<std::string>& overrides, std::string out_dir, int threads,
              bool quiet, const std::string& command_line) {
  Graph graph = load_graph_file(file, overrides);
  RunOptions options;
  options.threads = threads;
  options.run_dir = out_dir.empty() ? default_run_dir(graph.name) : std::filesystem::path(out_dir);
  options.command_line = command_line;
  Log log(!quiet);
  options.log = &log;
  options.stop = &g_stop;
  log.info("isoring: running {} ({} nodes) into {}", file, graph.nodes.size(), options.run_dir.string());
  RunResult result = execute(graph, options);
  if (!result.ok) {
    std::cerr << "isoring: error: " << result.error << "\n";
    std::cerr << "isoring: finished nodes are kept in " << options.run_dir.string() << "\n";
    return 1;
  }
  std::cout << fmt::format("{}: ok in {:.3f} s, results in {}\n", graph.name, result.seconds,
                           options.run_dir.string());
  print_metrics(result.metrics);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);

  CLI::App app{"isoring: intrinsic matching of near-isometric triangle meshes as a dataflow graph"};
  app.require_subcommand(1);
  app.set_version_flag("--version", std::string(ISORING_VERSION));

  std::string graph_file;
  std::vector<std::string> overrides;
  std::string out_dir;
  int threads = 0;
  bool quiet = false;

  auto* run = app.add_subcommand("run", "Run a graph file; results go to a run folder");
  run->add_option("graph", graph_file, "the graph file (YAML)")->required();
  run->add_option("overrides", overrides, "NAME=VALUE for a var, NODE.PARAM=VALUE for a node param");
  run->add_option("--out", out_dir, "the run folder (default runs/GRAPH-DATE-TIME)");
  run->add_option("--threads", threads, "cap the worker threads (0: all cores); results do not depend on it")
      ->check(CLI::Range(0, 1024));
  run->add_flag("--quiet,-q", quiet, "no progress log on stderr");

  auto* validate = app.add_subcommand("validate", "Check a graph file without running it");
  validate->add_option("graph", graph_file, "the graph file (YAML)")->required();
  validate->add_option("overrides", overrides, "NAME=VALUE for a var, NODE.PARAM=VALUE for a node param");

  bool markdown = false;
  auto* nodes = app.add_subcommand("nodes", "List the node types with their ports");
  nodes->add_flag("--markdown", markdown, "print the full reference as Markdown");

  std::string type_name;
  auto* describe = app.add_subcommand("describe", "Show a node type's ports and params");
  describe->add_option("type", type_name, "the node type")->required();

  std::string mesh_path;
  int sources = 5;
  double bench_radius = 0.05;
  auto* bench = app.add_subcommand("bench-geodesic", "Time the geodesic methods on a mesh and compare them to exact");
  bench->add_option("mesh", mesh_path, "the mesh file")->required();
  bench->add_option("--sources", sources, "how many single-source propagations to time")->check(CLI::Range(1, 1000));
  bench->add_option("--radius", bench_radius, "vicinity radius over sqrt(area) for the all-vertices timing")
      ->check(CLI::PositiveNumber);

  std::string target_path, truth_spec;
  int bench_rings = 3;
  auto* bench_desc =
      app.add_subcommand("bench-descriptor", "How well the descriptor repeats across a pair: whole vs partial triangles");
  bench_desc->add_option("source", mesh_path, "source mesh file")->required();
  bench_desc->add_option("target", target_path, "target mesh file")->required();
  bench_desc->add_option("truth", truth_spec, "ground truth: identity, sym:FILE or vts:A.vts,B.vts")->required();
  bench_desc->add_option("--radius", bench_radius, "base radius over sqrt(area)")->check(CLI::PositiveNumber);
  bench_desc->add_option("--rings", bench_rings, "number of rings")->check(CLI::Range(1, 64));

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    int code = app.exit(e);
    return code == 0 ? 0 : 2;
  }

  try {
    if (*run) return run_graph(graph_file, overrides, out_dir, threads, quiet, join_command_line(argc, argv));
    if (*bench_desc) return isoring::cli::bench_descriptor(mesh_path, target_path, truth_spec, bench_radius, bench_rings);
    if (*bench) return isoring::cli::bench_geodesic(mesh_path, sources, bench_radius);
    if (*validate) {
      Graph graph = load_graph_file(graph_file, overrides);
      std::cout << fmt::format("{}: ok, {} nodes\n", graph_file, graph.nodes.size());
      return 0;
    }
    if (*nodes) {
      const Registry& registry = Registry::global();
      std::cout << (markdown ? node_reference_markdown(registry) : list_node_types(registry));
      return 0;
    }
    if (*describe) {
      const NodeType* t = Registry::global().find(type_name);
      if (!t) {
        std::cerr << fmt::format("isoring: error: unknown node type \"{}\"{}; `isoring nodes` lists them\n", type_name,
                                 did_you_mean(type_name, Registry::global().names()));
        return 1;
      }
      std::cout << describe_node_type(*t);
      return 0;
    }
  } catch (const GraphError& e) {
    std::cerr << e.what() << "\n";
    return 1;
  } catch (const std::exception& e) {
    std::cerr << "isoring: error: " << e.what() << "\n";
    return 1;
  }
  return 2;
}
