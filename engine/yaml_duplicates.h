// yaml-cpp 0.7 keeps the last of two equal keys without a word; this pass finds them first.
#pragma once

#include <string>

namespace isoring::engine {

// Throws GraphError at the second occurrence of a key repeated within one mapping (for example two
// nodes with the same id, or an input port bound twice). Syntax errors are left to the parser.
void check_duplicate_keys(const std::string& text, const std::string& file_name);

}  // namespace isoring::engine
