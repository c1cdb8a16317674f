// Installs the reports into the engine's run and sweep folders when the library loads, as
// nodes/builtin.cpp fills the registry: every program linked with libisoring gets them.
#include "engine/atomic_file.h"
#include "engine/folder_reports.h"
#include "reports/run_report.h"
#include "reports/sweep_report.h"
#include "reports/sweep_tables.h"

namespace isoring::reports {

namespace {

void write_run_report(const engine::RunReport& report) {
  engine::write_file_atomically(report.dir / "report.html", run_report_html(report));
}

void write_sweep_report(const std::filesystem::path& dir, const engine::SweepReport& report) {
  const auto& rows = *report.rows;
  engine::write_file_atomically(
      dir / "report.html", sweep_report_html(*report.plan, rows, *report.summary, report.command_line, report.choices));
  if (const std::string metric = report_metric(rows, report.choices.metric); !metric.empty())
    engine::write_file_atomically(dir / "settings.csv", settings_csv(settings_table(*report.plan, rows, metric)));
}

const bool installed = (engine::folder_reports() = {write_run_report, write_sweep_report}, true);

}  // namespace

}  // namespace isoring::reports
