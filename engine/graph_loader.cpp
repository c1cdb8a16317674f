#include "engine/graph_loader.h"

#include "engine/contract.h"
#include "engine/run_folder.h"
#include "engine/suggest.h"
#include "engine/topo_order.h"
#include "engine/yaml_duplicates.h"

#include <fmt/format.h>
#include <fmt/ranges.h>
#include <yaml-cpp/yaml.h>

#include <filesystem>
#include <fstream>
#include <functional>
#include <sstream>

namespace isoring::engine {

namespace {

// A near name to suggest, else the ports there are: a port renamed between versions is far from its
// new name ("correspondences" -> "hypotheses"), and the list is what the user needs then.
std::string port_hint(const std::string& port, const std::vector<std::string>& names, const char* what) {
  std::string hint = did_you_mean(port, names);
  if (hint.empty())
    hint = fmt::format("; its {} are {}", what, names.empty() ? "none" : fmt::format("{}", fmt::join(names, ", ")));
  return hint;
}

const char* kCommandLine = "command line";

// YAML's own message for a tab in the indentation ("end of map not found") does not say tab.
std::string tab_hint(const std::string& text) {
  int line = 1;
  for (size_t i = 0; i < text.size(); ++i) {
    if (text[i] == '\n') {
      ++line;
    } else if (text[i] == '\t' && (i == 0 || text.find_last_not_of(" \t", i - 1) == std::string::npos ||
                                   text[text.find_last_not_of(" \t", i - 1)] == '\n')) {
      return fmt::format("; line {} is indented with a tab, and YAML indents with spaces only", line);
    }
  }
  return "";
}

std::string node_kind(const YAML::Node& n) {
  switch (n.Type()) {
    case YAML::NodeType::Map:
      return "a mapping";
    case YAML::NodeType::Sequence:
      return "a list";
    case YAML::NodeType::Scalar:
      return "a scalar";
    case YAML::NodeType::Null:
      return "nothing";
    default:
      return "an undefined value";
  }
}

bool is_identifier(const std::string& s) {
  if (s.empty()) return false;
  for (char c : s)
    if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-')) return false;
  return !std::isdigit(static_cast<unsigned char>(s[0]));
}

struct Located {
  std::string text;
  SourceLocation where;
  std::string origin;  // "" or a note such as "from command line override"
};

class Loader {
 public:
  Loader(std::string file, const Registry& registry) : file_(std::move(file)), registry_(registry) {}

  Graph load(const std::string& text, const std::vector<std::string>& overrides);

 private:
  SourceLocation at(const YAML::Node& n) const {
    const YAML::Mark m = n.Mark();
    if (m.is_null()) return {file_, 0, 0};
    return {file_, m.line + 1, m.column + 1};
  }
  [[noreturn]] void fail(const SourceLocation& where, const std::string& path, const std::string& message) const {
    throw GraphError(where, path, message);
  }
  [[noreturn]] void fail(const YAML::Node& n, const std::string& path, const std::string& message) const {
    fail(at(n), path, message);
  }

  void expect_map(const YAML::Node& n, const std::string& path) const {
    if (!n.IsMap()) fail(n, path, "expected a mapping, got " + node_kind(n));
  }
  std::string scalar(const YAML::Node& n, const std::string& path, const std::string& what) const {
    if (!n.IsScalar()) fail(n, path, "expected " + what + ", got " + node_kind(n));
    return n.Scalar();
  }
  void check_keys(const YAML::Node& map, const std::string& path, const std::vector<std::string>& allowed) const {
    for (auto it = map.begin(); it != map.end(); ++it) {
      std::string key = scalar(it->first, path, "a key");
      if (std::find(allowed.begin(), allowed.end(), key) == allowed.end()) {
        std::string list;
        for (const auto& a : allowed) list += (list.empty() ? "" : ", ") + a;
        fail(it->first, path.empty() ? key : path + "." + key,
             fmt::format("unknown key \"{}\"{}; expected one of [{}]", key, did_you_mean(key, allowed), list));
      }
    }
  }

  std::string substitute(const Located& value, const std::string& path) const;
  void parse_overrides(const std::vector<std::string>& overrides);
  // The steps of load, in order.
  YAML::Node parse_document(const std::string& text) const;
  void read_vars(const YAML::Node& doc);
  GraphNode read_node(const YAML::Node& key, const YAML::Node& body);
  void bind_inputs(Graph& graph) const;
  void sort_nodes(Graph& graph) const;
  void check_contracts(const Graph& graph) const;

