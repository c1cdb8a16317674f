#include "engine/node_key.h"

#include "engine/file_hash.h"
#include "engine/input_files.h"

#include <fmt/format.h>

#include <cstdint>
#include <vector>

namespace isoring::engine {

namespace {

// FNV-1a with two offset bases gives 128 bits: stable across runs and platforms (std::hash is not),
// which the on-disk cache needs.
std::string hash128(const std::string& text) {
  std::uint64_t a = 14695981039346656037ull, b = 0x6c62272e07bb0142ull;
  for (unsigned char c : text) {
    a = (a ^ c) * 1099511628211ull;
    b = (b ^ c) * 1099511628211ull;
    b ^= b >> 29;
  }
  return fmt::format("{:016x}{:016x}", a, b);
}

// The contents of every file a string param names (input_files.h).
std::string file_stamp(const std::string& value) {
  std::string stamp;
  for (const auto& name : named_files(value))
    if (std::string digest = file_content_hash(name); !digest.empty()) stamp += "@" + digest;
  return stamp;
}

}  // namespace

std::vector<std::string> node_keys(const Graph& graph) {
  std::vector<std::string> keys(graph.nodes.size());
  for (size_t i = 0; i < graph.nodes.size(); ++i) {
    const GraphNode& node = graph.nodes[i];
    std::string text = fmt::format("{}@{}", node.type->name, node.type->version);
    for (const auto& [name, value] : node.params.all()) {
      text += "|" + name + "=" + to_string(value);
      if (const auto* s = std::get_if<std::string>(&value)) text += file_stamp(*s);
    }
    // Producers come first in graph order, so their keys exist already.
    for (const auto& in : node.inputs) text += "|" + in.port + "<" + keys[in.producer] + "." + in.producer_port;
    keys[i] = hash128(text);
  }
  return keys;
}

std::string key_difference(const GraphNode& node, const GraphNode& previous, const std::vector<std::string>& input_keys,
                           const std::vector<std::string>& previous_input_keys) {
  std::string why;
  auto add = [&why](const std::string& s) { why += (why.empty() ? "" : ", ") + s; };
  for (const auto& [name, value] : node.params.all()) {
    const auto& old = previous.params.all();
    auto it = old.find(name);
    if (it == old.end() || it->second != value)
      add(fmt::format("{} {} -> {}", name, it == old.end() ? "unset" : to_string(it->second), to_string(value)));
  }
  for (size_t k = 0; k < input_keys.size() && k < previous_input_keys.size(); ++k)
    if (input_keys[k] != previous_input_keys[k]) add("input " + node.inputs[k].port + " changed");
  return why;
}

}  // namespace isoring::engine
