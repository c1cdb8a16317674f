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
// Only intrinsic quantities enter the plain fits, so a map and its left-right mirror are refined alike,
// and so are maps that are direct on one part and mirrored on another (an arm turned over about its own
// axis fits about as well as the right one). With `orientation`, the fits up to a basis size also carry
// Ren, Poulenard, Wonka and Ovsjanikov's (2018) orientation term, sum_f ||O_S^f C - s C O_T^f||^2, each
// run on the side (s) its first point map votes for: a run is then pushed towards one orientation
// everywhere.
#pragma once

#include "algorithms/geometry/surface.h"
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
  // Two runs of the same schedule whose point maps agree on at least this share of the samples after
  // the same iteration go on as one: the later follows the earlier. 1: only maps equal at every sample,
  // which go on identically; below 1, maps that nearly agree, which end within a few samples of each
  // other (the iterations they would repeat are most of the cost of many starts).
  double follow_agreement = 1.0;
  // When set, the winner is the best-fitting run whose final map of the samples (one target vertex per
  // sample) it accepts, such as a map of the asked-for orientation; the best of all when it accepts none.
  std::function<bool(const std::vector<int>& sample_targets)> admissible;
  // When set, runs are ranked by their residual minus this (of their final map of the samples), not by
  // the residual alone.
  std::function<double(const std::vector<int>& sample_targets)> preference;
  struct OrientationTerm {
    // The source's and the target's orientation operators in their bases (functional_map.h), pairwise;
    // each at least max_k x max_k (its top-left block is the operator in fewer functions).
    const std::vector<Eigen::MatrixXd>* source = nullptr;
    const std::vector<Eigen::MatrixXd>* target = nullptr;
    double weight = 0;  // per sample (the fit's own normal matrix grows with the samples); 0: no term.
                        // Not with `bijective`, whose fits are plain.
    int max_k = 0;      // the fits in at most this many functions carry the term
    // The side of each run's term: +1 where its first point map (one target vertex per sample) votes
    // >= 0, else -1.
    std::function<double(const std::vector<int>& sample_targets)> vote;
    // Per hypothesis, a side fixed in advance (+1 or -1) for the maps that are on one by construction;
    // 0, or an empty list, leaves it to the vote.
    std::vector<int> sides;
  } orientation;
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
  double score = 0;                   // the winner's ranking: its residual, less its preference when one is set
  std::vector<int> start_hypothesis;  // per run, the hypothesis it started from (in its own refine call)
  std::vector<std::vector<int>> start_sample_targets;  // per run, its final map of the samples
  std::vector<double> start_scores;                    // per run, its ranking (as `score`)
  std::vector<char> start_admissible;                  // per run, 1 when `admissible` accepts it (or is unset)
  std::vector<int> start_first;                        // per run, its first basis size
  std::vector<Eigen::MatrixXd> start_maps;             // per run, its last C
  bool admissible_found = true;                        // false: no run was admissible, the best of all won
  std::vector<int> sample_targets;                     // the winner's final map of the samples (target vertex ids)
  // || C^T C - I ||_F / sqrt(k_end) of the winner: near 0 for an area-preserving map.
  double orthogonality = 0;
};

// Two refinements of the same maps as one: the runs of `other` join those of `into` (before them when
// `other_first`, in the order the runs were made), and their iterations add up; the winner stays
// `into`'s.
void merge_runs(Result& into, const Result& other, bool other_first);

// Of two refinements of the same samples, the better winner is kept in `into`: `other`'s when it is
// admissible and `into`'s is not, or both are and it scores lower. The runs of both are merged
// (merge_runs), `into`'s first, in the order they were made. Returns true when `other`'s winner was kept.
bool keep_better(Result& into, Result&& other);

// The runs ranked again with `extra` (of each run's final map of the samples) added to their scores;
// the best of the admissible ones (of all when none is) becomes the winner, its C the map. Returns the
// winner's run index. Throws std::invalid_argument on a result without runs.
size_t rerank(Result& result, const std::function<double(const std::vector<int>& sample_targets)>& extra);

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

// The dense map's read-out: for each source vertex, the target vertex whose row of phi_t is nearest to
// its row of `moved` (the source basis times the map), searched from `guesses` (a target vertex per
// source vertex, or -1) as kd_tree::Index::nearest is. Vertices in no face have zero rows in the bases:
// no target vertex in none is an answer, and a source vertex in none takes the answer of its nearest
// vertex in a face (sampling::nearest_in_faces).
std::vector<int> dense_targets(const Eigen::MatrixXd& moved, const Eigen::Ref<const Eigen::MatrixXd>& phi_t,
                               const Surface& source, const Surface& target, const std::vector<int>& guesses);

// For each row of `points`, the index of the nearest row of `sites` (Euclidean; ties: the lower index).
std::vector<int> nearest_rows(const Eigen::MatrixXd& points, const Eigen::MatrixXd& sites);

// Both ways at once: nearest_rows(points, sites) and nearest_rows(sites, points).
struct Nearest {
  std::vector<int> of_points;  // per point, the nearest site
  std::vector<int> of_sites;   // per site, the nearest point
};
Nearest nearest_both_ways(const Eigen::MatrixXd& points, const Eigen::MatrixXd& sites);

}  // namespace isoring::zoomout
