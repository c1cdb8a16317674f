#include "algorithms/matching/map_coverage.h"

#include <stdexcept>
#include <string>

namespace isoring::map_coverage {

double area_share(const std::vector<int>& targets, const Surface& target) {
  const int n = target.n_vertices();
  std::vector<char> reached(static_cast<size_t>(n), 0);
  for (int t : targets) {
    if (t < 0 || t >= n)
      throw std::invalid_argument("map_coverage: target vertex " + std::to_string(t) + " is not in [0, " +
                                  std::to_string(n) + ")");
    reached[static_cast<size_t>(t)] = 1;
  }
  double covered = 0, total = 0;
  for (size_t f = 0; f < target.faces.size(); ++f) {
    const double third = target.face_areas[f] / 3.0;
    for (int k = 0; k < 3; ++k) {
      total += third;
      if (reached[static_cast<size_t>(target.faces[f][k])]) covered += third;
    }
  }
  if (!(total > 0)) throw std::invalid_argument("map_coverage: the target has no area");
  return covered / total;
}

}  // namespace isoring::map_coverage
