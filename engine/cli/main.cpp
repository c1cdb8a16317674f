// The isoring command line: run, sweep, validate, resolve, compare, nodes, describe and the benchmarks.
// Exit codes: 0 success, 1 a user error (bad file, bad graph, a failed node), 2 bad usage.
#include "engine/cli/bench_descriptor.h"
#include "engine/cli/bench_geodesic.h"
#include "engine/cli/mpi_sweep.h"
#include "engine/cli/process_memory.h"
#include "reports/compare.h"
#include "engine/describe.h"
#include "engine/disk_cache.h"
#include "engine/executor.h"
#include "engine/graph_loader.h"
#include "engine/input_check.h"
#include "engine/json_dump.h"
#include "engine/run_folder.h"
#include "engine/suggest.h"
#include "engine/sweep.h"

#include <CLI/CLI.hpp>
#include <fmt/format.h>
#include <fmt/ranges.h>
#include <yaml-cpp/yaml.h>

#include <atomic>
#include <csignal>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <memory>
#include <optional>
#include <time.h>
#include <unistd.h>

namespace {

using namespace isoring::engine;

std::atomic<bool> g_stop{false};

// The first SIGINT/SIGTERM asks a run or sweep to stop cleanly (nodes poll the flag); a second one, or
// one outside a run, ends the process at once with exit code 128 + the signal (130 for Ctrl-C), so
// nothing can make isoring ignore a stop. A second signal within kRepeatWindow of the first is taken
// as the same request: timeout(1) sends SIGTERM to its child and again to the process group, and a
// held-down Ctrl-C repeats, and either would otherwise cut the folder's bookkeeping (nodes.json,
// metrics.json, report.html) short.
std::atomic<bool> g_stoppable{false};
std::atomic<long long> g_first_signal_ns{0};
constexpr long long kRepeatWindowNs = 1'000'000'000;

long long monotonic_ns() {
  timespec t{};
  ::clock_gettime(CLOCK_MONOTONIC, &t);  // async-signal-safe
  return static_cast<long long>(t.tv_sec) * 1'000'000'000 + t.tv_nsec;
}

extern "C" void on_signal(int signal) {
  if (!g_stoppable.load()) std::_Exit(128 + signal);
  const long long now = monotonic_ns();
  // One compare-exchange (lock-free, so safe here) decides which signal was first, even when a second
  // one interrupts this handler.
  long long first = 0;
  if (g_first_signal_ns.compare_exchange_strong(first, now)) {
    g_stop.store(true);
    return;
  }
  if (now - first < kRepeatWindowNs) return;
  std::_Exit(128 + signal);
}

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
      std::cout << fmt::format("  {:<22} {}\n", key, dump_json(value));
  }
}

double g_cache_max_mib = 0;  // --cache-max-mib of run and sweep
bool g_cache_all = false;    // --cache-all of run and sweep

std::unique_ptr<DiskCache> open_cache(const std::string& dir) {
  return dir.empty() ? nullptr
                     : std::make_unique<DiskCache>(dir, static_cast<std::uintmax_t>(g_cache_max_mib * 1024 * 1024),
                                                   g_cache_all);
}

// `isoring cache DIR`: what the cache holds; --max-mib trims it, --clear empties it.
int cache_command(const std::string& dir, bool clear, double max_mib) {
  std::error_code ec;
  if (!std::filesystem::is_directory(dir, ec)) throw std::runtime_error(dir + ": no such cache folder");
  const DiskCache cache(dir);
  int removed = 0;
  if (clear)
    removed = cache.clear();
  else if (max_mib >= 0)
    removed = cache.prune(static_cast<std::uintmax_t>(max_mib * 1024 * 1024));
  const DiskCache::Usage u = cache.usage();
  std::cout << fmt::format("{}: {} entr{}, {:.1f} MiB{}\n", dir, u.entries, u.entries == 1 ? "y" : "ies",
                           u.bytes / (1024.0 * 1024.0), removed ? fmt::format(" ({} removed)", removed) : "");
  return 0;
}

