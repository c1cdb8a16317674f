#include "algorithms/spectral/reduced_operators.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace isoring::reduced_operators {

namespace {

// Rows (vertices or faces) per block: a block's right-hand side, n fields x k columns, stays within a
// few hundred KiB for the paper graph's 10 x 40.
constexpr Eigen::Index kBlock = 256;

// The k x (n k) stack [P_1 ... P_n] cut into the n operators.
std::vector<Eigen::MatrixXd> split(const Eigen::MatrixXd& stack, Eigen::Index k, Eigen::Index n) {
  std::vector<Eigen::MatrixXd> out;
  for (Eigen::Index i = 0; i < n; ++i) out.push_back(stack.middleCols(i * k, k));
  return out;
}

}  // namespace

// sum over vertex blocks of Phi_b^T [diag(m f_1) Phi_b ... diag(m f_n) Phi_b].
std::vector<Eigen::MatrixXd> multiplication(const Eigen::Ref<const Eigen::MatrixXd>& phi, const Eigen::VectorXd& mass,
                                            const Eigen::Ref<const Eigen::MatrixXd>& fields) {
  const Eigen::Index nv = phi.rows(), k = phi.cols(), n = fields.cols();
  if (mass.size() != nv || fields.rows() != nv)
    throw std::invalid_argument("reduced operators: the basis, mass and fields must have a row per vertex");
  Eigen::MatrixXd stack = Eigen::MatrixXd::Zero(k, n * k);
  Eigen::MatrixXd right(std::min(nv, kBlock), n * k);
  for (Eigen::Index first = 0; first < nv; first += kBlock) {
    const Eigen::Index rows = std::min(kBlock, nv - first);
    const auto block = phi.middleRows(first, rows);
    for (Eigen::Index i = 0; i < n; ++i)
      right.block(0, i * k, rows, k) =
          mass.segment(first, rows).cwiseProduct(fields.col(i).segment(first, rows)).asDiagonal() * block;
    stack.noalias() += block.transpose() * right.topRows(rows);
  }
  return split(stack, k, n);
}

// Per face, with grad_c the gradients of the barycentric coordinates and tw twice the area:
// <n x grad f, grad_c> = (f_{c+2} - f_{c+1}) / tw, since unit . (grad_d x grad_c) = 1 / tw for the cyclic
// pairs (d, c) and -1 / tw for the others. The corner mean of phi_i times the area, (tw / 6) sum_j
// phi_i(j), cancels tw: each face adds (sum_j phi(j))^T (1/6) sum_c (f_{c+2} - f_{c+1}) phi(c), its area
// only deciding whether it counts. Faces by blocks, as columns of the transposed basis (contiguous).
std::vector<Eigen::MatrixXd> orientation(const Surface& surface, const Eigen::Ref<const Eigen::MatrixXd>& phi,
                                         const Eigen::Ref<const Eigen::MatrixXd>& fields) {
  const Eigen::Index k = phi.cols(), n = fields.cols(), nf = surface.n_faces();
  if (phi.rows() != surface.n_vertices() || fields.rows() != phi.rows())
    throw std::invalid_argument("reduced operators: the basis and fields must have a row per vertex of the surface");
  const Eigen::MatrixXd phi_t = phi.transpose(), fields_t = fields.transpose();
  Eigen::MatrixXd stack = Eigen::MatrixXd::Zero(k, n * k);
  Eigen::MatrixXd corner_sums(k, std::min(nf, kBlock));  // a column per face
  Eigen::MatrixXd along(n * k, std::min(nf, kBlock));    // a column per face, field i in rows i k ..
  for (Eigen::Index first = 0; first < nf; first += kBlock) {
    const Eigen::Index rows = std::min(kBlock, nf - first);
    for (Eigen::Index r = 0; r < rows; ++r) {
      const auto f = static_cast<size_t>(first + r);
      const Face& t = surface.faces[f];
      if (!(surface.face_areas[f] > 0) || !std::isfinite(surface.face_areas[f])) {
        corner_sums.col(r).setZero();
        along.col(r).setZero();
        continue;
      }
      const auto p0 = phi_t.col(t[0]), p1 = phi_t.col(t[1]), p2 = phi_t.col(t[2]);
      corner_sums.col(r) = p0 + p1 + p2;
      for (Eigen::Index i = 0; i < n; ++i) {
        const double f0 = fields_t(i, t[0]), f1 = fields_t(i, t[1]), f2 = fields_t(i, t[2]);
        along.col(r).segment(i * k, k) = ((f2 - f1) / 6.0) * p0 + ((f0 - f2) / 6.0) * p1 + ((f1 - f0) / 6.0) * p2;
      }
    }
    stack.noalias() += corner_sums.leftCols(rows) * along.leftCols(rows).transpose();
  }
  return split(stack, k, n);
}

}  // namespace isoring::reduced_operators
