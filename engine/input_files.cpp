#include "engine/input_files.h"

#include "engine/file_hash.h"

#include <filesystem>

namespace isoring::engine {

std::vector<std::string> named_files(const std::string& value) {
  std::vector<std::string> names{value};
  const size_t colon = value.find(':');
  if (colon != std::string::npos) {
    const std::string rest = value.substr(colon + 1);
    for (size_t start = 0;;) {
      const size_t comma = rest.find(',', start);
      names.push_back(rest.substr(start, comma == std::string::npos ? std::string::npos : comma - start));
      if (comma == std::string::npos) break;
      start = comma + 1;
    }
  }
  return names;
}

namespace {
// Calls f(file, "node.param") for each name a string param (not an output file) may read.
template <class F>
void for_each_name(const std::vector<const Graph*>& graphs, F&& f) {
  for (const Graph* graph : graphs)
    for (const auto& node : graph->nodes)
      for (const auto& [name, value] : node.params.all()) {
        const auto* text = std::get_if<std::string>(&value);
        const ParamSpec* spec = node.type->param(name);
        if (!text || text->empty() || (spec && spec->output_file)) continue;
        for (const auto& file : named_files(*text))
          if (!file.empty()) f(file, node.id + "." + name);
      }
}
}  // namespace

std::vector<InputFile> input_files(const std::vector<const Graph*>& graphs) {
  std::vector<InputFile> files;
  std::set<std::string> seen;
  for_each_name(graphs, [&](const std::string& file, const std::string& used_by) {
    if (!seen.insert(file).second) return;
    std::string digest = file_content_hash(file);
    if (digest.empty()) return;
    std::error_code ec;
    const auto absolute = std::filesystem::absolute(file, ec).lexically_normal();
    files.push_back({file, ec ? file : absolute.string(), std::move(digest), used_by});
  });
  return files;
}

std::set<std::string> input_names(const std::vector<const Graph*>& graphs) {
  std::set<std::string> names;
  for_each_name(graphs, [&](const std::string& file, const std::string&) { names.insert(file); });
  return names;
}

}  // namespace isoring::engine
