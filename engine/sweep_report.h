// report.html of a sweep folder: the error against each swept parameter (every point, and per value
// the best and the median, as slices through the grid; thesis figure 6.5), the best points and the
// failures. One self-contained file, rewritten when the sweep ends or stops.
#pragma once

#include "engine/sweep.h"

#include <nlohmann/json.hpp>

#include <string>
#include <vector>

namespace isoring::engine {

// `rows` are results.jsonl's rows.
std::string sweep_report_html(const SweepPlan& plan, const std::vector<nlohmann::json>& rows, const SweepSummary& summary,
                              const std::string& command_line);

}  // namespace isoring::engine
