#include "algorithms/geodesic/field_cache.h"

#include <mutex>
#include <unordered_map>
#include <utility>
#include <vector>

namespace isoring::geodesic {

namespace {

class FieldCache : public DistanceOracle {
 public:
  FieldCache(std::shared_ptr<const DistanceOracle> inner, std::size_t max_bytes)
      : inner_(std::move(inner)), max_bytes_(max_bytes) {}

  std::vector<double> from(std::span<const int> sources) const override {
    if (sources.size() != 1) return inner_->from(sources);
    {
      std::lock_guard lock(mutex_);
      if (auto it = fields_.find(sources[0]); it != fields_.end()) return it->second;
    }
    // Computed outside the lock: two threads may compute the same field once each, never a wrong one.
    std::vector<double> field = inner_->from(sources);
    const std::size_t bytes = field.size() * sizeof(double);
    std::lock_guard lock(mutex_);
    if (bytes_ + bytes > max_bytes_) {
      fields_.clear();
      bytes_ = 0;
    }
    if (bytes <= max_bytes_ && fields_.emplace(sources[0], field).second) bytes_ += bytes;
    return field;
  }
  void ball(int center, double radius, std::vector<Reached>& out) const override { inner_->ball(center, radius, out); }
  double between(int a, int b) const override { return inner_->between(a, b); }
  double between_within(int a, int b, double within) const override { return inner_->between_within(a, b, within); }
  std::vector<double> many_within(int a, std::span<const int> targets, double within) const override {
    return inner_->many_within(a, targets, within);
  }
  Method method() const override { return inner_->method(); }

 private:
  std::shared_ptr<const DistanceOracle> inner_;
  std::size_t max_bytes_;
  mutable std::mutex mutex_;
  mutable std::unordered_map<int, std::vector<double>> fields_;
  mutable std::size_t bytes_ = 0;
};

}  // namespace

std::unique_ptr<DistanceOracle> make_field_cache(std::shared_ptr<const DistanceOracle> inner, std::size_t max_bytes) {
  return std::make_unique<FieldCache>(std::move(inner), max_bytes);
}

}  // namespace isoring::geodesic
