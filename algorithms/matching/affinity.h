// The affinity matrix of spectral matching (thesis chapter 5): candidate assignments of source to
// target features, first-order affinities (descriptor agreement, eq. 5.4) on the diagonal and
// second-order affinities (geodesic consistency, eq. 5.7) off it, combined as in eq. 5.11.
#pragma once

#include <Eigen/Core>
#include <Eigen/SparseCore>

#include <vector>

namespace isoring::affinity {

enum class Order { first, second, both };

enum class Tolerance {
  absolute,    // sd2 is a length: exp(-(D_ij - D_ab)^2 / (2 sd2^2)), as in the thesis
  distortion,  // sd2 is a fraction of the distances: sigma = sqrt((sd2 * (D_ij + D_ab)/2)^2 + floor^2)
};

struct Options {
  Order order = Order::both;
  double sd1 = 0.1;   // tolerance on ring scores (they lie in [0, ~2])
  double sd2 = 0.05;  // see Tolerance; a length in mesh units for absolute
  Tolerance tolerance = Tolerance::absolute;
  double sd2_floor = 0.0;          // distortion mode: the smallest sigma, mesh units
  int candidates_per_feature = 0;  // 0: all pairs (the thesis); k: the k most alike per source and per target feature
  double cutoff = 1e-3;            // second-order terms below this are left out, keeping the matrix sparse
  bool literal_conflicts = false;  // true: the thesis's formula also for pairs sharing a feature; false: 0 there
};

struct Candidate {
  int source;
  int target;
  double first_order;
};

struct Result {
  std::vector<Candidate> candidates;   // sorted by (source, target)
  Eigen::SparseMatrix<double> matrix;  // candidates x candidates, symmetric, non-negative
};

// `source_scores`: #S by R ring scores; `target_scores`: #T by R; `source_distances`: #S by #S geodesic
// distances among the source features (symmetric); `target_distances`: #T by #T.
// Deterministic whatever the thread count.
Result build(const Eigen::MatrixXd& source_scores, const Eigen::MatrixXd& target_scores,
             const Eigen::MatrixXd& source_distances, const Eigen::MatrixXd& target_distances, const Options& options);

// First-order affinity of eq. 5.4 for two ring-score rows.
double first_order(const Eigen::RowVectorXd& a, const Eigen::RowVectorXd& b, double sd1);

// Bytes the matrix takes (values, inner indices, outer starts), for the memory table.
size_t matrix_bytes(const Eigen::SparseMatrix<double>& m);

// Before building: the most candidates `options` can give between `n_source` and `n_target` features,
// and a bound on the MiB their matrix can take (6 bytes per pair of candidates), so a caller can refuse
// before allocating.
struct Estimate {
  double candidates = 0;
  double worst_mib = 0;
};
Estimate estimate(size_t n_source, size_t n_target, const Options& options);

}  // namespace isoring::affinity
