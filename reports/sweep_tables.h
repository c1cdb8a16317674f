// A sweep's rows aggregated for the ablation question "which setting is best over the pairs?": one row
// per setting (the values of every axis but `pairs`) with the mean, median, worst (largest) value and
// the count at or under 0.10 of a metric over its points, and a table crossing two axes (the mean over
// everything else). Written to the sweep folder as settings.csv and shown in report.html.
#pragma once

#include "engine/sweep_plan.h"

#include <nlohmann/json.hpp>

#include <optional>
#include <string>
#include <vector>

namespace isoring::reports {

struct SettingStats {
  std::vector<std::string> values;  // one per axis of SettingsTable::axes
  int points = 0;                   // rows with the metric
  int failed = 0;
  double mean = 0, median = 0, worst = 0;
  int at_or_under_010 = 0;
};

struct SettingsTable {
  std::string metric;
  std::vector<std::string> axes;       // every axis but pairs
  std::vector<SettingStats> settings;  // in the sweep's point order
};

// `rows` are results.jsonl's rows.
SettingsTable settings_table(const engine::SweepPlan& plan, const std::vector<nlohmann::json>& rows,
                             const std::string& metric);
std::string settings_csv(const SettingsTable& table);

struct CrossTable {
  std::string metric, row_axis, column_axis;
  std::vector<std::string> row_labels, column_labels;
  std::vector<std::vector<std::optional<double>>> mean;  // [row][column], over the points with the metric
};

// Throws std::runtime_error when an axis is not one of the plan's.
CrossTable cross_table(const engine::SweepPlan& plan, const std::vector<nlohmann::json>& rows,
                       const std::string& metric, const std::string& row_axis, const std::string& column_axis);

// The mean of numbers, and the median (the middle one, or the mean of the two middle ones).
double mean_of(const std::vector<double>& v);
double median_of(std::vector<double> v);

}  // namespace isoring::reports
