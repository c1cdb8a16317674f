#include "algorithms/evaluation/map_error.h"

#include "algorithms/geodesic/pair_distances.h"
#include "algorithms/geometry/sampling.h"

#include <oneapi/tbb/parallel_for.h>

#include <algorithm>
#include <stdexcept>
#include <tuple>

namespace isoring::map_error {

namespace {

// The (image, true image) pairs of a map, and the match each belongs to.
struct TruthPairs {
  std::vector<VertexPair> pairs;  // (image, true image), both on the target
  std::vector<size_t> slot;
};

// A true image in no face of the target is no ground truth on its surface: that match is not scored.
TruthPairs truth_pairs(const std::vector<VertexPair>& matches, const std::vector<int>& source_file_index,
                       const ground_truth::Map& map, const std::vector<int>& target_vertex_of_file, bool listed_only,
                       const Surface* target) {
  TruthPairs out;
  for (size_t k = 0; k < matches.size(); ++k) {
    const VertexPair& m = matches[k];
    const int file_source = source_file_index.empty() ? m.source : source_file_index[static_cast<size_t>(m.source)];
    if (file_source >= static_cast<int>(map.target_of.size())) continue;
    if (listed_only && !map.is_listed(file_source)) continue;
    const int file_target = map.target_of[file_source];
    if (file_target < 0 || file_target >= static_cast<int>(target_vertex_of_file.size())) continue;
    const int truth = target_vertex_of_file[file_target];
    if (truth < 0 || (target && target->vertex_faces.size(truth) == 0)) continue;
    out.pairs.push_back({m.target, truth});
    out.slot.push_back(k);
  }
  return out;
}

Errors assemble(size_t n_matches, const TruthPairs& t, const std::vector<double>& distances, int estimated) {
  Errors out;
  out.errors.assign(n_matches, NAN);
  for (size_t i = 0; i < t.pairs.size(); ++i) out.errors[t.slot[i]] = distances[i];
  out.estimated = estimated;
  double sum = 0;
  int n = 0;
  for (double e : out.errors)
    if (std::isfinite(e)) {
      sum += e;
      ++n;
    }
  if (n > 0) out.mean = sum / n;
  return out;
}

// Through the target's own distances (an all-pairs table or a memo where it has one).
Errors measured_errors(size_t n_matches, const Target& target, const TruthPairs& t) {
  std::vector<double> d(t.pairs.size());
  tbb::parallel_for(size_t{0}, t.pairs.size(),
                    [&](size_t i) { d[i] = target.distance(t.pairs[i].source, t.pairs[i].target); });
  return assemble(n_matches, t, d, 0);
}

// Landmark bounds first. With bound_worse and flipped truth, a side that cannot be the better one keeps
// the bounds' estimates; each other side is measured, up to exact_within (mesh units) by propagations, or,
// with exact_within 0, every error through the target's own distances (as without landmarks).
std::pair<Errors, Errors> bounded_errors(size_t n_matches, const Target& target, const TruthPairs& direct,
                                         const TruthPairs* flipped, double exact_within, bool bound_worse,
                                         const std::function<void()>& poll) {
  const geodesic::DistanceOracle& oracle = *target.oracle;
  pair_distances::Landmarks own;
  if (!target.landmarks) own = pair_distances::make_landmarks(oracle, target.surface->positions, kLandmarks);
  const pair_distances::Landmarks& landmarks = target.landmarks ? target.landmarks() : own;
  pair_distances::Options bounds_only{exact_within, false}, measured{exact_within, true};
  auto mean = [](double sum, const TruthPairs& t) {
    return t.pairs.empty() ? 0.0 : sum / static_cast<double>(t.pairs.size());
  };
  bool measure_direct = true, measure_flipped = flipped != nullptr;
  pair_distances::Result bd, bf;
  if (flipped && bound_worse) {
    bd = pair_distances::measure(oracle, landmarks, direct.pairs, bounds_only, poll);
    bf = pair_distances::measure(oracle, landmarks, flipped->pairs, bounds_only, poll);
    if (mean(bd.upper_sum, direct) < mean(bf.lower_sum, *flipped))
      measure_flipped = false;
    else if (mean(bf.upper_sum, *flipped) < mean(bd.lower_sum, direct))
      measure_direct = false;
  }
  auto side = [&](const TruthPairs& t, bool measure, pair_distances::Result& r) {
    if (measure && exact_within <= 0) return measured_errors(n_matches, target, t);
    if (measure) r = pair_distances::measure(oracle, landmarks, t.pairs, measured, poll);
    return assemble(n_matches, t, r.distances, r.n_estimated);
  };
  Errors d = side(direct, measure_direct, bd);
  Errors s = flipped ? side(*flipped, measure_flipped, bf) : Errors{};
  return {std::move(d), std::move(s)};
}

}  // namespace

std::vector<int> vertex_of_file(int n, const std::vector<int>& original_index, const Surface* original) {
  if (original_index.empty()) {
    std::vector<int> id(n);
    for (int v = 0; v < n; ++v) id[v] = v;
    return id;
  }
  std::vector<int> vertex_of(original->n_vertices(), -1);
  std::vector<char> kept(original->n_vertices(), 0);
  for (int v = 0; v < n; ++v) {
    vertex_of[original_index[v]] = v;
    kept[original_index[v]] = 1;
  }
  std::vector<int> nearest = sampling::nearest_labelled(*original, kept);
  for (int f = 0; f < original->n_vertices(); ++f)
    if (vertex_of[f] < 0 && nearest[f] >= 0) vertex_of[f] = vertex_of[nearest[f]];
  return vertex_of;
}

double Result::share_within(double threshold) const {
  size_t within = 0;
  for (double e : best)
    if (std::isfinite(e) && e <= threshold) ++within;
  return with_truth == 0 ? 0.0 : static_cast<double>(within) / static_cast<double>(with_truth);
}

std::vector<double> curve_thresholds() {
  std::vector<double> t;
  for (int k = 0; k <= 25; ++k) t.push_back(k * 0.01);
  return t;
}

Result evaluate(const std::vector<VertexPair>& matches, const std::vector<int>& source_file_index,
                const ground_truth::Map& direct, const ground_truth::Map& flipped, const Target& target,
                const Options& options, const std::function<void()>& poll) {
  if (direct.empty()) throw std::invalid_argument("map_error: no direct ground truth");
  Result r;
  r.scale = std::sqrt(target.area);
  const double exact_within = options.exact_within * r.scale;
  const TruthPairs direct_pairs =
      truth_pairs(matches, source_file_index, direct, target.vertex_of_file, options.listed_only, target.surface);
  const TruthPairs flipped_pairs = flipped.empty()
                                       ? TruthPairs{}
                                       : truth_pairs(matches, source_file_index, flipped, target.vertex_of_file,
                                                     options.listed_only, target.surface);
  r.bounded = exact_within > 0 || (options.bound_worse_side && !flipped.empty());
  if (r.bounded) {
    std::tie(r.direct, r.flipped) =
        bounded_errors(matches.size(), target, direct_pairs, flipped.empty() ? nullptr : &flipped_pairs, exact_within,
                       options.bound_worse_side, poll);
  } else {
    r.direct = measured_errors(matches.size(), target, direct_pairs);
    if (!flipped.empty()) r.flipped = measured_errors(matches.size(), target, flipped_pairs);
  }
  r.best_is_flipped = std::isfinite(r.flipped.mean) && r.flipped.mean < r.direct.mean;
  const Errors& best = r.best_is_flipped ? r.flipped : r.direct;
  r.best.assign(best.errors.size(), NAN);
  for (size_t k = 0; k < best.errors.size(); ++k) {
    r.best[k] = best.errors[k] / r.scale;
    r.with_truth += !std::isnan(best.errors[k]);
    r.unreachable += std::isinf(best.errors[k]);
  }
  return r;
}

const std::vector<Metric>& benchmark_columns() {
  static const std::vector<Metric> columns = {
      {"n_matches", "matches scored (a dense map: one per source vertex)"},
      {"best_error", "the lower of mean_error and mean_error_sym"},
      {"mean_error",
       "mean geodesic error against the direct ground truth, over sqrt(target area) (from landmark bounds when it is "
       "the farther side and worse_side is bounded: errors_estimated)"},
      {"mean_error_sym", "mean error against the left-right flipped ground truth (the same)"},
      {"hit_0.05", "share of matches with error at or under 0.05 (of best_error's truth)"},
      {"hit_0.10", "share at or under 0.10"},
      {"hit_0.25", "share at or under 0.25"},
      {"mean_error_units", "mean_error in mesh units"},
      {"e_max", "the target's geodesic diameter, in mesh units"},
      {"best_is_sym", "true when best_error is the flipped one"}};
  return columns;
}

const std::vector<Metric>& other_metrics() {
  static const std::vector<Metric> others = {
      {"curve", "the cumulative error curve: share at or under each threshold 0, 0.01, ..., 0.25"},
      {"n_with_truth", "matches whose source vertex has ground truth on the target's surface"},
      {"n_unreachable",
       "of those, matches no path on the target joins to their true image (another component): left out of the "
       "means, misses in the hit rates"},
      {"errors_estimated",
       "errors taken from landmark bounds rather than measured (beyond exact_within, or of the side bounded as the "
       "worse one)"}};
  return others;
}

}  // namespace isoring::map_error
