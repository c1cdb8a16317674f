// report.html of a sweep folder: a metric (best_error unless chosen) against each swept parameter
// (every point, and per value the best and the median, as slices through the grid; thesis figure 6.5),
// the table per setting over the pairs and a table crossing two axes (sweep_tables.h), the best
// points and the failures. One self-contained file, rewritten when the sweep ends or stops.
#pragma once

#include "engine/sweep.h"

#include <nlohmann/json.hpp>

#include <string>
#include <vector>

namespace isoring::reports {

// The metric `choices` name, or the default one the rows have ("" when none has a number).
std::string report_metric(const std::vector<nlohmann::json>& rows, const std::string& chosen);

// `rows` are results.jsonl's rows.
std::string sweep_report_html(const engine::SweepPlan& plan, const std::vector<nlohmann::json>& rows,
                              const engine::SweepSummary& summary, const std::string& command_line,
                              const engine::SweepReportChoices& choices = {});

}  // namespace isoring::reports
