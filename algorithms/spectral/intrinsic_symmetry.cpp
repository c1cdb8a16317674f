#include "algorithms/spectral/intrinsic_symmetry.h"

#include "algorithms/matching/orientation.h"
#include "algorithms/matching/zoomout.h"

#include <algorithm>
#include <optional>
#include <tuple>
#include <utility>

namespace isoring::intrinsic_symmetry {

namespace {

Eigen::MatrixXd rows_of(const Eigen::MatrixXd& m, const std::vector<int>& rows, Eigen::Index k) {
  Eigen::MatrixXd out(static_cast<Eigen::Index>(rows.size()), k);
  for (size_t i = 0; i < rows.size(); ++i) out.row(static_cast<Eigen::Index>(i)) = m.row(rows[i]).head(k);
  return out;
}

bool usable(const Refinement& refinement, const Eigen::MatrixXd& vectors) {
  return static_cast<int>(refinement.samples.size()) >= refinement.k_end && !refinement.candidates.empty() &&
         vectors.cols() >= refinement.k_end;
}

// The refined functional map (k_end x k_end) that votes most clearly for a reflection, if any does.
// `unrefined`: the unrefined map's image of every vertex, read at least at the refinement's samples.
std::optional<Eigen::MatrixXd> refined(const Surface& surface, const Eigen::MatrixXd& vectors,
                                       const std::vector<int>& unrefined, const Refinement& refinement,
                                       Result& result) {
  const int k_end = refinement.k_end;
  if (!usable(refinement, vectors)) return std::nullopt;
  std::vector<VertexPair> pairs;
  for (int v : refinement.samples) pairs.push_back({v, unrefined[static_cast<size_t>(v)]});
  const orientation::Voter votes(surface, surface, refinement.samples);
  std::optional<Eigen::MatrixXd> best;
  double best_vote = refinement.max_vote;
  for (int first : refinement.first_sizes) {
    if (first < 1 || first > k_end || first > static_cast<int>(pairs.size())) continue;
    zoomout::Options o;
    o.k_start = first;
    o.k_end = k_end;
    o.step = refinement.step;
    o.starts = 1;
    const auto run =
        zoomout::refine(vectors, vectors, {pairs}, refinement.samples, refinement.candidates, {}, o, refinement.stop);
    const double vote = votes.mean_vote(run.sample_targets);
    if (vote < best_vote) {
      best_vote = vote;
      best = run.map;
      result.refined_from = first;
    }
  }
  return best;
}

}  // namespace

Result find(const Surface& surface, const functional_map::Prepared& shape, const Eigen::MatrixXd& vectors,
            const std::vector<int>& samples, const std::vector<int>& at, const functional_map::Options& options,
            const Refinement& refinement) {
  functional_map::Options o = options;
  o.sign = -1;
  const Eigen::MatrixXd c = functional_map::solve(shape, shape, o).map;
  std::vector<int> every(static_cast<size_t>(surface.n_vertices()));
  for (int v = 0; v < surface.n_vertices(); ++v) every[v] = v;
  auto sorted_union = [](std::vector<int> a, const std::vector<int>& b) {
    a.insert(a.end(), b.begin(), b.end());
    std::sort(a.begin(), a.end());
    a.erase(std::unique(a.begin(), a.end()), a.end());
    return a;
  };
  const std::vector<int> asked = sorted_union(at, samples);
  Result r;
  auto partner_of = [&](const std::vector<int>& read_at, const std::vector<int>& images) {
    std::vector<int> partner(static_cast<size_t>(surface.n_vertices()), -1);
    for (size_t i = 0; i < read_at.size(); ++i) partner[static_cast<size_t>(read_at[i])] = images[i];
    return partner;
  };
  auto vote_at = [&](const std::vector<int>& voters, const std::vector<int>& partner) {
    std::vector<int> images;
    for (int v : voters) images.push_back(partner[static_cast<size_t>(v)]);
    return orientation::mean_vote(surface, surface, voters, images);
  };
  // The unrefined map, read where it is asked for, votes on the samples.
  auto unrefined_result = [&] {
    r.partner = partner_of(asked, functional_map::pointwise(c, vectors, vectors, asked, every));
    r.vote = vote_at(samples, r.partner);
  };
  if (!usable(refinement, vectors)) {
    unrefined_result();
    r.unrefined_vote = r.vote;
    return r;
  }
  // Refined: the unrefined map is needed only at the refinement's samples (its start, and its vote
  // there); it is read where it was asked for only when no refinement is kept. A read over every vertex
  // per asked vertex is most of the cost.
  const std::vector<int> unrefined =
      partner_of(refinement.samples, functional_map::pointwise(c, vectors, vectors, refinement.samples, every));
  r.unrefined_vote = vote_at(refinement.samples, unrefined);
  const auto better = refined(surface, vectors, unrefined, refinement, r);
  if (!better) {
    unrefined_result();
    return r;
  }
  const Eigen::Index k = better->rows();
  r.partner = partner_of(asked, zoomout::nearest_rows(rows_of(vectors, asked, k) * *better, vectors.leftCols(k)));
  r.vote = vote_at(samples, r.partner);
  return r;
}

}  // namespace isoring::intrinsic_symmetry
