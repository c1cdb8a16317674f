// Runs graphs from YAML snippets so node tests stay short (like MediaPipe's CalculatorRunner).
#pragma once

#include "engine/contract.h"
#include "engine/executor.h"
#include "engine/graph_loader.h"
#include "engine/node_run.h"

#include <filesystem>
#include <stdexcept>
#include <string>
#include <vector>

namespace isoring::testing {

struct SnippetRun {
  engine::Graph graph;
  engine::RunResult result;

  template <class T>
  std::shared_ptr<const T> output(const std::string& node, const std::string& port) const {
    return result.output<T>(graph, node, port);
  }

  // One node's own metrics; throws (which fails the test) when the run has no such node.
  const nlohmann::json& metrics_of(const std::string& node) const {
    for (const auto& n : result.nodes)
      if (n.id == node) return n.metrics;
    throw std::runtime_error("the run has no node " + node);
  }
};

// `yaml` is the `nodes:` mapping's content or a whole graph file (when it has a `nodes:` key).
// `registry` must outlive the run (a test's own types: with_types below).
inline SnippetRun run_snippet(const std::string& yaml, const std::vector<std::string>& overrides = {}, int threads = 0,
                              const std::filesystem::path& run_dir = {},
                              const engine::Registry& registry = engine::Registry::global()) {
  const bool whole = yaml.find("nodes:") != std::string::npos;
  std::string text = whole ? yaml : "nodes:\n" + yaml;
  SnippetRun run{engine::load_graph_text(text, "snippet.yaml", overrides, registry), {}};
  engine::RunOptions options;
  options.threads = threads;
  options.run_dir = run_dir;
  run.result = engine::execute(run.graph, options);
  return run;
}

// One node type run alone, on inputs handed in as values (as MediaPipe's CalculatorRunner): params
// given as text, as a graph file would, and checked by the type's specs and contract; then
// engine::run_node, and the outputs read by port. No upstream chain to build:
//   SingleNode nms("nms");
//   nms.param("max_features", "5").input<Descriptor>("descriptor", d).run();
//   auto features = nms.output<Features>("features");
class SingleNode {
 public:
  explicit SingleNode(const std::string& type, const engine::Registry& registry = engine::Registry::global())
      : type_(registry.find(type)) {
    if (!type_) throw std::invalid_argument("no node type " + type);
    node_.id = type;
    node_.type = type_;
    for (const auto& spec : type_->params) node_.params.set(spec.name, spec.default_value);
    inputs_.resize(type_->inputs.size());
  }

  // Throws std::invalid_argument with the spec's message for an unknown param or a bad value.
  SingleNode& param(const std::string& name, const std::string& text) {
    const engine::ParamSpec* spec = type_->param(name);
    if (!spec) throw std::invalid_argument(type_->name + " has no param " + name);
    auto parsed = engine::parse_param(*spec, text);
    if (const auto* error = std::get_if<std::string>(&parsed)) throw std::invalid_argument(name + ": " + *error);
    node_.params.set(name, std::get<engine::ParamValue>(parsed));
    return *this;
  }

  template <class T>
  SingleNode& input(const std::string& port, std::shared_ptr<const T> value) {
    const engine::PortSpec* spec = type_->input(port);
    if (!spec) throw std::invalid_argument(type_->name + " has no input " + port);
    if (spec->type != std::type_index(typeid(T)))
      throw std::invalid_argument("input " + port + " of " + type_->name + " takes " + spec->type_name);
    inputs_[static_cast<size_t>(spec - type_->inputs.data())] = engine::Value{std::move(value), typeid(T)};
    return *this;
  }

  // Runs the node (again, if run before). Throws std::invalid_argument for an input not given or a
  // contract the params break; a failing node is outcome().ok false, its message outcome().error.
  const engine::NodeOutcome& run(const std::filesystem::path& run_dir = {}) {
    for (size_t i = 0; i < inputs_.size(); ++i)
      if (!inputs_[i].data) throw std::invalid_argument("input " + type_->inputs[i].name + " is not given");
    if (type_->check) {
      engine::Graph alone;
      alone.nodes.push_back(node_);
      if (const auto problem = type_->check(engine::ContractView(alone, 0)))
        throw std::invalid_argument(problem->param + ": " + problem->message);
    }
    engine::Log quiet(false);
    outcome_ = engine::run_node(node_, inputs_, quiet, run_dir, nullptr);
    return outcome_;
  }

