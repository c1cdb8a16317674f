#include "engine/context.h"

#include "engine/atomic_file.h"
#include "engine/memory_budget.h"
#include "engine/run_folder.h"

namespace isoring::engine {

NodeContext::NodeContext(const GraphNode& node, std::vector<Value> inputs, Log& log, std::filesystem::path run_dir,
                         const std::atomic<bool>* stop, double memory_budget_mib)
    : node_(node),
      inputs_(std::move(inputs)),
      outputs_(node.type->outputs.size()),
      log_(log),
      run_dir_(std::move(run_dir)),
      stop_(stop),
      memory_budget_mib_(memory_budget_mib) {}

int NodeContext::input_index(const std::string& port) const {
  for (size_t i = 0; i < node_.type->inputs.size(); ++i)
    if (node_.type->inputs[i].name == port) return static_cast<int>(i);
  throw std::logic_error("node type " + node_.type->name + " has no input '" + port + "'");
}

int NodeContext::output_index(const std::string& port) const {
  for (size_t i = 0; i < node_.type->outputs.size(); ++i)
    if (node_.type->outputs[i].name == port) return static_cast<int>(i);
  throw std::logic_error("node type " + node_.type->name + " has no output '" + port + "'");
}

void NodeContext::write_file(const std::string& name, const std::string& contents) {
  if (!has_run_folder()) return;
  if (const std::string why = output_file_problem(name); !why.empty())
    throw NodeError("output file \"" + name + "\": " + why);
  try {
    refuse_links_below(run_dir_, name);
  } catch (const std::runtime_error& e) {
    throw NodeError(e.what());
  }
  write_file_atomically(run_dir_ / name, contents);
  files_.push_back(name);
}

void NodeContext::check_memory(double mib, const std::string& what) const {
  if (const std::string why = memory_budget_problem(mib, memory_budget_mib_, what); !why.empty()) throw NodeError(why);
}

void NodeContext::check_stop() const {
  if (stop_ && stop_->load(std::memory_order_relaxed)) throw StopRequested();
}

}  // namespace isoring::engine
