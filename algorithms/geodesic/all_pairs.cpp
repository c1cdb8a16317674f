#include "algorithms/geodesic/all_pairs.h"

#include <oneapi/tbb/parallel_for.h>

namespace isoring::all_pairs {

namespace {

// Propagations between two polls of the stop.
constexpr int kPollEvery = 64;

std::vector<float> distance_map(const geodesic::DistanceOracle& oracle, int n, const std::function<void()>& poll) {
  std::vector<float> d(static_cast<size_t>(n) * n);
  tbb::parallel_for(0, n, [&](int i) {
    if (poll && i % kPollEvery == 0) poll();
    const int src[1] = {i};
    std::vector<double> row = oracle.from(src);
    for (int j = 0; j < n; ++j) d[static_cast<size_t>(i) * n + j] = static_cast<float>(row[j]);
  });
  for (int i = 0; i < n; ++i)
    for (int j = i + 1; j < n; ++j) {
      float m = 0.5f * (d[static_cast<size_t>(i) * n + j] + d[static_cast<size_t>(j) * n + i]);
      d[static_cast<size_t>(i) * n + j] = d[static_cast<size_t>(j) * n + i] = m;
    }
  return d;
}

}  // namespace

geodesic::Balls balls_from_map(const Surface& s, const std::vector<float>& d, double radius) {
  const int n = s.n_vertices();
  geodesic::Balls balls;
  balls.radius = radius;
  balls.n_vertices = n;
  std::vector<char> seen(n, 0);
  for (int v = 0; v < n; ++v) {
    geodesic::ball_from_field(s, d.data() + static_cast<size_t>(v) * n, radius, balls.items, seen);
    balls.offsets.push_back(static_cast<std::int64_t>(balls.items.size()));
  }
  return balls;
}

Result compute(const geodesic::DistanceOracle& oracle, const Surface& surface, const Options& options,
               const std::function<void()>& poll) {
  Result r;
  r.map = distance_map(oracle, surface.n_vertices(), poll);
  if (options.radius > 0) r.balls = balls_from_map(surface, r.map, options.radius);
  return r;
}

}  // namespace isoring::all_pairs
