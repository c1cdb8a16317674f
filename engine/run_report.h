// report.html of a run folder: the pictures the nodes wrote, the metrics, the cumulative error curve,
// an interactive view of the matches and each node's status and time. One self-contained file.
#pragma once

#include "engine/executor.h"

#include <filesystem>
#include <string>

namespace isoring::engine {

struct RunReport {
  std::string graph_name, description, command_line;
  std::filesystem::path dir;  // the run folder, where the nodes' files are
  const RunResult* result = nullptr;
};

std::string run_report_html(const RunReport& report);

}  // namespace isoring::engine
