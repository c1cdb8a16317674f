#include "algorithms/geodesic/distance_oracle.h"

#include <oneapi/tbb/enumerable_thread_specific.h>
#include <oneapi/tbb/parallel_for.h>

#include <limits>
#include <stdexcept>

namespace isoring::geodesic {

double DistanceOracle::between(int a, int b) const {
  const int sources[1] = {a};
  return from(sources)[b];
}

double DistanceOracle::between_within(int a, int b, double within) const {
  const double d = between(a, b);
  return d <= within ? d : std::numeric_limits<double>::infinity();
}

std::vector<double> DistanceOracle::many_within(int a, std::span<const int> targets, double within) const {
  std::vector<double> d;
  d.reserve(targets.size());
  for (int b : targets) d.push_back(between_within(a, b, within));
  return d;
}

namespace {

class PropagationOracle : public DistanceOracle {
 public:
  PropagationOracle(const Surface& surface, Method method)
      : propagator_(surface, method), scratch_([this] { return propagator_.make_scratch(); }) {}

  std::vector<double> from(std::span<const int> sources) const override {
    return propagator_.distances_from(sources, scratch_.local());
  }
  void ball(int center, double radius, std::vector<Reached>& out) const override {
    const int sources[1] = {center};
    propagator_.propagate(sources, radius, scratch_.local(), out);
  }
  double between(int a, int b) const override { return propagator_.distance(a, b, scratch_.local()); }
  double between_within(int a, int b, double within) const override {
    return propagator_.distance(a, b, scratch_.local(), within);
  }
  std::vector<double> many_within(int a, std::span<const int> targets, double within) const override {
    return propagator_.distances_to(a, targets, scratch_.local(), within);
  }
  Method method() const override { return propagator_.method(); }

 private:
  Propagator propagator_;
  // Per-thread scratch, allocated once per thread and reset in O(touched) by the propagator.
  mutable tbb::enumerable_thread_specific<Propagator::Scratch> scratch_;
};

}  // namespace

std::unique_ptr<DistanceOracle> make_propagation_oracle(const Surface& surface, Method method) {
  if (method == Method::exact) return make_exact_oracle(surface);
  return std::make_unique<PropagationOracle>(surface, method);
}

#ifndef ISORING_HAVE_CGAL
std::unique_ptr<DistanceOracle> make_exact_oracle(const Surface&) {
  throw std::runtime_error("exact geodesics need CGAL, and this build has none (configure with CGAL installed)");
}
bool exact_available() { return false; }
#endif

Balls compute_balls(const DistanceOracle& oracle, int n, double radius, const std::function<void()>& poll) {
  return compute_balls(oracle, n, {}, radius, poll);
}

Balls compute_balls(const DistanceOracle& oracle, int n_vertices, std::vector<int> centres, double radius,
                    const std::function<void()>& poll) {
  const int n = centres.empty() ? n_vertices : static_cast<int>(centres.size());
  auto centre = [&](int r) { return centres.empty() ? r : centres[r]; };
  // Blocks of rows are computed independently and concatenated in order, so the result does not
  // depend on scheduling.
  constexpr int kBlock = 256;
  const int blocks = (n + kBlock - 1) / kBlock;
  std::vector<std::vector<Reached>> block_items(blocks);
  std::vector<std::vector<std::int64_t>> block_sizes(blocks);
  tbb::parallel_for(0, blocks, [&](int b) {
    if (poll) poll();
    std::vector<Reached> row;
    auto& items = block_items[b];
    auto& sizes = block_sizes[b];
    for (int v = b * kBlock; v < std::min(n, (b + 1) * kBlock); ++v) {
      row.clear();
      oracle.ball(centre(v), radius, row);
      items.insert(items.end(), row.begin(), row.end());
      sizes.push_back(static_cast<std::int64_t>(row.size()));
    }
  });
  Balls balls;
  balls.radius = radius;
  balls.n_vertices = n_vertices;
  balls.centres = std::move(centres);
  size_t total = 0;
  for (const auto& items : block_items) total += items.size();
  balls.items.reserve(total);
  balls.offsets.reserve(n + 1);
  for (int b = 0; b < blocks; ++b) {
    for (auto s : block_sizes[b]) balls.offsets.push_back(balls.offsets.back() + s);
    balls.items.insert(balls.items.end(), block_items[b].begin(), block_items[b].end());
    std::vector<Reached>().swap(block_items[b]);
  }
  return balls;
}

}  // namespace isoring::geodesic
