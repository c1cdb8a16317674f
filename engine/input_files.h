// The files a graph reads: every existing regular file that a node's string param names (a mesh
// path, "sym:FILE", "vts:A.vts,B.vts"), with its content's SHA-256. Cache keys stamp params with these
// digests; run and sweep folders record them, so a later resume or a reader can tell that an input
// changed.
#pragma once

#include "engine/graph.h"

#include <set>
#include <string>
#include <vector>

namespace isoring::engine {

// The file names a string param's value may name: the whole value, and the pieces of a spec after its
// "word:" prefix and between commas. Names need not exist.
std::vector<std::string> named_files(const std::string& value);

struct InputFile {
  std::string path;      // as the param gives it
  std::string absolute;  // made absolute against the working directory
  std::string sha256;
  std::string used_by;  // the first "node.param" that names it
};

// The existing input files of the graphs, each once, in the order first named. Output-file params
// (exports) are left out.
std::vector<InputFile> input_files(const std::vector<const Graph*>& graphs);

// Every name the graphs' string params may read a file from, existing or not (no file is opened).
std::set<std::string> input_names(const std::vector<const Graph*>& graphs);

}  // namespace isoring::engine
