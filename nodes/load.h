// load: a mesh file or a procedural shape -> Mesh.
#pragma once

#include "engine/context.h"
#include "nodes/types.h"

#include <memory>
#include <string>

namespace isoring::nodes {

// Reads and validates `path` (or makes builtin:NAME); problems raise engine::NodeError naming the
// file. Warnings (several components, boundaries, zero-area faces) go to `ctx` when given.
std::shared_ptr<Mesh> load_mesh(const std::string& path, engine::NodeContext* ctx = nullptr);

}  // namespace isoring::nodes