  struct PendingInput {
    std::string port;
    std::string ref;
    SourceLocation where;
  };

  std::string file_;
  const Registry& registry_;
  mutable std::string used_override_;  // the last var from the command line that substitute() used
  std::map<std::string, Located> vars_;
  // node id -> param -> overriding text
  std::map<std::string, std::map<std::string, std::string>> param_overrides_;
  std::vector<std::pair<std::string, std::string>> node_overrides_;  // (node id, param) to check once nodes are known
  // Gathered while reading the nodes, used once all are known.
  std::vector<std::vector<PendingInput>> pending_;                            // per node, its inputs as written
  std::vector<std::string> ids_;                                              // in file order
  std::map<std::string, std::string> output_files_;                           // file name -> the param that writes it
  std::map<std::string, std::map<std::string, SourceLocation>> param_where_;  // node -> param -> where set
};

std::string Loader::substitute(const Located& value, const std::string& path) const {
  const std::string& s = value.text;
  std::string out;
  size_t i = 0;
  while (i < s.size()) {
    size_t open = s.find("${", i);
    if (open == std::string::npos) {
      out += s.substr(i);
      break;
    }
    out += s.substr(i, open - i);
    size_t close = s.find('}', open + 2);
    if (close == std::string::npos) fail(value.where, path, fmt::format("unterminated \"${{\" in \"{}\"", s));
    std::string name = s.substr(open + 2, close - open - 2);
    auto it = vars_.find(name);
    if (it == vars_.end()) {
      std::vector<std::string> names;
      for (const auto& [k, _] : vars_) names.push_back(k);
      fail(value.where, path,
           fmt::format("unknown var \"{}\"{}{}", name, did_you_mean(name, names),
                       vars_.empty() ? "; the graph declares no vars" : ""));
    }
    out += it->second.text;
    if (!it->second.origin.empty()) used_override_ = name;
    i = close + 1;
  }
  return out;
}

void Loader::parse_overrides(const std::vector<std::string>& overrides) {
  for (const auto& o : overrides) {
    SourceLocation where{kCommandLine, 0, 0};
    size_t eq = o.find('=');
    if (eq == std::string::npos || eq == 0) {
      // `affinity.sd2= 0.1`: the shell split at the space.
      const size_t i = static_cast<size_t>(&o - overrides.data());
      const std::string split = i > 0 && overrides[i - 1].size() > 1 && overrides[i - 1].back() == '='
                                    ? fmt::format("; a space after the '=' of \"{}\" made two arguments: write {}{}",
                                                  overrides[i - 1], overrides[i - 1], o)
                                    : "";
      fail(where, o, "an override is NAME=VALUE (a var, or NODE.PARAM for a node param)" + split);
    }
    std::string key = o.substr(0, eq);
    std::string value = o.substr(eq + 1);
    if (key.rfind("nodes.", 0) == 0) key = key.substr(6);
    size_t dot = key.find('.');
    if (dot == std::string::npos) {
      auto it = vars_.find(key);
      if (it == vars_.end()) {
        std::vector<std::string> names;
        for (const auto& [k, _] : vars_) names.push_back(k);
        fail(where, key,
             fmt::format("unknown var \"{}\"{}; a node param is set as NODE.PARAM=VALUE", key,
                         did_you_mean(key, names)));
      }
      it->second = Located{value, where, "command line"};
    } else {
      std::string node = key.substr(0, dot);
      std::string param = key.substr(dot + 1);
      // The key path that error messages print (nodes.ID.params.NAME) works as an override too.
      if (param.rfind("params.", 0) == 0) param = param.substr(7);
      param_overrides_[node][param] = value;
      node_overrides_.emplace_back(node, param);
    }
  }
}

Graph Loader::load(const std::string& text, const std::vector<std::string>& overrides) {
  const YAML::Node doc = parse_document(text);
  Graph graph;
  graph.file = file_;
  graph.overrides = overrides;
  if (doc["graph"]) graph.name = scalar(doc["graph"], "graph", "a name");
  if (doc["description"]) graph.description = scalar(doc["description"], "description", "a sentence");
  if (graph.name.empty()) {
    std::string base = file_.substr(file_.find_last_of('/') + 1);
    graph.name = base.substr(0, base.find('.'));
  }

  read_vars(doc);
  parse_overrides(overrides);

  const YAML::Node nodes = doc["nodes"];
  if (!nodes) fail(doc, "nodes", "missing key \"nodes\"; a graph needs at least one node");
  expect_map(nodes, "nodes");
  if (nodes.size() == 0) fail(nodes, "nodes", "a graph needs at least one node");
  for (auto it = nodes.begin(); it != nodes.end(); ++it) graph.nodes.push_back(read_node(it->first, it->second));
  for (const auto& [node, param] : node_overrides_)
    if (std::find(ids_.begin(), ids_.end(), node) == ids_.end())
      fail(SourceLocation{kCommandLine, 0, 0}, node + "." + param,
           fmt::format("unknown node \"{}\"{}; the graph's nodes are [{}]", node, did_you_mean(node, ids_),
                       fmt::join(ids_, ", ")));
  bind_inputs(graph);
  sort_nodes(graph);
  check_contracts(graph);
  for (const auto& [name, v] : vars_) graph.vars[name] = v.text;
  return graph;
}

YAML::Node Loader::parse_document(const std::string& text) const {
  check_duplicate_keys(text, file_);
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::ParserException& e) {
    fail(SourceLocation{file_, e.mark.line + 1, e.mark.column + 1}, "", "invalid YAML: " + e.msg + tab_hint(text));
  }
  const YAML::Node& doc = root;
  if (!doc.IsDefined() || doc.IsNull())
    fail(SourceLocation{file_, 1, 1}, "", "the graph file is empty; expected a mapping with a \"nodes\" key");
  if (!doc.IsMap())
    fail(doc, "",
         "expected a mapping at the top level (graph, description, vars, nodes, sweep), got " + node_kind(doc));
  // `sweep` is read by plan_sweep (sweep_plan.h); a plain run ignores it.
  check_keys(doc, "", {"graph", "description", "vars", "nodes", "sweep"});
  return doc;
}

void Loader::read_vars(const YAML::Node& doc) {
  if (const YAML::Node vars = doc["vars"]; vars) {
    if (!vars.IsNull()) {
      expect_map(vars, "vars");
      for (auto it = vars.begin(); it != vars.end(); ++it) {
        std::string name = scalar(it->first, "vars", "a var name");
        if (!is_identifier(name)) fail(it->first, "vars." + name, "a var name is letters, digits, '_' and '-'");
        std::string value = scalar(it->second, "vars." + name, "a scalar value");
        vars_[name] = Located{value, at(it->second), ""};
      }
    }
  }
}

// One node as written: its type, params (substituted, parsed, checked) and files; its inputs are
// kept as written until every node is known.
GraphNode Loader::read_node(const YAML::Node& key, const YAML::Node& body) {
  std::string id = scalar(key, "nodes", "a node id");
  const std::string path = "nodes." + id;
  if (!is_identifier(id) || id.find('-') != std::string::npos)
    fail(key, path, "a node id is letters, digits and '_', not starting with a digit");
  expect_map(body, path);
  check_keys(body, path, {"type", "in", "params", "doc"});
  if (!body["type"]) fail(body, path, "missing key \"type\"");
  std::string type_name = scalar(body["type"], path + ".type", "a node type name");
  const NodeType* type = registry_.find(type_name);
  if (!type)
    fail(body["type"], path + ".type",
         fmt::format("unknown node type \"{}\"{}; `isoring nodes` lists them", type_name,
                     did_you_mean(type_name, registry_.names())));

  GraphNode node;
  node.id = id;
  node.type = type;
  node.where = at(key);
  std::vector<std::string> param_names;
  for (const auto& p : type->params) param_names.push_back(p.name);

  std::map<std::string, Located> given;
  if (const YAML::Node params = body["params"]; params && !params.IsNull()) {
    expect_map(params, path + ".params");
    for (auto p = params.begin(); p != params.end(); ++p) {
      std::string name = scalar(p->first, path + ".params", "a param name");
      if (!type->param(name))
        fail(p->first, path + ".params." + name,
             fmt::format("unknown param \"{}\" of node type {}{}; `isoring describe {}` lists them", name, type_name,
                         did_you_mean(name, param_names), type_name));
      given[name] = Located{scalar(p->second, path + ".params." + name, "a scalar value"), at(p->second), ""};
    }
  }
  if (auto o = param_overrides_.find(id); o != param_overrides_.end()) {
    for (const auto& [name, value] : o->second) {
      if (!type->param(name))
        fail(SourceLocation{kCommandLine, 0, 0}, id + "." + name,
             fmt::format("unknown param \"{}\" of node type {}{}", name, type_name, did_you_mean(name, param_names)));
      given[name] = Located{value, SourceLocation{kCommandLine, 0, 0}, "command line"};
    }
  }
  for (const auto& [name, located] : given) param_where_[id][name] = located.where;
  for (const auto& spec : type->params) {
    auto g = given.find(spec.name);
    if (g == given.end()) {
      node.params.set(spec.name, spec.default_value);
      continue;
    }
    const std::string key_path = path + ".params." + spec.name;
    used_override_.clear();
    std::string text = substitute(g->second, key_path);
    auto parsed = parse_param(spec, text);
    if (auto* err = std::get_if<std::string>(&parsed)) {
      std::string hint;
      if (spec.kind == ParamKind::choice) hint = did_you_mean(text, spec.choices);
      std::string via = text != g->second.text ? fmt::format(" (from \"{}\")", g->second.text) : "";
      if (!used_override_.empty()) via += fmt::format(" (var {} was set on the command line)", used_override_);
      fail(g->second.where, key_path, *err + via + hint);
    }
    node.params.set(spec.name, std::get<ParamValue>(parsed));
    node.given[spec.name] = {g->second.text, g->second.where};
  }

  // Files the node writes: none may overwrite the run's own files or another node's.
  for (const auto& spec : type->params) {
    if (!spec.output_file) continue;
    const std::string& name = node.params.string(spec.name);
    if (name.empty() || (!spec.written_if.empty() && !node.params.boolean(spec.written_if))) continue;
    const auto g = given.find(spec.name);
    const SourceLocation where = g == given.end() ? node.where : g->second.where;
    const std::string key_path = path + ".params." + spec.name;
    if (const std::string why = output_file_problem(name); !why.empty())
      fail(where, key_path, fmt::format("output file \"{}\": {}", name, why));
    const auto [claimed, fresh] = output_files_.emplace(name, key_path);
    if (!fresh)
      fail(where, key_path,
           fmt::format("output file \"{}\" is written by {} already; give each one its own name", name,
                       claimed->second));
  }

  std::vector<PendingInput> inputs;
  if (const YAML::Node in = body["in"]; in && !in.IsNull()) {
    expect_map(in, path + ".in");
    std::vector<std::string> port_names;
    for (const auto& p : type->inputs) port_names.push_back(p.name);
    for (auto p = in.begin(); p != in.end(); ++p) {
      std::string port = scalar(p->first, path + ".in", "an input port name");
      if (!type->input(port))
        fail(p->first, path + ".in." + port,
             fmt::format("node type {} has no input port \"{}\"{}", type_name, port,
                         port_hint(port, port_names, "inputs")));
      std::string ref = scalar(p->second, path + ".in." + port, "a reference NODE.PORT");
      inputs.push_back({port, ref, at(p->second)});
    }
  }
  pending_.push_back(std::move(inputs));
  ids_.push_back(id);
  return node;
}

void Loader::bind_inputs(Graph& graph) const {
  std::map<std::string, int> index_of_id;
  for (size_t i = 0; i < ids_.size(); ++i) index_of_id.emplace(ids_[i], static_cast<int>(i));
  // Bind inputs, checking references and types.
  for (size_t i = 0; i < graph.nodes.size(); ++i) {
    GraphNode& node = graph.nodes[i];
    const std::string path = "nodes." + node.id;
    for (const auto& spec : node.type->inputs) {
      auto p = std::find_if(pending_[i].begin(), pending_[i].end(),
                            [&](const PendingInput& x) { return x.port == spec.name; });
      if (p == pending_[i].end())
        fail(node.where, path + ".in",
             fmt::format("missing input \"{}\" ({}) of node type {}", spec.name, spec.type_name, node.type->name));
      const std::string key_path = path + ".in." + spec.name;
      size_t dot = p->ref.find('.');
      if (dot == std::string::npos || dot == 0 || dot + 1 == p->ref.size())
        fail(p->where, key_path, fmt::format("expected NODE.PORT, got \"{}\"", p->ref));
      std::string producer_id = p->ref.substr(0, dot);
      std::string producer_port = p->ref.substr(dot + 1);
      const auto found = index_of_id.find(producer_id);
      if (found == index_of_id.end())
        fail(p->where, key_path, fmt::format("unknown node \"{}\"{}", producer_id, did_you_mean(producer_id, ids_)));
      const int producer = found->second;
      const NodeType* ptype = graph.nodes[producer].type;
      const PortSpec* out = ptype->output(producer_port);
      if (!out) {
        std::vector<std::string> names;
        for (const auto& o : ptype->outputs) names.push_back(o.name);
        fail(p->where, key_path,
             fmt::format("node \"{}\" ({}) has no output port \"{}\"{}", producer_id, ptype->name, producer_port,
                         port_hint(producer_port, names, "outputs")));
      }
      if (out->type != spec.type)
        fail(p->where, key_path,
             fmt::format("type mismatch: {} gives {}, but input \"{}\" of {} takes {}", p->ref, out->type_name,
                         spec.name, node.type->name, spec.type_name));
      int port_index = static_cast<int>(out - ptype->outputs.data());
      node.inputs.push_back(InputBinding{spec.name, producer, producer_port, port_index});
    }
  }
}

void Loader::sort_nodes(Graph& graph) const {
  // Dependence order, stable in file order; a cycle is an error at the node it closes on.
  const size_t n = graph.nodes.size();
  std::vector<std::vector<int>> producers(n);
  for (size_t i = 0; i < n; ++i)
    for (const auto& in : graph.nodes[i].inputs) producers[i].push_back(in.producer);
  const TopoOrder sorted_order = topological_order(producers);
  if (!sorted_order.cycle.empty()) {
    std::string text;
    for (int i : sorted_order.cycle) text += graph.nodes[i].id + " -> ";
    text += graph.nodes[sorted_order.cycle.front()].id;
    const GraphNode& last = graph.nodes[sorted_order.cycle.back()];
    fail(last.where, "nodes." + last.id, "cycle: " + text);
  }
  const std::vector<int>& order = sorted_order.order;
  std::vector<int> new_index(n);
  for (size_t k = 0; k < n; ++k) new_index[order[k]] = static_cast<int>(k);
  std::vector<GraphNode> sorted;
  for (int i : order) sorted.push_back(std::move(graph.nodes[i]));
  for (auto& node : sorted)
    for (auto& in : node.inputs) in.producer = new_index[in.producer];
  graph.nodes = std::move(sorted);
}

void Loader::check_contracts(const Graph& graph) const {
  // Contracts among params and across nodes, now that every binding is known.
  for (size_t i = 0; i < graph.nodes.size(); ++i) {
    const GraphNode& node = graph.nodes[i];
    if (!node.type->check) continue;
    const auto problem = node.type->check(ContractView(graph, static_cast<int>(i)));
    if (!problem) continue;
    // At the param's own line when the file or the command line set it, else at the node.
    SourceLocation where = node.where;
    if (const auto written = param_where_.find(node.id); written != param_where_.end())
      if (const auto w = written->second.find(problem->param); w != written->second.end()) where = w->second;
    fail(where, "nodes." + node.id + ".params." + problem->param, problem->message);
  }
}

}  // namespace

