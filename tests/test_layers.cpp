// The layers of docs/architecture.md, held by a test: no #include runs back up. algorithms/ includes
// only algorithms/; engine/ only engine/; nodes/ engine/ and algorithms/; reports/ engine/. The command
// line (engine/cli/) and the library's front door (api/) sit on top and may include any layer.
#include "node_runner.h"
#include "process.h"

#include <doctest/doctest.h>

#include <filesystem>
#include <map>
#include <regex>
#include <set>
#include <sstream>
#include <string>

namespace fs = std::filesystem;

TEST_CASE("no include runs back up the layers: algorithms <- engine, nodes, reports") {
  const std::map<std::string, std::set<std::string>> may_include = {
      {"algorithms", {"algorithms"}},
      {"engine", {"engine"}},
      {"nodes", {"nodes", "engine", "algorithms"}},
      {"reports", {"reports", "engine"}},
  };
  const std::regex include(R"re(^\s*#\s*include\s*"([a-z_]+)/)re");
  int files = 0;
  for (const auto& [layer, allowed] : may_include) {
    for (const auto& entry : fs::recursive_directory_iterator(isoring::testing::source_dir() / layer)) {
      const fs::path& path = entry.path();
      if (path.extension() != ".h" && path.extension() != ".cpp") continue;
      const std::string relative = fs::relative(path, isoring::testing::source_dir()).string();
      if (relative.rfind("engine/cli/", 0) == 0) continue;
      ++files;
      std::istringstream text(isoring::testing::read_text(path));
      int line_number = 0;
      for (std::string line; std::getline(text, line);) {
        ++line_number;
        std::smatch m;
        if (std::regex_search(line, m, include) &&
            (m[1] == "algorithms" || m[1] == "engine" || m[1] == "nodes" || m[1] == "reports" || m[1] == "api"))
          CHECK_MESSAGE(allowed.count(m[1]) == 1, relative, ":", line_number, ": ", layer, "/ includes ", m[1].str(),
                        "/");
      }
    }
  }
  CHECK(files > 150);
}
