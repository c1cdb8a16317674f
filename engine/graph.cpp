#include "engine/graph.h"

#include <fmt/format.h>
#include <yaml-cpp/yaml.h>

namespace isoring::engine {

namespace {
std::string format_error(const SourceLocation& where, const std::string& key_path, const std::string& message) {
  std::string place = where.file.empty() ? "<graph>" : where.file;
  if (where.line > 0) place += fmt::format(":{}:{}", where.line, where.column);
  return fmt::format("{}: error: {}{}", place, key_path.empty() ? "" : key_path + ": ", message);
}
}  // namespace

GraphError::GraphError(SourceLocation where, std::string key_path, std::string message)
    : std::runtime_error(format_error(where, key_path, message)),
      where_(std::move(where)),
      key_path_(std::move(key_path)),
      message_(std::move(message)) {}

int Graph::index_of(const std::string& id) const {
  for (size_t i = 0; i < nodes.size(); ++i)
    if (nodes[i].id == id) return static_cast<int>(i);
  return -1;
}

std::string Graph::resolved_yaml() const {
  YAML::Emitter out;
  out << YAML::BeginMap;
  out << YAML::Key << "graph" << YAML::Value << name;
  if (!description.empty()) out << YAML::Key << "description" << YAML::Value << description;
  if (!vars.empty()) {
    out << YAML::Key << "vars" << YAML::Value << YAML::BeginMap;
    for (const auto& [k, v] : vars) out << YAML::Key << k << YAML::Value << v;
    out << YAML::EndMap;
  }
  out << YAML::Key << "nodes" << YAML::Value << YAML::BeginMap;
  for (const auto& node : nodes) {
    out << YAML::Key << node.id << YAML::Value << YAML::BeginMap;
    out << YAML::Key << "type" << YAML::Value << node.type->name;
    if (!node.inputs.empty()) {
      out << YAML::Key << "in" << YAML::Value << YAML::Flow << YAML::BeginMap;
      for (const auto& in : node.inputs)
        out << YAML::Key << in.port << YAML::Value << nodes[in.producer].id + "." + in.producer_port;
      out << YAML::EndMap;
    }
    if (!node.params.all().empty()) {
      out << YAML::Key << "params" << YAML::Value << YAML::Flow << YAML::BeginMap;
      for (const auto& [k, v] : node.params.all()) out << YAML::Key << k << YAML::Value << to_string(v);
      out << YAML::EndMap;
    }
    out << YAML::EndMap;
  }
  out << YAML::EndMap;
  out << YAML::EndMap;
  return std::string(out.c_str()) + "\n";
}

}  // namespace isoring::engine