// Whether the graph file has a top-level `sweep:` key (the file has been validated already).
bool has_sweep_block(const std::string& file) {
  try {
    const YAML::Node root = YAML::Load(read_graph_file(file));
    return root.IsMap() && root["sweep"] && !root["sweep"].IsNull();
  } catch (const std::exception&) {
    return false;
  }
}

// `run` takes one value per name; a list or a range is a sweep's axis.
void refuse_axes(const std::string& file, const std::vector<std::string>& overrides) {
  for (const auto& o : overrides) {
    const size_t eq = o.find('=');
    if (eq == std::string::npos || eq + 1 >= o.size() || (o[eq + 1] != '[' && o[eq + 1] != '{')) continue;
    throw GraphError(SourceLocation{"command line", 0, 0}, o.substr(0, eq),
                     fmt::format("{} is a list or range of values, and `run` runs one; `isoring sweep {} '{}'` runs "
                                 "one point per value",
                                 o.substr(eq + 1), file, o));
  }
}

int run_graph(const std::string& file, const std::vector<std::string>& overrides, std::string out_dir, int threads,
              bool quiet, const std::string& cache_dir, double memory_budget, const std::string& command_line) {
  refuse_axes(file, overrides);
  Graph graph = load_graph_file(file, overrides);
  check_inputs(graph);
  auto cache = open_cache(cache_dir);
  RunOptions options;
  options.cache = cache.get();
  options.memory_budget_mib = memory_budget;
  options.threads = threads;
  options.run_dir = out_dir.empty() ? default_run_dir(graph.name) : std::filesystem::path(out_dir);
  options.command_line = command_line;
  Log log(!quiet);
  options.log = &log;
  options.stop = &g_stop;
  log.info("isoring: running {} ({} nodes) into {}", file, graph.nodes.size(), options.run_dir.string());
  if (has_sweep_block(file))
    log.info(
        "isoring: {} has a sweep: block, which run ignores (it runs the vars' defaults); `isoring sweep {}` runs "
        "its points",
        file, file);
  g_stoppable = true;
  RunResult result = execute(graph, options);
  g_stoppable = false;
  if (!result.ok) {
    std::cerr << "isoring: error: " << result.error << "\n";
    std::cerr << "isoring: finished nodes are kept in " << options.run_dir.string() << "\n";
    return 1;
  }
  std::cout << fmt::format("{}: ok in {:.3f} s, results in {}\n", graph.name, result.seconds, options.run_dir.string());
  print_metrics(result.metrics);
  return 0;
}

struct SweepArgs {
  std::vector<std::string> arguments;
  std::string out_dir, resume_dir, cache_dir;
  std::string metric, cross;  // what the report shows
  int threads = 0;
  double memory_budget = 0;
  double progress_every = 10;
  bool fail_fast = false, no_cache = false, quiet = false, verbose = false, force = false, dry_run = false;
  bool point_folders = false;
  double rank_timeout = 60;  // an MPI sweep: seconds of silence after which a rank is taken for dead
};

// The options every rank of a sweep takes from the command line (rank 0 adds the folder and arguments).
SweepOptions sweep_options(const SweepArgs& args, const DiskCache* cache, Log* log) {
  SweepOptions options;
  options.resume = !args.resume_dir.empty();
  options.force = args.force;
  options.threads = args.threads;
  options.fail_fast = args.fail_fast;
  options.cache = !args.no_cache;
  options.point_folders = args.point_folders;
  options.disk = cache;
  options.memory_budget_mib = args.memory_budget;
  options.stop = &g_stop;
  options.log = log;
  return options;
}

#if ISORING_HAVE_MPI
using isoring::cli::MpiWorld;
#else
struct MpiWorld {  // no MPI in this build: a sweep is always one process
  int size() const { return 1; }
};
#endif

// "rank 0 (host-a): 120 points in 3 batches, 45.2 s, 310 computations; ..."
std::string rank_lines(const SweepSummary& s) {
  std::string text;
  for (const auto& r : s.ranks)
    text += fmt::format("isoring:   rank {} ({}): {} points in {} batch{}, {:.1f} s busy, {} node computations\n",
                        r.rank, r.host.empty() ? "never ready" : r.host, r.points, r.batches,
                        r.batches == 1 ? "" : "es", r.seconds, r.computed);
  const int extra = s.computed - s.one_process_computations;
  text += fmt::format("isoring:   {} node computations over {} ranks against {} in one process ({:+d}, {:+.1f}%)\n",
                      s.computed, s.ranks.size(), s.one_process_computations, extra,
                      s.one_process_computations ? 100.0 * extra / s.one_process_computations : 0.0);
  return text;
}

