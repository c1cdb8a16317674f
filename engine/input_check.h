// The cheap checks of the inputs of a graph, or of every point of a sweep, before any node runs: each
// param whose type declares ParamSpec::check_input (a mesh path exists, a ground-truth spec parses and
// names existing files).
// A missing file is then reported at once, naming the var that gave it, instead of by the node that
// reads it after every other node ran.
#pragma once

#include "engine/graph.h"
#include "engine/sweep_plan.h"

namespace isoring::engine {

// Throws GraphError at the param's place: "nodes.src.params.path: no such file "x.off" (var source,
// set to "x.off")".
void check_inputs(const Graph& graph);

// Every point's, before any point runs; the message names the point.
void check_inputs(const SweepPlan& plan);

}  // namespace isoring::engine
