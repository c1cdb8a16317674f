// How far a map of samples is from preserving distances, read in the Laplace-Beltrami bases alone: the
// diffusion distance (Coifman and Lafon 2006) at time t,
//   d(x, y)^2 = sum_{k >= 1} exp(-2 t lambda_k) (phi_k(x) - phi_k(y))^2,   t = 1 / lambda_20,
// is intrinsic, smooth and global, so a map that sends a limb to the wrong place changes the limb's
// distances to the rest of the shape even where ZoomOut's pointwise fit is good. The distortion of a
// map t of the samples s_i is
//   sum_(i,j) |d_S(s_i, s_j) - d_T(t_i, t_j)| / sum_(i,j) d_S(s_i, s_j)
// over a fixed random set of sample pairs. A left-right symmetry preserves it: it cannot tell a map from
// its mirror image (the orientation votes do).
#pragma once

#include <Eigen/Core>

#include <vector>

namespace isoring::map_distortion {

class Distortion {
 public:
  // phi_s, phi_t: the bases (one row per vertex), eigenvalues ascending on unit-area shapes (the first,
  // the constant function's, is skipped, as is any of eigenvalue ~0); the first `k` functions are used.
  // `pairs` pairs of distinct samples are drawn with `seed`. Throws std::invalid_argument on bad sizes,
  // k < 2, fewer than two samples or a sample out of range. phi_t must outlive the Distortion (its rows
  // are read per map; only the samples' rows of phi_s are kept).
  Distortion(const Eigen::MatrixXd& phi_s, const Eigen::VectorXd& lambda_s, const Eigen::MatrixXd& phi_t,
             const Eigen::VectorXd& lambda_t, const std::vector<int>& samples, int k, int pairs, unsigned seed = 1);

  // One target vertex per sample. Throws std::invalid_argument on a wrong size or a vertex out of range.
  double operator()(const std::vector<int>& sample_targets) const;

 private:
  const Eigen::MatrixXd* phi_t_ = nullptr;  // the target's basis (held by the caller)
  Eigen::RowVectorXd target_weights_;       // per function 1 .. k-1
  Eigen::MatrixXd source_rows_;             // the samples' embedding
  std::vector<std::pair<int, int>> pairs_;  // sample slots
  std::vector<double> source_distances_;    // d_S per pair
  double source_sum_ = 0;
};

}  // namespace isoring::map_distortion
