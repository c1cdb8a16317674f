// The cheap checks of a graph's inputs, before any node runs: each param whose type declares
// ParamSpec::check_input (a mesh path exists, a ground-truth spec parses and names existing files).
// A missing file is then reported at once, naming the var that gave it, instead of by the node that
// reads it after every other node ran.
#pragma once

#include "engine/graph.h"

namespace isoring::engine {

// Throws GraphError at the param's place: "nodes.src.params.path: no such file "x.off" (var source,
// set on the command line)".
void check_inputs(const Graph& graph);

}  // namespace isoring::engine