// What --dry-run prints: each point's index, id and the overrides that `isoring run` would take.
void print_points(const SweepPlan& plan) {
  std::cout << fmt::format("{}: {} point{}\n", plan.file, plan.points.size(), plan.points.size() == 1 ? "" : "s");
  for (const auto& p : plan.points) {
    std::string overrides;
    for (const auto& o : p.overrides)
      overrides += " " + (o.find_first_of(" \t\"'$") == std::string::npos ? o : "'" + o + "'");
    std::cout << fmt::format("  {:>4}  {}\n        isoring run {}{}\n", p.index, p.id.empty() ? "(no axes)" : p.id,
                             plan.file, overrides);
  }
}

// `--resume DIR` alone takes the arguments the sweep was started with.
void take_recorded_arguments(SweepArgs& args) {
  if (!args.resume_dir.empty() && args.arguments.empty()) {
    const auto recorded = std::filesystem::path(args.resume_dir) / "sweep.json";
    std::error_code ec;
    std::ifstream in;
    if (std::filesystem::is_regular_file(recorded, ec)) in.open(recorded);  // never a FIFO: it would block
    if (in) {
      try {
        args.arguments = nlohmann::json::parse(in).value("arguments", std::vector<std::string>());
      } catch (const nlohmann::json::exception&) {
      }
    }
  }
}

int run_sweep_command(const std::string& file, SweepArgs args, const std::string& command_line, MpiWorld* world) {
  take_recorded_arguments(args);
  SweepPlan plan = plan_sweep(file, args.arguments);
  check_inputs(plan);
  SweepReportChoices report;
  report.metric = args.metric;
  if (!args.cross.empty()) {
    const size_t comma = args.cross.find(',');
    report.cross_rows = args.cross.substr(0, comma);
    report.cross_columns = comma == std::string::npos ? "" : args.cross.substr(comma + 1);
    std::vector<std::string> names;
    for (const auto& a : plan.axes) names.push_back(a.name);
    for (const auto& axis : {report.cross_rows, report.cross_columns})
      if (std::find(names.begin(), names.end(), axis) == names.end() || report.cross_rows == report.cross_columns)
        throw std::runtime_error(fmt::format("--cross {}: give two different axes of the sweep as A,B ({}){}",
                                             args.cross, fmt::join(names, ", "), did_you_mean(axis, names)));
  }
  if (args.dry_run) {
    print_points(plan);
    return 0;
  }
  auto cache = open_cache(args.cache_dir);
  Log log(args.verbose);
  SweepOptions options = sweep_options(args, cache.get(), &log);
  options.out_dir = options.resume ? std::filesystem::path(args.resume_dir)
                    : args.out_dir.empty()
                        ? default_run_dir("sweep-" + (plan.points.empty() ? "" : plan.points[0].graph.name))
                        : std::filesystem::path(args.out_dir);
  options.command_line = command_line;
  options.arguments = args.arguments;
  options.report = report;
  const bool terminal = ::isatty(STDERR_FILENO);
  options.progress = !args.quiet && terminal;
  options.progress_every = args.quiet || terminal ? 0 : args.progress_every;
  const int ranks = world ? world->size() : 1;
  if (!args.quiet)
    std::cerr << fmt::format("isoring: sweeping {} over {} points into {}{}\n", file, plan.points.size(),
                             options.out_dir.string(), ranks > 1 ? fmt::format(" on {} MPI ranks", ranks) : "");
  g_stoppable = true;
#if ISORING_HAVE_MPI
  SweepSummary s =
      ranks > 1 ? isoring::cli::run_sweep_on_ranks(*world, plan, options, args.rank_timeout) : run_sweep(plan, options);
#else
  SweepSummary s = run_sweep(plan, options);
#endif
  g_stoppable = false;
  const std::string retried = s.retried ? fmt::format(" ({} failed before, run again)", s.retried) : "";
  std::cout << fmt::format(
      "{}: {} points: {} ok, {} failed{}, {} finished before, {} unfinished in {:.2f} s "
      "({} node computations, {} shared); results in {}\n",
      file, s.points, s.ok, s.failed, retried, s.resumed, s.unfinished, s.seconds, s.computed, s.reused,
      (options.out_dir / "results.csv").string());
  if (!s.ranks.empty() && !args.quiet) std::cerr << rank_lines(s);
  if (!s.first_error.empty()) std::cerr << "isoring: first failure: " << s.first_error << "\n";
  if (s.unfinished > 0)
    std::cerr << fmt::format("isoring: stopped; finish it with: isoring sweep {} --resume {}\n", file,
                             options.out_dir.string());
  else if (s.failed > 0)
    std::cerr << fmt::format(
        "isoring: {} point{} failed; once the cause is fixed, `isoring sweep {} --resume {}` runs "
        "them again\n",
        s.failed, s.failed == 1 ? "" : "s", file, options.out_dir.string());
  return s.failed == 0 && s.unfinished == 0 ? 0 : 1;
}

}  // namespace

