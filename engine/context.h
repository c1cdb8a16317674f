// What a node's run function sees: its params, its typed inputs, where to put its outputs, metrics
// and files, and a log that names the node.
#pragma once

#include "engine/graph.h"
#include "engine/log.h"

#include <nlohmann/json.hpp>

#include <atomic>
#include <filesystem>
#include <memory>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <vector>

namespace isoring::engine {

// Raised by a node for a problem with its input or params; the executor reports it with the node's
// id and type. Any other exception is reported the same way.
class NodeError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Thrown by NodeContext::check_stop once a stop was requested. It is no problem of the node's, so it
// derives from std::exception alone: a node that rewords its algorithm's std::runtime_errors as
// NodeErrors lets a stop through unchanged, with no clause of its own for it.
class StopRequested : public std::exception {
 public:
  const char* what() const noexcept override { return "stopped by a signal"; }
};

class NodeContext {
 public:
  NodeContext(const GraphNode& node, std::vector<Value> inputs, Log& log, std::filesystem::path run_dir,
              const std::atomic<bool>* stop, double memory_budget_mib = 0);

  const std::string& id() const { return node_.id; }
  const NodeType& type() const { return *node_.type; }
  const Params& params() const { return node_.params; }

  // The value on input `port`; a port type checks it statically, the name is looked up in the node type.
  template <class T>
  std::shared_ptr<const T> in(const Input<T>& port) const {
    const Value& v = inputs_.at(input_index(port.name));
    if (v.type != typeid(T))
      throw std::logic_error(std::string("input '") + port.name + "' of node '" + id() + "' read as a wrong type");
    return std::static_pointer_cast<const T>(v.data);
  }

  template <class T>
  void out(const Output<T>& port, std::shared_ptr<const std::type_identity_t<T>> value) {
    const int k = output_index(port.name);
    if (node_.type->outputs[k].type != typeid(T))
      throw std::logic_error(std::string("output '") + port.name + "' of node '" + id() + "' written as a wrong type");
    outputs_[k] = Value{std::move(value), typeid(T)};
  }

  // A number or object that goes to metrics.json (and to a sweep's results table).
  void metric(const std::string& key, nlohmann::json value) { metrics_[key] = std::move(value); }

  // Files go to the run folder; without one (tests that pass no run folder) they are skipped.
  bool has_run_folder() const { return !run_dir_.empty(); }
  const std::filesystem::path& run_folder() const { return run_dir_; }
  void write_file(const std::string& name, const std::string& contents);

  void info(const std::string& message) { log_.line("[" + id() + "] " + message); }
  void warn(const std::string& message) { log_.line("[" + id() + "] warning: " + message); }

  // Long loops poll this to stop early on Ctrl-C; throws StopRequested when the run is being stopped.
  void check_stop() const;

  // Called before a big allocation of about `mib`: throws NodeError naming `what` and the sizes when it
  // would take the process past the run's --memory-budget (memory_budget.h; none by default).
  void check_memory(double mib, const std::string& what) const;

  // Filled by the node; read by the executor.
  std::vector<Value>& outputs() { return outputs_; }
  nlohmann::json& metrics() { return metrics_; }
  const std::vector<std::string>& files() const { return files_; }

 private:
  int input_index(const std::string& port) const;
  int output_index(const std::string& port) const;

  const GraphNode& node_;
  std::vector<Value> inputs_;
  std::vector<Value> outputs_;
  nlohmann::json metrics_ = nlohmann::json::object();
  std::vector<std::string> files_;
  Log& log_;
  std::filesystem::path run_dir_;
  const std::atomic<bool>* stop_;
  double memory_budget_mib_;
};

}  // namespace isoring::engine
