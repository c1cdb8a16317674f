// YAML graph files to validated graphs. Validation is complete before anything runs: unknown keys,
// types, params, ports and vars, duplicate keys, bad values, missing or doubly bound inputs, port type
// mismatches and cycles are all refused as GraphError (file:line:col: error: key.path: message).
//
// Overrides (from the command line) are `name=value`:
//   radius=0.06            a var declared under `vars:`
//   desc_src.rings=5       a node param, as NODE.PARAM
//   nodes.desc_src.rings=5 the same; nodes.desc_src.params.rings=5, the key path errors print, too
#pragma once

#include "engine/graph.h"

#include <string>
#include <vector>

namespace isoring::engine {

Graph load_graph_file(const std::string& path, const std::vector<std::string>& overrides = {},
                      const Registry& registry = Registry::global());

// `file_name` is only used in messages.
Graph load_graph_text(const std::string& text, const std::string& file_name,
                      const std::vector<std::string>& overrides = {}, const Registry& registry = Registry::global());

// Graph files over this are refused before they are read (the largest in graphs/ is a few KiB; a sweep's
// long lists go in a pairs file, which has its own 64 MiB limit).
constexpr long long kMaxGraphFileBytes = 4ll << 20;

// YAML nested deeper than this is refused with the place (a graph needs about six levels).
constexpr int kMaxGraphDepth = 64;

// The raw text of a graph file, or a GraphError naming the file when it cannot be read, is not a
// regular file (a FIFO would block, /dev/zero never end) or is over kMaxGraphFileBytes.
std::string read_graph_file(const std::string& path);

}  // namespace isoring::engine
