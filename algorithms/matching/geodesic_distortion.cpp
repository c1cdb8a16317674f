#include "algorithms/matching/geodesic_distortion.h"

#include <oneapi/tbb/parallel_for.h>
#include <oneapi/tbb/parallel_invoke.h>

#include <cmath>
#include <limits>
#include <stdexcept>

namespace isoring::geodesic_distortion {

Distortion::Distortion(const Surface& source, const std::vector<int>& samples, const Surface& target,
                       const std::vector<int>& target_nodes, int anchors) {
  if (samples.size() < 2) throw std::invalid_argument("geodesic_distortion: at least two samples are needed");
  if (anchors < 1) throw std::invalid_argument("geodesic_distortion: at least one anchor is needed");
  std::unique_ptr<SampleGraph> source_graph;
  tbb::parallel_invoke([&] { source_graph = std::make_unique<SampleGraph>(source, samples); },
                       [&] { target_graph_ = std::make_unique<SampleGraph>(target, target_nodes); });
  const int n = static_cast<int>(samples.size());
  const int count = std::min(anchors, n);
  // Spread through the samples' order, which an advancing front made (sampling.h): neighbours in it
  // are near each other, so every count-th is spread over the shape.
  for (int j = 0; j < count; ++j) anchors_.push_back(static_cast<int>(static_cast<long long>(j) * n / count));
  source_fields_.resize(anchors_.size());
  tbb::parallel_for(size_t{0}, anchors_.size(),
                    [&](size_t a) { source_fields_[a] = source_graph->distances_from(anchors_[a]); });
  for (const std::vector<double>& field : source_fields_)
    for (double d : field)
      if (std::isfinite(d)) source_sum_ += d;
  made_ = std::make_unique<std::once_flag[]>(target_nodes.size());
  target_fields_.resize(target_nodes.size());
}

const std::vector<double>& Distortion::target_field(int slot) const {
  std::call_once(made_[static_cast<size_t>(slot)],
                 [&] { target_fields_[static_cast<size_t>(slot)] = target_graph_->distances_from(slot); });
  return target_fields_[static_cast<size_t>(slot)];
}

double Distortion::operator()(const std::vector<int>& sample_targets) const {
  const size_t n = source_fields_.front().size();
  if (sample_targets.size() != n)
    throw std::invalid_argument("geodesic_distortion: one target vertex per sample is needed");
  const std::vector<int>& nearest = target_graph_->nearest();
  std::vector<int> slots(n);
  for (size_t i = 0; i < n; ++i) {
    const int t = sample_targets[i];
    if (t < 0 || t >= static_cast<int>(nearest.size()))
      throw std::invalid_argument("geodesic_distortion: a target vertex is out of range");
    slots[i] = nearest[static_cast<size_t>(t)];
  }
  double sum = 0;
  for (size_t a = 0; a < anchors_.size(); ++a) {
    const std::vector<double>& ds = source_fields_[a];
    const int from = slots[static_cast<size_t>(anchors_[a])];
    const std::vector<double>* dt = from >= 0 ? &target_field(from) : nullptr;
    for (size_t i = 0; i < n; ++i) {
      if (!std::isfinite(ds[i])) continue;
      const double d =
          dt && slots[i] >= 0 ? (*dt)[static_cast<size_t>(slots[i])] : std::numeric_limits<double>::infinity();
      sum += std::isfinite(d) ? std::abs(ds[i] - d) : ds[i];
    }
  }
  return source_sum_ > 0 ? sum / source_sum_ : 0;
}

}  // namespace isoring::geodesic_distortion
