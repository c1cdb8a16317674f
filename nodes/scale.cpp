#include "nodes/scale.h"

#include "engine/registry.h"

#include <cmath>

namespace isoring::nodes {

engine::ParamSpec units_param() {
  return engine::choice_param("units", "relative", {"relative", "absolute"},
                              "lengths in units of sqrt(surface area) (relative) or in mesh units (absolute)");
}

double to_absolute(const engine::Params& params, const std::string& name, const Surface& surface) {
  const double value = params.real(name);
  return params.choice<bool>("units", {{"absolute", false}, {"relative", true}}) ? value * std::sqrt(surface.area)
                                                                                 : value;
}

}  // namespace isoring::nodes
