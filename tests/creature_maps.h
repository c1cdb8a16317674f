// Maps of a symmetric creature's samples onto itself that a distortion measure should tell apart: its
// mirror image (an isometry), one end sent to the other (a part misplaced) and a shuffle.
#pragma once

#include "algorithms/geometry/procedural.h"

#include <algorithm>
#include <random>
#include <vector>

namespace isoring::testing {

struct CreatureMaps {
  std::vector<int> mirrored, part_swapped, shuffled;
};

inline CreatureMaps creature_maps(const procedural::CreatureOptions& options, const std::vector<int>& samples) {
  const std::vector<int> mirror = procedural::mirror_partner(options);
  CreatureMaps maps;
  maps.shuffled = samples;
  // The samples of the first fifth along the axis sent to the last fifth, ring i to ring rings + 1 - i
  // (vertex 0 and the last are the poles; ring i's step j is vertex 1 + (i - 1) around + j).
  const int rings = options.segments, around = options.around;
  for (int v : samples) {
    maps.mirrored.push_back(mirror[static_cast<size_t>(v)]);
    const int ring = v == 0 || v > rings * around ? 0 : 1 + (v - 1) / around;
    maps.part_swapped.push_back(ring >= 1 && ring <= rings / 5 ? v + (rings + 1 - 2 * ring) * around : v);
  }
  std::shuffle(maps.shuffled.begin(), maps.shuffled.end(), std::mt19937(3));
  return maps;
}

}  // namespace isoring::testing
