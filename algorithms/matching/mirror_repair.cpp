#include "algorithms/matching/mirror_repair.h"

#include <oneapi/tbb/parallel_for.h>

#include <algorithm>
#include <stdexcept>
#include <string>
#include <utility>

namespace isoring::mirror_repair {

Result repair(const Surface& source, const std::vector<int>& samples, const std::vector<int>& sample_targets,
              const std::vector<double>& votes, double want, const std::vector<int>& target_mirror,
              const std::vector<int>& source_mirror, const Options& options) {
  const size_t n = samples.size();
  if (sample_targets.size() != n || votes.size() != n)
    throw std::invalid_argument("mirror_repair: the samples, their targets and their votes differ in number");
  if (options.neighbours < 1) throw std::invalid_argument("mirror_repair: at least one neighbour");
  for (int s : samples) {
    if (s < 0 || s >= source.n_vertices())
      throw std::invalid_argument("mirror_repair: sample vertex " + std::to_string(s) + " out of range");
    if (!source_mirror.empty() &&
        (static_cast<size_t>(s) >= source_mirror.size() || source_mirror[static_cast<size_t>(s)] < 0))
      throw std::invalid_argument("mirror_repair: sample vertex " + std::to_string(s) + " has no mirror image");
  }
  for (int t : sample_targets)
    if (t < 0 || static_cast<size_t>(t) >= target_mirror.size() || target_mirror[static_cast<size_t>(t)] < 0)
      throw std::invalid_argument("mirror_repair: target vertex " + std::to_string(t) + " has no mirror image");
  Result r;
  if (n == 0) return r;
  const size_t k = std::min(static_cast<size_t>(options.neighbours), n);
  std::vector<char> wrong(n, 0);
  tbb::parallel_for(size_t{0}, n, [&](size_t i) {
    std::vector<std::pair<double, size_t>> by_distance(n);
    const Vec3& p = source.positions[static_cast<size_t>(samples[i])];
    for (size_t j = 0; j < n; ++j)
      by_distance[j] = {(source.positions[static_cast<size_t>(samples[j])] - p).squaredNorm(), j};
    std::partial_sort(by_distance.begin(), by_distance.begin() + static_cast<std::ptrdiff_t>(k), by_distance.end());
    double sum = 0;
    for (size_t q = 0; q < k; ++q) sum += votes[by_distance[q].second];
    wrong[i] = want * sum < 0;
  });
  size_t flagged = 0;
  for (char w : wrong) flagged += static_cast<size_t>(w);
  r.share = static_cast<double>(flagged) / static_cast<double>(n);
  if (!(r.share > options.min_share && r.share < options.max_share)) return r;
  std::vector<VertexPair> through_target, through_source;
  for (size_t i = 0; i < n; ++i) {
    const int s = samples[i], t = sample_targets[i];
    through_target.push_back({s, wrong[i] ? target_mirror[static_cast<size_t>(t)] : t});
    if (!source_mirror.empty()) through_source.push_back({wrong[i] ? source_mirror[static_cast<size_t>(s)] : s, t});
  }
  r.maps.push_back(std::move(through_target));
  if (!source_mirror.empty()) r.maps.push_back(std::move(through_source));
  return r;
}

}  // namespace isoring::mirror_repair
