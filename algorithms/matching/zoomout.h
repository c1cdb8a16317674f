// ZoomOut (Melzi, Ren, Rodola, Sharma, Wonka and Ovsjanikov 2019): a rough point-to-point map is made
// smooth and near-isometric by going back and forth between a functional map C in the two shapes'
// Laplace-Beltrami bases and the point map it induces, a few basis functions more each time:
//   C    = argmin sum_i || PhiS(s_i) C - PhiT(t_i) ||^2        (least squares over the current pairs)
//   t(s) = argmin_t || PhiS(s) C - PhiT(t) ||                  (nearest neighbour in the spectral embedding)
// With `orthogonal`, C is replaced by the nearest orthogonal matrix after each fit, as an isometry's
// functional map between orthonormal bases is orthogonal (Ovsjanikov et al. 2012, their ICP step).
// Several runs are made, from each given map (hypothesis) and each first basis size k_start,
// k_start + 2, ..., and the one whose final map fits best (the lowest mean embedding residual over the
// samples) wins.
// Only intrinsic quantities enter, so a map and its left-right mirror are refined alike.
#pragma once

#include "algorithms/geometry/vertex_pair.h"

#include <Eigen/Core>

#include <functional>
#include <vector>

namespace isoring::zoomout {

struct Options {
  int k_start = 4;         // basis size of the first functional map, fitted to the given pairs
  int k_end = 60;          // basis size of the last
  int step = 5;            // basis functions added per iteration
  int starts = 3;          // runs, with first basis sizes k_start, k_start + 2, ... (at most k_end)
  bool orthogonal = true;  // project each C onto the orthogonal matrices
  // Also fit C to the map back: each candidate paired with its nearest sample, so that a map folding
  // many samples onto one part of the target is pulled back by the parts it misses.
  bool bijective = false;
  // When set, the winner is the best-fitting run whose final map of the samples (one target vertex per
  // sample) it accepts, such as a map of the asked-for orientation; the best of all when it accepts none.
  std::function<bool(const std::vector<int>& sample_targets)> admissible;
};

struct Result {
  std::vector<int> targets;    // one per query
  Eigen::MatrixXd map;         // the winning run's last C (k_end x k_end)
  int iterations = 0;          // over all runs
  int winning_start = 0;       // the winning run's first basis size
  int winning_hypothesis = 0;  // and the map it started from
  // Mean || PhiS(s) C - PhiT(t(s)) || over the samples in the final basis, one per run and the winner's.
  std::vector<double> start_residuals;
  double residual = 0;
  std::vector<int> start_hypothesis;                   // per run, the hypothesis it started from
  std::vector<std::vector<int>> start_sample_targets;  // per run, its final map of the samples
  bool admissible_found = true;                        // false: no run was admissible, the best of all won
  std::vector<int> sample_targets;                     // the winner's final map of the samples (target vertex ids)
  // || C^T C - I ||_F / sqrt(k_end) of the winner: near 0 for an area-preserving map.
  double orthogonality = 0;
};

// The basis sizes one run uses: first, first + step, ..., k_end.
std::vector<int> schedule(int first, const Options& options);

// The first basis size of a hypothesis's run number `start` (0, 1, ...): k_start, k_start + 2, ...
int first_basis_size(const Options& options, int start);

// phi_s, phi_t: the bases (one row per vertex, at least k_end columns). Each set of pairs is a map to
// start from (at least one).
// The iterations map `samples` (source vertices) onto `candidates` (target vertices); at the end each
// query (a source vertex) goes to its nearest target vertex of all (through a k-d tree, so every source
// vertex can be a query: a dense map). `stop` is called between iterations.
// `starts`, when not empty, gives each hypothesis its own number of runs (1 to options.starts), in place
// of options.starts for all.
// Throws std::invalid_argument on bad sizes or indices.
Result refine(const Eigen::MatrixXd& phi_s, const Eigen::MatrixXd& phi_t,
              const std::vector<std::vector<VertexPair>>& hypotheses, const std::vector<int>& samples,
              const std::vector<int>& candidates, const std::vector<int>& queries, const Options& options,
              const std::function<void()>& stop = {}, const std::vector<int>& starts = {});

// For each row of `points`, the index of the nearest row of `sites` (Euclidean; ties: the lower index).
std::vector<int> nearest_rows(const Eigen::MatrixXd& points, const Eigen::MatrixXd& sites);

// Both ways at once: nearest_rows(points, sites) and nearest_rows(sites, points).
struct Nearest {
  std::vector<int> of_points;  // per point, the nearest site
  std::vector<int> of_sites;   // per site, the nearest point
};
Nearest nearest_both_ways(const Eigen::MatrixXd& points, const Eigen::MatrixXd& sites);

}  // namespace isoring::zoomout
