// report.html of a run folder: the pictures the nodes wrote, the metrics, the cumulative error curve,
// an interactive view of the matches and each node's status and time. One self-contained file.
#pragma once

#include "engine/folder_reports.h"

#include <string>

namespace isoring::reports {

std::string run_report_html(const engine::RunReport& report);

}  // namespace isoring::reports
