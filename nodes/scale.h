// Scale-free lengths: node params measured in units of sqrt(surface area) unless asked otherwise,
// so one graph fits meshes of any size.
#pragma once

#include "algorithms/geometry/surface.h"
#include "engine/param.h"

#include <string>

namespace isoring::nodes {

// The `units` param that goes with relative lengths: relative (x sqrt(area)) or absolute (mesh units).
engine::ParamSpec units_param();

// The param `name` in mesh units, reading the node's `units` param.
double to_absolute(const engine::Params& params, const std::string& name, const Surface& surface);

}  // namespace isoring::nodes
