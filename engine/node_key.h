// Cache keys: a node's output is identified by its type, the type's code version, its resolved params
// and the keys of its inputs, so two nodes with the same key compute the same thing. A string param
// that names existing files (a mesh, "sym:FILE", "vts:A,B") also contributes their contents' SHA-256,
// so an edited mesh is never mistaken for the one cached, even with its size and mtime kept.
#pragma once

#include "engine/graph.h"

#include <string>
#include <vector>

namespace isoring::engine {

// One key per node of the graph, in graph order: 32 hex digits.
std::vector<std::string> node_keys(const Graph& graph);

// Why a node with key `key` could not reuse `previous` (the same node id's earlier instance), in words:
// "radius 0.05 -> 0.06", "input geodesics changed". Empty when nothing differs.
std::string key_difference(const GraphNode& node, const GraphNode& previous, const std::vector<std::string>& input_keys,
                           const std::vector<std::string>& previous_input_keys);

}  // namespace isoring::engine
