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
  auto vote_of = [&](const std::vector<int>& read_at, const std::vector<int>& images) {
    std::vector<int> partner(static_cast<size_t>(surface.n_vertices()), -1);
    for (size_t i = 0; i < read_at.size(); ++i) partner[static_cast<size_t>(read_at[i])] = images[i];
    std::vector<int> sample_images;
    for (int v : samples) sample_images.push_back(partner[static_cast<size_t>(v)]);
    return std::pair{orientation::mean_vote(surface, surface, samples, sample_images), partner};
  };
  // The unrefined map read once, at the refinement's samples too (its start).
  const bool refine = usable(refinement, vectors);
  const std::vector<int> read_at = refine ? sorted_union(asked, refinement.samples) : asked;
  std::vector<int> unrefined;
  std::tie(r.unrefined_vote, unrefined) =
      vote_of(read_at, functional_map::pointwise(c, vectors, vectors, read_at, every));
  r.vote = r.unrefined_vote;
  // The partner is reported only where it was asked for.
  r.partner.assign(static_cast<size_t>(surface.n_vertices()), -1);
  for (int v : asked) r.partner[static_cast<size_t>(v)] = unrefined[static_cast<size_t>(v)];
  if (const auto better = refine ? refined(surface, vectors, unrefined, refinement, r) : std::nullopt) {
    const Eigen::Index k = better->rows();
    std::tie(r.vote, r.partner) =
        vote_of(asked, zoomout::nearest_rows(rows_of(vectors, asked, k) * *better, vectors.leftCols(k)));
  }
  return r;
}

}  // namespace isoring::intrinsic_symmetry
