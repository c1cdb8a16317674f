// procrustes::nearest_orthogonal against the SVD's polar factor, on well- and ill-conditioned matrices.
#include "algorithms/spectral/procrustes.h"

#include <Eigen/QR>
#include <Eigen/SVD>
#include <doctest/doctest.h>

#include <limits>
#include <random>
#include <stdexcept>

using isoring::procrustes::nearest_orthogonal;

namespace {

Eigen::MatrixXd polar_by_svd(const Eigen::MatrixXd& c) {
  Eigen::JacobiSVD<Eigen::MatrixXd> svd(c, Eigen::ComputeFullU | Eigen::ComputeFullV);
  return svd.matrixU() * svd.matrixV().transpose();
}

Eigen::MatrixXd gaussian(Eigen::Index k, std::mt19937& rng) {
  std::normal_distribution<double> g;
  Eigen::MatrixXd m(k, k);
  for (Eigen::Index i = 0; i < m.size(); ++i) m.data()[i] = g(rng);
  return m;
}

double orthogonality(const Eigen::MatrixXd& q) {
  return (q.transpose() * q - Eigen::MatrixXd::Identity(q.rows(), q.cols())).norm();
}

}  // namespace

TEST_CASE("procrustes: the polar factor of the SVD, orthogonal, for near-orthogonal and general matrices") {
  std::mt19937 rng(5);
  for (Eigen::Index k : {1, 2, 9, 24, 60}) {
    const Eigen::MatrixXd rotation = Eigen::HouseholderQR<Eigen::MatrixXd>(gaussian(k, rng)).householderQ();
    // A functional map as ZoomOut fits it (near an isometry's orthogonal map), and a general matrix.
    for (const Eigen::MatrixXd& c :
         {Eigen::MatrixXd(rotation + 0.2 * gaussian(k, rng) / std::sqrt(double(k))), gaussian(k, rng)}) {
      const Eigen::MatrixXd q = nearest_orthogonal(c);
      CHECK(orthogonality(q) < 1e-12);
      CHECK((q - polar_by_svd(c)).norm() < 1e-10 * std::sqrt(double(k)));
    }
    // An orthogonal matrix is its own nearest; a scaled one keeps its orthogonal factor.
    CHECK((nearest_orthogonal(rotation) - rotation).norm() < 1e-12);
    CHECK((nearest_orthogonal(3.0 * rotation) - rotation).norm() < 1e-12);
  }
}

TEST_CASE("procrustes: singular, ill-conditioned and non-finite matrices go to the SVD") {
  std::mt19937 rng(9);
  Eigen::MatrixXd c = gaussian(12, rng);
  // Rank 11: the polar factor is not unique, but the answer is still orthogonal and still the SVD's.
  Eigen::JacobiSVD<Eigen::MatrixXd> svd(c, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Eigen::VectorXd s = svd.singularValues();
  s[11] = 1e-12;
  const Eigen::MatrixXd nearly = svd.matrixU() * s.asDiagonal() * svd.matrixV().transpose();
  CHECK(orthogonality(nearest_orthogonal(nearly)) < 1e-10);
  CHECK((nearest_orthogonal(nearly) - svd.matrixU() * svd.matrixV().transpose()).norm() < 1e-6);
  s[11] = 0;
  CHECK(orthogonality(nearest_orthogonal(svd.matrixU() * s.asDiagonal() * svd.matrixV().transpose())) < 1e-10);
  CHECK(nearest_orthogonal(Eigen::MatrixXd::Zero(4, 4)).allFinite());
  Eigen::MatrixXd bad = c;
  bad(3, 4) = std::numeric_limits<double>::quiet_NaN();
  CHECK_NOTHROW(nearest_orthogonal(bad));
  CHECK(nearest_orthogonal(Eigen::MatrixXd(0, 0)).size() == 0);
  CHECK_THROWS_AS(nearest_orthogonal(Eigen::MatrixXd(3, 4)), std::invalid_argument);
}
