#include "algorithms/spectral/commuting_normal.h"

#include <oneapi/tbb/parallel_for.h>

#include <stdexcept>

namespace isoring::commuting_normal {

namespace {

// One term w kron(a, b) of the normal matrix.
struct KroneckerTerm {
  double w;
  Eigen::MatrixXd a, b;
};

// n += the sum of the terms, block by block: each k x k block of the (k^2 x k^2) matrix is summed over
// the terms in cache and written once, where a pass per term streamed the whole matrix each time.
// Only the blocks on and below the diagonal.
void add_kronecker_sum(Eigen::MatrixXd& n, const std::vector<KroneckerTerm>& terms) {
  if (terms.empty()) return;
  const Eigen::Index k = terms.front().a.rows();
  tbb::parallel_for(Eigen::Index{0}, k, [&](Eigen::Index q) {
    Eigen::MatrixXd block(k, k);
    for (Eigen::Index p = q; p < k; ++p) {
      block.setZero();
      bool any = false;
      for (const KroneckerTerm& t : terms) {
        const double s = t.w * t.a(p, q);
        if (s == 0) continue;
        block += s * t.b;
        any = true;
      }
      if (any) n.block(p * k, q * k, k, k) += block;
    }
  });
}

// n += w kron(a, I): each k x k block is a multiple of the identity, so only its diagonal is touched
// (on and below the diagonal blocks, as add_kronecker_sum).
void add_kronecker_identity(Eigen::MatrixXd& n, double w, const Eigen::MatrixXd& a) {
  const Eigen::Index k = a.rows();
  for (Eigen::Index p = 0; p < k; ++p)
    for (Eigen::Index q = 0; q <= p; ++q) {
      const double s = w * a(p, q);
      if (s != 0) n.block(p * k, q * k, k, k).diagonal().array() += s;
    }
}

}  // namespace

void add(Eigen::MatrixXd& normal, Eigen::MatrixXd left, Eigen::MatrixXd right, const std::vector<Term>& terms) {
  const Eigen::Index k = left.rows();
  if (left.cols() != k || right.rows() != k || right.cols() != k || normal.rows() != k * k || normal.cols() != k * k)
    throw std::invalid_argument("commuting normal: the matrices' sizes do not agree");
  for (const Term& t : terms)
    if (t.p.rows() != k || t.p.cols() != k || t.q.rows() != k || t.q.cols() != k)
      throw std::invalid_argument("commuting normal: an operator is not k x k");
  // The I x . and . x I parts of all operators add up before they enter the matrix.
  std::vector<KroneckerTerm> kron;
  for (const Term& t : terms) {
    if (t.weight <= 0) continue;
    left += t.weight * (t.p.transpose() * t.p);
    right += t.weight * (t.q * t.q.transpose());
    kron.push_back({-t.weight * t.sign, t.q.transpose(), t.p.transpose()});
    kron.push_back({-t.weight * t.sign, t.q, t.p});
  }
  kron.push_back({1.0, Eigen::MatrixXd::Identity(k, k), left});
  add_kronecker_sum(normal, kron);
  add_kronecker_identity(normal, 1.0, right);
}

}  // namespace isoring::commuting_normal
