// Normal equations of functional-map energies whose terms couple C's columns. For a k x k map C and
// its column-major vec(C), the energy
//   tr(C^T L C) + tr(C R C^T) + sum_i w_i ||P_i C - s_i C Q_i||^2
// has the normal matrix  I x L + R x I + sum_i w_i [I x P_i^T P_i + Q_i Q_i^T x I - s_i (Q_i^T x P_i^T + Q_i x P_i)]
// (x: Kronecker product). L carries a least-squares fit of C's rows (ZoomOut's ||A C - B||^2: L = A^T A),
// R one of its columns (descriptors, ||C B - A||^2: R = B B^T); the operator terms ask C to commute
// with operators the map should carry (Nogneng and Ovsjanikov 2017; Ren et al. 2018's orientation term
// with s = +1 for a direct map, -1 for a mirrored one).
#pragma once

#include <Eigen/Core>

#include <vector>

namespace isoring::commuting_normal {

struct Term {
  double weight = 0;  // w_i (terms of weight <= 0 are left out)
  Eigen::MatrixXd p;  // P_i, k x k (the source's operator)
  Eigen::MatrixXd q;  // Q_i, k x k (the target's)
  int sign = 1;       // s_i
};

// Adds the normal matrix of the energy to `normal` (k^2 x k^2): its k x k blocks on and below the
// diagonal only, which hold the lower triangle, all that a Cholesky factor of the symmetric matrix
// reads. `left` and `right` are L and R (k x k).
void add(Eigen::MatrixXd& normal, Eigen::MatrixXd left, Eigen::MatrixXd right, const std::vector<Term>& terms);

}  // namespace isoring::commuting_normal
