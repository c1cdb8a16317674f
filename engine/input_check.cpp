#include "engine/input_check.h"

#include <fmt/format.h>

#include <algorithm>

namespace isoring::engine {

namespace {
// " (var source, set on the command line)" when the value came from a var.
std::string origin(const Graph& graph, const std::string& text) {
  const size_t open = text.find("${");
  if (open == std::string::npos) return "";
  const size_t close = text.find('}', open);
  if (close == std::string::npos) return "";
  const std::string var = text.substr(open + 2, close - open - 2);
  for (const auto& o : graph.overrides)
    if (o.rfind(var + "=", 0) == 0) return fmt::format(" (var {}, set to \"{}\")", var, o.substr(var.size() + 1));
  const auto it = graph.vars.find(var);
  return it == graph.vars.end() ? "" : fmt::format(" (var {}, \"{}\")", var, it->second);
}
}  // namespace

void check_inputs(const Graph& graph) {
  for (const auto& node : graph.nodes)
    for (const auto& spec : node.type->params) {
      if (!spec.check_input) continue;
      const auto* value = std::get_if<std::string>(&node.params.all().at(spec.name));
      if (!value) continue;
      const std::string problem = spec.check_input(*value);
      if (problem.empty()) continue;
      const auto given = node.given.find(spec.name);
      const SourceLocation where = given == node.given.end() ? node.where : given->second.second;
      throw GraphError(where, "nodes." + node.id + ".params." + spec.name,
                       problem + (given == node.given.end() ? "" : origin(graph, given->second.first)));
    }
}

void check_inputs(const SweepPlan& plan) {
  const bool pairs = std::any_of(plan.axes.begin(), plan.axes.end(), [](const auto& a) { return a.name == "pairs"; });
  for (const auto& point : plan.points) {
    try {
      check_inputs(point.graph);
    } catch (const GraphError& e) {
      // A mesh that a pairs line names is missing: perhaps the list lives away from the meshes.
      const bool mesh = pairs && e.key_path().ends_with(".params.path");
      throw GraphError(e.where(), e.key_path(),
                       (point.id.empty() ? "" : "sweep point " + point.id + ": ") + e.message() +
                           (mesh ? "; a pairs file's meshes are looked for beside it unless its dir is given: "
                                   "pairs='{file: FILE, dir: FOLDER}'"
                                 : ""));
    }
  }
}

}  // namespace isoring::engine