  const engine::NodeOutcome& outcome() const { return outcome_; }
  const nlohmann::json& metrics() const { return outcome_.metrics; }
  // The output on `port`; nullptr before a successful run.
  template <class T>
  std::shared_ptr<const T> output(const std::string& port) const {
    const engine::PortSpec* spec = type_->output(port);
    if (!spec) throw std::invalid_argument(type_->name + " has no output " + port);
    const size_t k = static_cast<size_t>(spec - type_->outputs.data());
    if (!outcome_.ok || k >= outcome_.outputs.size() || outcome_.outputs[k].type != std::type_index(typeid(T)))
      return nullptr;
    return std::static_pointer_cast<const T>(outcome_.outputs[k].data);
  }

 private:
  const engine::NodeType* type_;
  engine::GraphNode node_;
  std::vector<engine::Value> inputs_;
  engine::NodeOutcome outcome_;
};

// The built-in node types and a test's own, in a registry of the test's, so that fake types never
// reach the global one the other tests (and `isoring nodes`) see.
inline engine::Registry with_types(const std::vector<engine::NodeType>& types) {
  engine::Registry registry = engine::Registry::global();
  for (const auto& t : types) registry.add(t);
  return registry;
}

// The procedural pair matched end to end on few features: a whole graph of a dozen nodes that runs in
// a fraction of a second. Tests append nodes (indented by two) or a `sweep:` block.
inline const std::string kSmallPairGraph = R"(vars:
  radius: 0.05
nodes:
  src:      {type: load, params: {path: builtin:creature}}
  tgt:      {type: load, params: {path: builtin:creature-bent}}
  geo_src:  {type: geodesic, in: {mesh: src.mesh}, params: {radius: 0.08, centres: sample, spacing: 0.03}}
  geo_tgt:  {type: geodesic, in: {mesh: tgt.mesh}, params: {radius: 0.08, centres: sample, spacing: 0.03}}
  desc_src: {type: descriptor, in: {geodesics: geo_src.geodesics}, params: {radius: "${radius}", rings: 3}}
  desc_tgt: {type: descriptor, in: {geodesics: geo_tgt.geodesics}, params: {radius: "${radius}", rings: 3}}
  feat_src: {type: nms, in: {descriptor: desc_src.descriptor}, params: {max_features: 15}}
  feat_tgt: {type: nms, in: {descriptor: desc_tgt.descriptor}, params: {max_features: 15}}
  affinity: {type: affinity, in: {source: feat_src.features, target: feat_tgt.features}}
  spectral: {type: spectral, in: {affinity: affinity.affinity}}
  match:    {type: discretize, in: {scores: spectral.scores}}
  error:    {type: error, in: {correspondences: match.correspondences, geodesics: geo_tgt.geodesics}, params: {truth: identity}}
)";

// Nodes to append to kSmallPairGraph ahead of a zoomout node: the matches trilaterated by refine (a
// dense but poor start) and both meshes' 30-function bases.
inline const std::string kRefineAndBases =
    "  refine:   {type: refine, in: {correspondences: match.correspondences, source: geo_src.geodesics, "
    "target: geo_tgt.geodesics}, params: {spacing: 0.06}}\n"
    "  lap_src:  {type: laplacian, in: {mesh: src.mesh}, params: {eigenpairs: 30}}\n"
    "  lap_tgt:  {type: laplacian, in: {mesh: tgt.mesh}, params: {eigenpairs: 30}}\n";

// The small pair graph with its meshes and ground truth as vars, as graphs/paper.yaml has them (for
// pairs files and input checks).
inline std::string small_pair_graph_with_vars() {
  std::string g = kSmallPairGraph;
  g.replace(
      g.find("vars:\n"), 6,
      "vars:\n  source: builtin:creature\n  target: builtin:creature-bent\n  truth: identity\n  truth_sym: \"\"\n");
  g.replace(g.find("path: builtin:creature}"), 23, "path: \"${source}\"}");
  g.replace(g.find("path: builtin:creature-bent}"), 28, "path: \"${target}\"}");
  g.replace(g.find("params: {truth: identity}"), 25, "params: {truth: \"${truth}\", truth_sym: \"${truth_sym}\"}");
  return g;
}

// An empty folder TMP/isoring-test-NAME, created afresh (left afterwards, to look at after a failure).
inline std::filesystem::path fresh_dir(const std::string& name) {
  const auto d = std::filesystem::temp_directory_path() / ("isoring-test-" + name);
  std::filesystem::remove_all(d);
  std::filesystem::create_directories(d);
  return d;
}

// The repository's root, for graphs/ and docs/, and ../shared/data beside it.
inline std::filesystem::path source_dir() { return ISORING_SOURCE_DIR; }

// ../shared/data relative to the repository root, or empty when it is not there.
inline std::filesystem::path shared_data() {
  auto p = source_dir() / ".." / "shared" / "data";
  return std::filesystem::exists(p) ? std::filesystem::canonical(p) : std::filesystem::path();
}

}  // namespace isoring::testing
