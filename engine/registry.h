// The node registry: every node type declares its typed ports, its params and a run function.
// Port types are C++ types; the graph loader checks them before anything runs.
#pragma once

#include "engine/param.h"

#include <functional>
#include <iosfwd>
#include <optional>
#include <map>
#include <memory>
#include <string>
#include <typeindex>
#include <vector>

namespace isoring::engine {

class NodeContext;

// A port value is shared and immutable; its C++ type travels beside it.
struct Value {
  std::shared_ptr<const void> data;
  std::type_index type = typeid(void);
};

// Human-readable port type names ("Mesh", "Geodesics"); a type must be declared with
// ISORING_PORT_TYPE before it is used on a port.
template <class T>
struct PortTypeName;

#define ISORING_PORT_TYPE(T, NAME)             \
  template <>                                  \
  struct isoring::engine::PortTypeName<T> {    \
    static constexpr const char* value = NAME; \
  }

struct PortSpec {
  std::string name;
  std::type_index type;
  std::string type_name;
  std::string doc;
};

// A port declared once, with its name, type and doc (MediaPipe api2 style): listed in the node type
// as it is (`t.inputs = {kMesh}`) and used to read or write it (`ctx.in(kMesh)`, `ctx.out(kMap, value)`,
// engine/context.h), so a port's name and type cannot drift apart between the two.
//   constexpr Input<Mesh> kMesh{"mesh", "the surface"};
template <class T>
struct Input {
  const char* name;
  const char* doc;
  operator PortSpec() const { return PortSpec{name, typeid(T), PortTypeName<T>::value, doc}; }
};

template <class T>
struct Output {
  const char* name;
  const char* doc;
  operator PortSpec() const { return PortSpec{name, typeid(T), PortTypeName<T>::value, doc}; }
};

// Lets the on-disk cache keep a node's outputs between runs. `save` writes the outputs; `load` reads
// them back given the node's inputs and params (to re-link what the outputs share with the inputs,
// such as the mesh) and throws on a malformed stream.
struct Persistence {
  std::function<void(const std::vector<Value>& outputs, std::ostream& out)> save;
  std::function<std::vector<Value>(std::istream& in, const std::vector<Value>& inputs, const Params& params)> load;
  // false: kept only when the cache is asked to keep everything (--cache-all), for outputs that are
  // bigger on disk than they are slow to compute, such as the affinity matrix.
  bool by_default = true;
};

// A problem a node type's contract finds among its params (or with the nodes upstream of it), reported
// at load time at the param it names.
struct ContractProblem {
  std::string param;
  std::string message;
};
class ContractView;  // engine/contract.h

// A key the node writes to metrics.json (and a sweep's results), with what it means.
struct MetricSpec {
  std::string name;
  std::string doc;
};

struct NodeType {
  std::string name;
  std::string doc;
  // Bump when the algorithm's results change; shown by `describe`, so outputs can be told apart.
  int version = 1;
  std::vector<PortSpec> inputs;
  std::vector<PortSpec> outputs;
  std::vector<ParamSpec> params;
  // Every metric the node can write; `describe` lists them, and a test checks that runs write no other.
  std::vector<MetricSpec> metrics;
  // Those of its metrics that benchmark tables show first, in this order (benchmark_metrics()).
  std::vector<std::string> benchmark_columns;
  // How many ordinary steps the node counts for in the scheduler's critical-path priorities
  // (chain_priorities): more for a node that runs long on one thread, so that it starts early.
  unsigned chain_weight = 1;
  std::function<void(NodeContext&)> run;
  // Checks that no single param's spec can make (one param against another, against the build, or
  // against an upstream node's params), run by the loader so `isoring validate` reports them before
  // anything runs. Unset: none.
  std::function<std::optional<ContractProblem>(const ContractView&)> check;
  // Set for nodes worth keeping on disk (the expensive ones); others are recomputed.
  std::optional<Persistence> persistence;

  const PortSpec* input(const std::string& port) const;
  const PortSpec* output(const std::string& port) const;
  const ParamSpec* param(const std::string& name) const;
};

class Registry {
 public:
  // The registry the built-in node types are in (nodes/builtin.cpp) and ISORING_REGISTER_NODE adds to.
  static Registry& global();

  void add(NodeType type);  // throws std::logic_error on a duplicate name
  const NodeType* find(const std::string& name) const;
  std::vector<std::string> names() const;

 private:
  std::map<std::string, NodeType> types_;
};

// Registers a node type of one's own in the global registry at static-initialization time (the
// built-in ones are listed in nodes/builtin.cpp instead):
//   ISORING_REGISTER_NODE(scale_node_type);   // a function returning NodeType
#define ISORING_REGISTER_NODE(factory)                    \
  namespace {                                             \
  const bool isoring_registered_##factory = [] {          \
    ::isoring::engine::Registry::global().add(factory()); \
    return true;                                          \
  }();                                                    \
  }

// Helpers to declare params tersely in node files.
ParamSpec real_param(std::string name, double def, std::string doc, std::optional<double> min = std::nullopt,
                     std::optional<double> max = std::nullopt, bool min_exclusive = false);
ParamSpec int_param(std::string name, std::int64_t def, std::string doc, std::optional<double> min = std::nullopt,
                    std::optional<double> max = std::nullopt);
ParamSpec bool_param(std::string name, bool def, std::string doc);
ParamSpec string_param(std::string name, std::string def, std::string doc);
// A file name in the run folder (empty: none), checked at load time (see ParamSpec::output_file).
ParamSpec output_file_param(std::string name, std::string def, std::string doc, std::string written_if = "");
ParamSpec choice_param(std::string name, std::string def, std::vector<std::string> choices, std::string doc);

}  // namespace isoring::engine