int main(int argc, char** argv) {
  isoring::cli::use_huge_pages(argv);
  isoring::cli::keep_freed_memory();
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
  std::string cache_dir;
  run->add_option("--cache", cache_dir,
                  "keep node outputs (meshes decimated, geodesics, descriptors, features, bases, scores, maps, "
                  "errors) in this folder and reuse them");
  const char* cache_max_help =
      "bound the --cache folder: past this many MiB the least recently used entries are "
      "removed (0: no bound)";
  run->add_option("--cache-max-mib", g_cache_max_mib, cache_max_help)->check(CLI::NonNegativeNumber);
  const char* cache_all_help =
      "also keep the affinity matrices in the --cache folder, which are bigger on disk than "
      "they are slow to compute";
  run->add_flag("--cache-all", g_cache_all, cache_all_help);
  double memory_budget = 0;
  const char* budget_help =
      "refuse, before allocating, any node's big allocation (a mesh, geodesics, a basis, an "
      "affinity matrix) that would take the process past this many MiB (0: no limit)";
  run->add_option("--memory-budget", memory_budget, budget_help)->check(CLI::NonNegativeNumber);

  SweepArgs sweep_args;
  auto* sweep = app.add_subcommand("sweep",
                                   "Run a graph over the cartesian product of its sweep block and the "
                                   "command line's axes; one row per point in results.csv");
  sweep->add_option("graph", graph_file, "the graph file (YAML)")->required();
  sweep->add_option("arguments", sweep_args.arguments,
                    "NAME=VALUE pins a value; NAME=[a,b,...] or NAME={linspace: [a,b,n]} adds an axis; pairs=FILE "
                    "sweeps over a pairs list of meshes beside it, pairs='{file: FILE, dir: FOLDER}' over meshes in "
                    "FOLDER (docs/sweeps.md)");
  sweep->add_option("--out", sweep_args.out_dir, "the sweep folder (default runs/sweep-GRAPH-DATE-TIME)");
  sweep->add_option("--resume", sweep_args.resume_dir,
                    "continue the sweep in this folder: finished points are skipped, failed ones run again; refused "
                    "when the graph file or an input file changed since it started");
  sweep->add_flag("--force", sweep_args.force, "discard the results the folder holds and start the sweep again");
  sweep->add_flag("--dry-run", sweep_args.dry_run, "check the sweep and list its points, running nothing");
  sweep
      ->add_option("--progress-every", sweep_args.progress_every,
                   "seconds between progress lines when stderr is not a terminal (default 10; 0: none)")
      ->check(CLI::NonNegativeNumber);
  sweep->add_option("--threads", sweep_args.threads, "cap the worker threads (0: all cores)")
      ->check(CLI::Range(0, 1024));
  sweep->add_flag("--fail-fast", sweep_args.fail_fast, "stop at the first failing point");
  sweep->add_flag("--no-cache", sweep_args.no_cache, "compute every node for every point");
  sweep->add_flag("--point-folders", sweep_args.point_folders,
                  "give each point a folder, points/NNNN/, for the files its export and picture nodes write");
  sweep->add_option("--cache", sweep_args.cache_dir, "also keep expensive node outputs in this folder across runs");
  sweep->add_option("--cache-max-mib", g_cache_max_mib, cache_max_help)->check(CLI::NonNegativeNumber);
  sweep->add_flag("--cache-all", g_cache_all, cache_all_help);
  sweep->add_option("--memory-budget", sweep_args.memory_budget, budget_help)->check(CLI::NonNegativeNumber);
  sweep->add_flag("--quiet,-q", sweep_args.quiet, "no progress line");
  sweep->add_option("--metric", sweep_args.metric,
                    "the metric report.html plots and settings.csv aggregates (default best_error)");
  sweep->add_option("--cross", sweep_args.cross,
                    "A,B: the two axes report.html crosses (default the first two other than pairs)");
  sweep->add_flag("--verbose,-v", sweep_args.verbose, "print each computation and why it ran (always in sweep.log)");
  sweep
      ->add_option("--rank-timeout", sweep_args.rank_timeout,
                   "under mpirun: seconds a rank may stay silent before it is taken for dead and its points go to "
                   "the others (default 60)")
      ->check(CLI::PositiveNumber);

  auto* validate = app.add_subcommand("validate", "Check a graph file, and its sweep block, without running it");
  validate->add_option("graph", graph_file, "the graph file (YAML)")->required();
  validate->add_option("overrides", overrides, "NAME=VALUE for a var, NODE.PARAM=VALUE for a node param");

  bool markdown = false;
  auto* resolve = app.add_subcommand("resolve",
                                     "Print the graph as it would run: every var and override applied, "
                                     "every param with its value");
  resolve->add_option("graph", graph_file, "the graph file (YAML)")->required();
  resolve->add_option("overrides", overrides, "NAME=VALUE for a var, NODE.PARAM=VALUE for a node param");

  std::string compare_a, compare_b, compare_metric;
  auto* compare = app.add_subcommand("compare",
                                     "Print two run folders' or two sweep folders' metrics side by side, "
                                     "with the differences");
  compare->add_option("a", compare_a, "a run or sweep folder")->required();
  compare->add_option("b", compare_b, "another of the same kind")->required();
  compare->add_option("--metric", compare_metric,
                      "for sweeps: the metric compared point by point (default best_error)");

  std::string cache_folder;
  bool cache_clear = false;
  double cache_max_mib = -1;
  auto* cache = app.add_subcommand("cache", "Show what a --cache folder holds; trim or empty it");
  cache->add_option("dir", cache_folder, "the cache folder")->required();
  cache->add_flag("--clear", cache_clear, "remove every entry (other files in the folder are left)");
  cache->add_option("--max-mib", cache_max_mib, "remove the least recently used entries until the rest fit")
      ->check(CLI::NonNegativeNumber);

  auto* nodes = app.add_subcommand("nodes", "List the node types with their ports");
  nodes->add_flag("--markdown", markdown, "print the full reference as Markdown");

  std::string type_name;
  auto* describe = app.add_subcommand("describe", "Show a node type's ports, params and metrics");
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
  auto* bench_desc = app.add_subcommand("bench-descriptor",
                                        "How well the descriptor repeats across a pair: whole vs partial triangles");
  bench_desc->add_option("source", mesh_path, "source mesh file")->required();
  bench_desc->add_option("target", target_path, "target mesh file")->required();
  bench_desc->add_option("truth", truth_spec, "ground truth: identity, sym:FILE or vts:A.vts,B.vts")->required();
  bench_desc->add_option("--radius", bench_radius, "base radius over sqrt(area)")->check(CLI::PositiveNumber);
  bench_desc->add_option("--rings", bench_rings, "number of rings")->check(CLI::Range(1, 64));

  // Under mpirun every process parses the same command line; rank 0 alone speaks.
  const int launched = isoring::cli::mpi_launch_size();
  const bool speaks = isoring::cli::mpi_launch_rank() == 0;
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    int code = speaks ? app.exit(e) : e.get_exit_code();
    return code == 0 ? 0 : 2;
  }
