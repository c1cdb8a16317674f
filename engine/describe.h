// Text about node types, generated from the registry so it cannot drift from the code.
#pragma once

#include "engine/registry.h"

#include <string>

namespace isoring::engine {

// One line per type: "name: (in: Type, ...) -> (out: Type, ...)  doc"
std::string list_node_types(const Registry& registry);

// Ports, and params with defaults, ranges and docs.
std::string describe_node_type(const NodeType& type);

// The whole registry as a Markdown reference (docs/nodes.md).
std::string node_reference_markdown(const Registry& registry);

}  // namespace isoring::engine
