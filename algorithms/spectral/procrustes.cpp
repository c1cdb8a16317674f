#include "algorithms/spectral/procrustes.h"

#include <Eigen/LU>
#include <Eigen/SVD>

#include <cmath>
#include <stdexcept>

namespace isoring::procrustes {

namespace {

constexpr int kMaxSteps = 30;
constexpr double kMinReciprocalCondition = 1e-8;
// A step that moves X by at most this (relative to ||X||_F = sqrt(k) at the answer) leaves an error
// of about its square after it: far below double precision.
constexpr double kStepTolerance = 1e-10;

Eigen::MatrixXd by_svd(const Eigen::MatrixXd& c) {
  Eigen::BDCSVD<Eigen::MatrixXd> svd(c, Eigen::ComputeFullU | Eigen::ComputeFullV);
  return svd.matrixU() * svd.matrixV().transpose();
}

}  // namespace

Eigen::MatrixXd nearest_orthogonal(const Eigen::MatrixXd& c) {
  if (c.rows() != c.cols()) throw std::invalid_argument("procrustes: the matrix is not square");
  if (c.size() == 0) return c;
  if (!c.allFinite()) return by_svd(c);
  const double size = std::sqrt(static_cast<double>(c.rows()));
  Eigen::MatrixXd x = c;
  for (int step = 0; step < kMaxSteps; ++step) {
    const Eigen::PartialPivLU<Eigen::MatrixXd> lu(x);
    if (!(lu.rcond() > kMinReciprocalCondition)) break;
    const Eigen::MatrixXd inverse_t = lu.inverse().transpose();
    const double mu = std::sqrt(std::sqrt(inverse_t.squaredNorm() / x.squaredNorm()));
    Eigen::MatrixXd next = 0.5 * (mu * x + inverse_t / mu);
    const double moved = (next - x).norm();
    x = std::move(next);
    if (moved <= kStepTolerance * size) return x;
  }
  return by_svd(c);
}

}  // namespace isoring::procrustes
