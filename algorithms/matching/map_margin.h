// How clearly a winning map won, read without ground truth: the ranking gap between the winner and the
// best competing run that ended somewhere else (its samples' images, on average, farther than `apart`
// from the winner's, in space on the target). Where several starts end in one basin the competition
// is between basins, not between runs that agree. A small gap says that a map in another basin scored
// nearly as well: on the 151 tosca5k pairs, the quarter of pairs with the smallest gaps held most of
// those with a dense direct error above 0.06 (docs/results.md).
#pragma once

#include "algorithms/geometry/surface.h"

#include <optional>
#include <vector>

namespace isoring::map_margin {

struct Runs {
  const std::vector<double>* scores = nullptr;                    // per run, lower is better
  const std::vector<char>* admissible = nullptr;                  // per run, 1 when it may win
  const std::vector<std::vector<int>>* sample_targets = nullptr;  // per run, one target vertex per sample
};

struct Margin {
  double gap = 0;       // the best competitor's score less the winner's (>= 0 when the winner is the best)
  int competitors = 0;  // runs that ended elsewhere and may win
};

// `winner`: the winning run's score and sample images. Only admissible runs compete when any is; else
// all. Returns nothing when no run ended elsewhere. Throws std::invalid_argument on mismatched sizes or a
// vertex id out of range.
std::optional<Margin> margin(const Runs& runs, double winner_score, const std::vector<int>& winner_targets,
                             const Surface& target, double apart);

}  // namespace isoring::map_margin
