// Where a run or sweep came from, recorded as provenance.json in its folder: the isoring version and
// the git commit it was built from, the full command line and working directory, the threads, each
// node type's code version, and the graph file and every input file with its absolute path and
// SHA-256 (`sha256sum` gives the same digests), so a reader can reproduce it or see what differs.
#pragma once

#include "engine/graph.h"

#include <nlohmann/json.hpp>

#include <string>
#include <vector>

namespace isoring::engine {

// The commit the binary was built from ("unknown" without git or outside a checkout), with "-dirty"
// when tracked files had changes.
const char* build_commit();

// `threads` is the option given (0: all cores); the record also says how many that was.
nlohmann::json provenance(const std::vector<const Graph*>& graphs, const std::string& graph_file,
                          const std::string& command_line, int threads);

}  // namespace isoring::engine