std::string read_graph_file(const std::string& path) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec))
    throw GraphError(SourceLocation{path, 0, 0}, "", "is a directory, not a graph file");
  if (!std::filesystem::exists(path, ec)) throw GraphError(SourceLocation{path, 0, 0}, "", "no such graph file");
  if (std::filesystem::is_fifo(path, ec))
    throw GraphError(SourceLocation{path, 0, 0}, "", "is a FIFO (named pipe), not a graph file; give a regular file");
  if (!std::filesystem::is_regular_file(path, ec))
    throw GraphError(SourceLocation{path, 0, 0}, "", "is not a regular file (a device or a socket), not a graph file");
  if (const auto size = std::filesystem::file_size(path, ec);
      !ec && size > static_cast<std::uintmax_t>(kMaxGraphFileBytes))
    throw GraphError(
        SourceLocation{path, 0, 0}, "",
        fmt::format("the graph file has {} bytes, over the limit of {} MiB", size, kMaxGraphFileBytes >> 20));
  std::ifstream in(path, std::ios::binary);
  if (!in) throw GraphError(SourceLocation{path, 0, 0}, "", "cannot open the graph file");
  std::ostringstream text;
  text << in.rdbuf();
  if (in.bad()) throw GraphError(SourceLocation{path, 0, 0}, "", "cannot read the graph file");
  return text.str();
}

Graph load_graph_file(const std::string& path, const std::vector<std::string>& overrides, const Registry& registry) {
  return load_graph_text(read_graph_file(path), path, overrides, registry);
}

Graph load_graph_text(const std::string& text, const std::string& file_name, const std::vector<std::string>& overrides,
                      const Registry& registry) {
  return Loader(file_name, registry).load(text, overrides);
}

}  // namespace isoring::engine
