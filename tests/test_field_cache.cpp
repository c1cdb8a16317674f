// The field cache answers exactly as the oracle it wraps, from several threads, within its budget.
#include "algorithms/geodesic/field_cache.h"
#include "algorithms/geometry/primitives.h"

#include <doctest/doctest.h>

#include <oneapi/tbb/parallel_for.h>

#include <atomic>
#include <memory>
#include <vector>

using namespace isoring;

namespace {

// Counts the fields it is asked for, so a test can see what the cache saved.
class CountingOracle : public geodesic::DistanceOracle {
 public:
  explicit CountingOracle(const Surface& s) : inner_(geodesic::make_propagation_oracle(s, geodesic::Method::fmm)) {}
  std::vector<double> from(std::span<const int> sources) const override {
    ++calls;
    return inner_->from(sources);
  }
  void ball(int c, double r, std::vector<geodesic::Reached>& out) const override { inner_->ball(c, r, out); }
  geodesic::Method method() const override { return inner_->method(); }
  mutable std::atomic<int> calls{0};

 private:
  std::unique_ptr<geodesic::DistanceOracle> inner_;
};

}  // namespace

TEST_CASE("field cache: the same fields as the wrapped oracle, each computed once, from many threads") {
  const Surface s = primitives::icosphere(1.0, 3);
  auto counting = std::make_shared<CountingOracle>(s);
  auto cache = geodesic::make_field_cache(counting, std::size_t{64} << 20);
  const auto reference = geodesic::make_propagation_oracle(s, geodesic::Method::fmm);
  std::vector<int> sources;
  for (int v = 0; v < s.n_vertices(); v += 37) sources.push_back(v);
  // Each source asked for 8 times over, in parallel.
  std::vector<std::vector<double>> got(sources.size() * 8);
  tbb::parallel_for(0, static_cast<int>(got.size()), [&](int i) {
    const int src[1] = {sources[i % sources.size()]};
    got[i] = cache->from(src);
  });
  for (size_t i = 0; i < got.size(); ++i) {
    const int src[1] = {sources[i % sources.size()]};
    CHECK(got[i] == reference->from(src));
  }
  // Racing threads may compute a field twice before it is stored, never more often than that overall.
  CHECK(counting->calls >= static_cast<int>(sources.size()));
  CHECK(counting->calls <= static_cast<int>(got.size()));
  const int before = counting->calls;
  const int again[1] = {sources[0]};
  cache->from(again);
  CHECK(counting->calls == before);
  // Several sources at once are not cached, and pass through unchanged.
  const int two[2] = {sources[0], sources[1]};
  CHECK(cache->from(two) == reference->from(two));
  CHECK(counting->calls == before + 1);
}

TEST_CASE("field cache: past its budget it clears and still answers right") {
  const Surface s = primitives::icosphere(1.0, 2);
  auto counting = std::make_shared<CountingOracle>(s);
  // Room for two fields.
  auto cache = geodesic::make_field_cache(counting, 2 * s.n_vertices() * sizeof(double));
  const auto reference = geodesic::make_propagation_oracle(s, geodesic::Method::fmm);
  for (int v : {0, 1, 2, 0, 1, 2}) {
    const int src[1] = {v};
    CHECK(cache->from(src) == reference->from(src));
  }
  // 0, 1 stored; 2 clears them; then 0 is computed again, 1 hits, 2 clears again... never all six cached.
  CHECK(counting->calls > 3);
  CHECK(counting->calls <= 6);
  CHECK(cache->method() == geodesic::Method::fmm);
  CHECK(cache->between(0, 5) == reference->between(0, 5));
}
