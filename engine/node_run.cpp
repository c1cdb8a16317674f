#include "engine/node_run.h"

#include "engine/disk_cache.h"
#include "engine/key_lock.h"

#include <fmt/format.h>

#include <oneapi/tbb/task_arena.h>

#include <chrono>

namespace isoring::engine {

NodeOutcome run_node(const GraphNode& node, std::vector<Value> inputs, Log& log, const std::filesystem::path& run_dir,
                     const std::atomic<bool>* stop, double memory_budget_mib) {
  NodeOutcome outcome;
  NodeContext ctx(node, std::move(inputs), log, run_dir, stop, memory_budget_mib);
  const auto start = std::chrono::steady_clock::now();
  try {
    ctx.check_stop();
    // Isolated: while this node waits inside its own parallel loops, its thread runs only this node's
    // tasks, not another node's, so the time measured is this node's and nodes never nest on a stack.
    tbb::this_task_arena::isolate([&] { node.type->run(ctx); });
    for (size_t k = 0; k < ctx.outputs().size(); ++k)
      if (!ctx.outputs()[k].data)
        throw std::logic_error("node produced no value on output '" + node.type->outputs[k].name + "'");
    outcome.ok = true;
    outcome.outputs = std::move(ctx.outputs());
    outcome.metrics = std::move(ctx.metrics());
  } catch (const std::exception& e) {
    outcome.error = e.what();
    outcome.stopped = stop && stop->load();
  }
  outcome.files = ctx.files();
  outcome.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return outcome;
}

NodeOutcome run_node_cached(const GraphNode& node, const std::string& key, std::vector<Value> inputs, Log& log,
                            const std::filesystem::path& run_dir, const std::atomic<bool>* stop, const DiskCache* disk,
                            double memory_budget_mib) {
  if (disk)
    if (auto cached = disk->load(node, key, inputs, log)) return std::move(*cached);
  // Processes sharing the folder (the ranks of an MPI sweep) compute an entry once: the others wait
  // for the one computing it and read what it saved.
  std::optional<KeyLock> held;
  if (disk && disk->keeps(node)) {  // what the cache will not keep is not worth waiting for
    try {
      held = KeyLock::acquire(disk->dir() / (key + ".lock"), stop, [&](const std::string& holder) {
        log.line(fmt::format("[{}] waiting for {}, which is computing it into the cache", node.id, holder));
      });
    } catch (const std::exception& e) {
      log.line(fmt::format("[{}] warning: computing it without the cache's lock: {}", node.id, e.what()));
    }
    if (!held && stop && stop->load()) {
      NodeOutcome stopped;
      stopped.stopped = true;
      stopped.error = "stopped";
      return stopped;
    }
    if (held)
      if (auto cached = disk->load(node, key, inputs, log)) return std::move(*cached);
  }
  NodeOutcome outcome = run_node(node, std::move(inputs), log, run_dir, stop, memory_budget_mib);
  if (disk) disk->save(node, key, outcome, log);
  return outcome;
}

}  // namespace isoring::engine
