// What a sweep read, pinned in its folder's sweep.json: the graph file's SHA-256 (its text is kept as
// graph.yaml beside it) and every input file's SHA-256. A resume compares them with the files as they
// are now and refuses when one changed, so results.csv never mixes rows of two graphs or two meshes.
#pragma once

#include "engine/sweep_plan.h"

#include <nlohmann/json.hpp>

#include <filesystem>
#include <vector>

namespace isoring::engine {

// {"graph_sha256": ..., "inputs": [{"path", "absolute", "sha256", "used_by"}, ...]}
nlohmann::json sweep_pins(const SweepPlan& plan);

// Throws std::runtime_error saying which file changed and how to go on when `recorded` (an earlier
// sweep_pins of the sweep in `dir`) differs from `now`: the graph file, or an input file that a point
// in `kept` (the points whose rows a resume keeps) reads. Inputs only failed points read may change:
// fixing them is what a resume is for. Pins an older folder lacks are not checked.
void check_pins(const nlohmann::json& recorded, const nlohmann::json& now, const SweepPlan& plan,
                const std::vector<const SweepPoint*>& kept, const std::filesystem::path& dir);

}  // namespace isoring::engine
