// `isoring bench-descriptor SOURCE TARGET TRUTH`: how well the vicinity area descriptor repeats across
// two meshes, whole triangles against partial ones, as a table.
#pragma once

#include <string>

namespace isoring::cli {

int bench_descriptor(const std::string& source, const std::string& target, const std::string& truth, double radius,
                     int rings);

}  // namespace isoring::cli