#if ISORING_HAVE_MPI
  std::optional<MpiWorld> world;
  if (launched != 0) world.emplace();
  const int ranks = world ? world->size() : 1;
  // A sweep that stops before its points go out (a bad graph, --dry-run) lets the other ranks go.
  struct Release {
    MpiWorld* world;
    int code = 1;
    ~Release() {
      if (world) world->release(code);
    }
  } release{world ? &*world : nullptr};
#else
  MpiWorld* const world = nullptr;
  const int ranks = launched;
#endif
  if (ranks > 1 || ranks < 0) {
#if ISORING_HAVE_MPI
    const bool refused = !*sweep;
    const char* why = "only `isoring sweep` spreads over MPI processes, and each of them would run the whole command";
#else
    const bool refused = true;
    const char* why =
        "this isoring was built without MPI (ISORING_WITH_MPI, libopenmpi-dev), so each process would "
        "run the whole command";
#endif
    if (refused) {
#if ISORING_HAVE_MPI
      release.world = nullptr;  // the other ranks refuse it too, each on its own
#endif
      if (speaks)
        std::cerr << fmt::format("isoring: error: started by mpirun with {} processes, and {}; run it without mpirun\n",
                                 ranks < 0 ? std::string("several") : std::to_string(ranks), why);
      return 2;
    }
  }
  // `--out ""` (an unset shell variable) would silently mean runs/ in the working folder.
  for (const auto& [command, option] : {std::pair{run, "--out"}, std::pair{run, "--cache"}, std::pair{sweep, "--out"},
                                        std::pair{sweep, "--resume"}, std::pair{sweep, "--cache"}})
    if (*command && command->count(option) > 0 && command->get_option(option)->as<std::string>().empty()) {
      std::cerr << fmt::format("isoring: error: {} {} is empty; give a folder (or leave the option out)\n",
                               command->get_name(), option);
      return 2;
    }

  try {
    if (*run)
      return run_graph(graph_file, overrides, out_dir, threads, quiet, cache_dir, memory_budget,
                       join_command_line(argc, argv));
    if (*sweep) {
#if ISORING_HAVE_MPI
      if (ranks > 1 && world->rank() > 0) {
        auto cache = open_cache(sweep_args.cache_dir);
        Log log(sweep_args.verbose);
        take_recorded_arguments(sweep_args);
        SweepOptions options = sweep_options(sweep_args, cache.get(), &log);
        options.arguments = sweep_args.arguments;
        g_stoppable = true;
        return isoring::cli::serve_sweep(*world, graph_file, std::move(options), sweep_args.rank_timeout);
      }
      if (sweep_args.dry_run) release.code = 0;
      return run_sweep_command(graph_file, sweep_args, join_command_line(argc, argv), world ? &*world : nullptr);
#else
      return run_sweep_command(graph_file, sweep_args, join_command_line(argc, argv), world);
#endif
    }
    if (*bench_desc)
      return isoring::cli::bench_descriptor(mesh_path, target_path, truth_spec, bench_radius, bench_rings);
    if (*bench) return isoring::cli::bench_geodesic(mesh_path, sources, bench_radius);
    if (*validate) {
      Graph graph = load_graph_file(graph_file, overrides);
      // The sweep block too: every axis name and value, reported where the axis is written.
      std::string sweep_note;
      if (has_sweep_block(graph_file)) {
        const SweepPlan plan = plan_sweep(graph_file, overrides);
        sweep_note =
            fmt::format("; its sweep has {} point{} over {} ax{}", plan.points.size(),
                        plan.points.size() == 1 ? "" : "s", plan.axes.size(), plan.axes.size() == 1 ? "is" : "es");
      }
      std::cout << fmt::format("{}: ok, {} nodes{}\n", graph_file, graph.nodes.size(), sweep_note);
      return 0;
    }
    if (*cache) return cache_command(cache_folder, cache_clear, cache_max_mib);
    if (*compare) {
      std::cout << isoring::reports::compare_folders(compare_a, compare_b, compare_metric);
      return 0;
    }
    if (*resolve) {
      std::cout << load_graph_file(graph_file, overrides).resolved_yaml();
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
