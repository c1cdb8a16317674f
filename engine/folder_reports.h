// The report files a run folder and a sweep folder end with (report.html; settings.csv for a sweep)
// are made by reports/, the layer above the engine, which installs its writers here when the library
// loads (reports/install.cpp). The engine only calls them: a program linked without reports/ gets the
// folders' data files (metrics.json, nodes.json, results.csv, ...) and no reports.
#pragma once

#include "engine/executor.h"
#include "engine/sweep.h"

#include <nlohmann/json.hpp>

#include <filesystem>
#include <functional>
#include <string>
#include <vector>

namespace isoring::engine {

// What a run's report is made from.
struct RunReport {
  std::string graph_name, description, command_line;
  std::filesystem::path dir;  // the run folder, where the nodes' files are
  const RunResult* result = nullptr;
};

// What a sweep's report is made from; `rows` are results.jsonl's rows, in point order.
struct SweepReport {
  const SweepPlan* plan = nullptr;
  const std::vector<nlohmann::json>* rows = nullptr;
  const SweepSummary* summary = nullptr;
  std::string command_line;
  SweepReportChoices choices;
};

struct FolderReports {
  std::function<void(const RunReport&)> run;  // writes the run's report files into report.dir
  std::function<void(const std::filesystem::path& dir, const SweepReport&)> sweep;  // into the sweep folder
};

// The writers in use (empty functions: none); set once, before any run.
FolderReports& folder_reports();

}  // namespace isoring::engine
