// A validated graph: node instances with resolved params and typed input bindings, in an order
// where every producer comes before its consumers. Built only by the loader (graph_loader.h).
#pragma once

#include "engine/registry.h"

#include <map>
#include <stdexcept>
#include <string>
#include <vector>

namespace isoring::engine {

struct SourceLocation {
  std::string file;
  int line = 0;    // 1-based; 0 when the place is not in a file (command line)
  int column = 0;  // 1-based
};

// An error a user can act on, printed like a compiler's: file:line:col: error: key.path: message
class GraphError : public std::runtime_error {
 public:
  GraphError(SourceLocation where, std::string key_path, std::string message);
  const SourceLocation& where() const { return where_; }
  const std::string& key_path() const { return key_path_; }
  const std::string& message() const { return message_; }

 private:
  SourceLocation where_;
  std::string key_path_;
  std::string message_;
};

struct InputBinding {
  std::string port;           // the consumer's input port
  int producer = -1;          // index into Graph::nodes
  std::string producer_port;  // the producer's output port
  int producer_port_index = -1;
};

struct GraphNode {
  std::string id;
  const NodeType* type = nullptr;
  Params params;
  std::vector<InputBinding> inputs;  // in the order of type->inputs
  SourceLocation where;
  // For the params the file or the command line gives: the text as written (before ${var}
  // substitution) and its place, so later checks can name the var and place that gave a value.
  std::map<std::string, std::pair<std::string, SourceLocation>> given;
};

struct Graph {
  std::string name;
  std::string description;
  std::string file;
  std::map<std::string, std::string> vars;  // after overrides
  std::vector<std::string> overrides;       // as given on the command line
  std::vector<GraphNode> nodes;             // topologically ordered

  int index_of(const std::string& id) const;  // -1 when absent
  // The graph as YAML with every param resolved (defaults filled in, vars substituted).
  std::string resolved_yaml() const;
};

}  // namespace isoring::engine
