// `isoring compare A B`: two run folders (metrics.json) or two sweep folders (results.jsonl), their
// metrics side by side with the difference B - A, as `dvc metrics diff` prints them. Sweeps are
// matched point by point on their ids, with a summary over the points both finished.
#pragma once

#include <filesystem>
#include <string>

namespace isoring::reports {

// The table as text. `metric` chooses the sweep comparison's metric (empty: best_error when the rows
// have it). Throws std::runtime_error naming a folder that is neither kind, or two of different kinds.
std::string compare_folders(const std::filesystem::path& a, const std::filesystem::path& b, const std::string& metric);

}  // namespace isoring::reports
