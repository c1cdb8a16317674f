#include "engine/provenance.h"

#include "engine/file_hash.h"
#include "engine/input_files.h"

#include "isoring_build_info.h"  // generated at build time (cmake/build_info.cmake)

#include <oneapi/tbb/info.h>
#include <unistd.h>

#include <ctime>
#include <filesystem>
#include <map>

namespace isoring::engine {

const char* build_commit() { return ISORING_GIT_COMMIT; }

namespace {
std::string utc_now() {
  const std::time_t now = std::time(nullptr);
  std::tm tm{};
  gmtime_r(&now, &tm);
  char text[32];
  std::strftime(text, sizeof text, "%Y-%m-%dT%H:%M:%SZ", &tm);
  return text;
}

std::string absolute(const std::string& path) {
  std::error_code ec;
  const auto a = std::filesystem::absolute(path, ec);
  return ec ? path : a.lexically_normal().string();
}
}  // namespace

nlohmann::json provenance(const std::vector<const Graph*>& graphs, const std::string& graph_file,
                          const std::string& command_line, int threads) {
  std::map<std::string, int> versions;
  for (const Graph* g : graphs)
    for (const auto& node : g->nodes) versions[node.type->name] = node.type->version;
  nlohmann::json inputs = nlohmann::json::array();
  for (const auto& f : input_files(graphs))
    inputs.push_back({{"path", f.path}, {"absolute", f.absolute}, {"sha256", f.sha256}, {"used_by", f.used_by}});
  std::error_code ec;
  const auto cwd = std::filesystem::current_path(ec);
  char host[256] = "";
  ::gethostname(host, sizeof host - 1);
  nlohmann::json graph{{"path", graph_file}, {"absolute", absolute(graph_file)}};
  if (std::string digest = file_content_hash(graph_file); !digest.empty()) graph["sha256"] = digest;
  return {{"isoring_version", ISORING_VERSION},
          {"git_commit", build_commit()},
          {"command_line", command_line},
          {"working_directory", ec ? "" : cwd.string()},
          {"host", host},
          {"started", utc_now()},
          {"threads", {{"requested", threads}, {"used", threads > 0 ? threads : tbb::info::default_concurrency()}}},
          {"graph_file", graph},
          {"node_types", versions},
          {"inputs", inputs}};
}

}  // namespace isoring::engine
