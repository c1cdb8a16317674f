// The orthogonal matrix nearest to a square matrix in the Frobenius norm (orthogonal Procrustes): the
// polar factor U V^T of its SVD. ZoomOut projects each fitted functional map onto it, hundreds of times
// per run, so it is found by Newton's iteration for the polar factor rather than by an SVD each time.
#pragma once

#include <Eigen/Core>

namespace isoring::procrustes {

// Newton's iteration X <- (mu X + X^-T / mu) / 2 with Higham's scaling mu = sqrt(||X^-1||_F / ||X||_F)
// converges quadratically to the polar factor of a nonsingular c: 6-9 steps of one k x k inverse each,
// about a quarter of a divide-and-conquer SVD's time at k = 60. A c too near singular (reciprocal
// condition below 1e-8), whose polar factor is barely defined, or one that does not converge goes to
// the SVD. Throws std::invalid_argument for a matrix that is not square.
Eigen::MatrixXd nearest_orthogonal(const Eigen::MatrixXd& c);

}  // namespace isoring::procrustes
