#include "engine/registry.h"

#include <stdexcept>

namespace isoring::engine {

namespace {
template <class T>
const T* find_named(const std::vector<T>& items, const std::string& name) {
  for (const auto& item : items)
    if (item.name == name) return &item;
  return nullptr;
}
}  // namespace

const PortSpec* NodeType::input(const std::string& port) const { return find_named(inputs, port); }
const PortSpec* NodeType::output(const std::string& port) const { return find_named(outputs, port); }
const ParamSpec* NodeType::param(const std::string& name) const { return find_named(params, name); }

Registry& Registry::global() {
  static Registry registry;
  return registry;
}

void Registry::add(NodeType type) {
  if (types_.count(type.name)) throw std::logic_error("node type '" + type.name + "' registered twice");
  std::string name = type.name;
  types_.emplace(std::move(name), std::move(type));
}

const NodeType* Registry::find(const std::string& name) const {
  auto it = types_.find(name);
  return it == types_.end() ? nullptr : &it->second;
}

std::vector<std::string> Registry::names() const {
  std::vector<std::string> out;
  for (const auto& [name, _] : types_) out.push_back(name);
  return out;
}

ParamSpec real_param(std::string name, double def, std::string doc, std::optional<double> min,
                     std::optional<double> max, bool min_exclusive) {
  ParamSpec s;
  s.name = std::move(name);
  s.kind = ParamKind::real;
  s.default_value = def;
  s.min = min;
  s.max = max;
  s.min_exclusive = min_exclusive;
  s.doc = std::move(doc);
  return s;
}

ParamSpec int_param(std::string name, std::int64_t def, std::string doc, std::optional<double> min,
                    std::optional<double> max) {
  ParamSpec s;
  s.name = std::move(name);
  s.kind = ParamKind::integer;
  s.default_value = def;
  s.min = min;
  s.max = max;
  s.doc = std::move(doc);
  return s;
}

ParamSpec bool_param(std::string name, bool def, std::string doc) {
  ParamSpec s;
  s.name = std::move(name);
  s.kind = ParamKind::boolean;
  s.default_value = def;
  s.doc = std::move(doc);
  return s;
}

ParamSpec string_param(std::string name, std::string def, std::string doc) {
  ParamSpec s;
  s.name = std::move(name);
  s.kind = ParamKind::string;
  s.default_value = std::move(def);
  s.doc = std::move(doc);
  return s;
}

ParamSpec output_file_param(std::string name, std::string def, std::string doc, std::string written_if) {
  ParamSpec s = string_param(std::move(name), std::move(def), std::move(doc));
  s.output_file = true;
  s.written_if = std::move(written_if);
  return s;
}

ParamSpec choice_param(std::string name, std::string def, std::vector<std::string> choices, std::string doc) {
  ParamSpec s;
  s.name = std::move(name);
  s.kind = ParamKind::choice;
  s.default_value = std::move(def);
  s.choices = std::move(choices);
  s.doc = std::move(doc);
  return s;
}

}  // namespace isoring::engine
