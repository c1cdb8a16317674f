// `isoring bench-geodesic MESH`: time and accuracy of the geodesic methods on one mesh, as a table.
#pragma once

#include <string>

namespace isoring::cli {

// Prints the table to stdout; returns the exit code.
int bench_geodesic(const std::string& mesh_path, int sources, double radius);

}  // namespace isoring::cli
