// Runs graphs from YAML snippets so node tests stay short (like MediaPipe's CalculatorRunner).
#pragma once

#include "engine/executor.h"
#include "engine/graph_loader.h"

#include <filesystem>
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
};

// `yaml` is the `nodes:` mapping's content or a whole graph file (when it has a `nodes:` key).
inline SnippetRun run_snippet(const std::string& yaml, const std::vector<std::string>& overrides = {},
                              int threads = 0, const std::filesystem::path& run_dir = {}) {
  const bool whole = yaml.find("nodes:") != std::string::npos;
  std::string text = whole ? yaml : "nodes:\n" + yaml;
  SnippetRun run{engine::load_graph_text(text, "snippet.yaml", overrides), {}};
  engine::RunOptions options;
  options.threads = threads;
  options.run_dir = run_dir;
  run.result = engine::execute(run.graph, options);
  return run;
}

// The repository's root, for graphs/ and docs/, and ../shared/data beside it.
inline std::filesystem::path source_dir() { return ISORING_SOURCE_DIR; }

// ../shared/data relative to the repository root, or empty when it is not there.
inline std::filesystem::path shared_data() {
  auto p = source_dir() / ".." / "shared" / "data";
  return std::filesystem::exists(p) ? std::filesystem::canonical(p) : std::filesystem::path();
}

}  // namespace isoring::testing
