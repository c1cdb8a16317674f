#include "algorithms/matching/map_margin.h"

#include <algorithm>
#include <limits>
#include <stdexcept>

namespace isoring::map_margin {

std::optional<Margin> margin(const Runs& runs, double winner_score, const std::vector<int>& winner_targets,
                             const Surface& target, double apart) {
  const auto& scores = *runs.scores;
  const auto& admissible = *runs.admissible;
  const auto& maps = *runs.sample_targets;
  if (admissible.size() != scores.size() || maps.size() != scores.size())
    throw std::invalid_argument("map_margin: one score, admissibility and sample map per run are needed");
  const int n = target.n_vertices();
  auto position = [&](int v) -> const Vec3& {
    if (v < 0 || v >= n) throw std::invalid_argument("map_margin: a target vertex id is out of range");
    return target.positions[static_cast<size_t>(v)];
  };
  const bool any_admissible = std::any_of(admissible.begin(), admissible.end(), [](char a) { return a != 0; });
  Margin out;
  double best = std::numeric_limits<double>::infinity();
  for (size_t r = 0; r < scores.size(); ++r) {
    if (any_admissible && !admissible[r]) continue;
    if (maps[r].size() != winner_targets.size())
      throw std::invalid_argument("map_margin: a run maps another number of samples than the winner");
    double distance = 0;
    for (size_t i = 0; i < winner_targets.size(); ++i)
      distance += (position(maps[r][i]) - position(winner_targets[i])).norm();
    if (winner_targets.empty() || distance / static_cast<double>(winner_targets.size()) <= apart) continue;
    ++out.competitors;
    best = std::min(best, scores[r]);
  }
  if (out.competitors == 0) return std::nullopt;
  out.gap = best - winner_score;
  return out;
}

}  // namespace isoring::map_margin
