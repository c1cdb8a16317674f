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

// The refined functional map (k_end x k_end) that votes most clearly for a reflection, if any does.
std::optional<Eigen::MatrixXd> refined(const Surface& surface, const Eigen::MatrixXd& vectors, const Eigen::MatrixXd& c,
                                       const Refinement& refinement, Result& result) {
  const int k_end = refinement.k_end;
  if (static_cast<int>(refinement.samples.size()) < k_end || refinement.candidates.empty() || vectors.cols() < k_end)
    return std::nullopt;
  std::vector<int> every(static_cast<size_t>(surface.n_vertices()));
  for (int v = 0; v < surface.n_vertices(); ++v) every[v] = v;
  const std::vector<int> images = functional_map::pointwise(c, vectors, vectors, refinement.samples, every);
  std::vector<VertexPair> pairs;
  for (size_t i = 0; i < images.size(); ++i) pairs.push_back({refinement.samples[i], images[i]});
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
  std::vector<int> asked = at;
  asked.insert(asked.end(), samples.begin(), samples.end());
  std::sort(asked.begin(), asked.end());
  asked.erase(std::unique(asked.begin(), asked.end()), asked.end());
  Result r;
  auto vote_of = [&](const std::vector<int>& images) {
    std::vector<int> partner(static_cast<size_t>(surface.n_vertices()), -1);
    for (size_t i = 0; i < asked.size(); ++i) partner[static_cast<size_t>(asked[i])] = images[i];
    std::vector<int> sample_images;
    for (int v : samples) sample_images.push_back(partner[static_cast<size_t>(v)]);
    return std::pair{orientation::mean_vote(surface, surface, samples, sample_images), partner};
  };
  std::tie(r.unrefined_vote, r.partner) = vote_of(functional_map::pointwise(c, vectors, vectors, asked, every));
  r.vote = r.unrefined_vote;
  if (const auto better = refined(surface, vectors, c, refinement, r)) {
    const Eigen::Index k = better->rows();
    std::tie(r.vote, r.partner) =
        vote_of(zoomout::nearest_rows(rows_of(vectors, asked, k) * *better, vectors.leftCols(k)));
  }
  return r;
}

}  // namespace isoring::intrinsic_symmetry
