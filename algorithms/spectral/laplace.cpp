#include "algorithms/spectral/laplace.h"

#include <Eigen/Geometry>
#include <Eigen/SparseCholesky>

#include <algorithm>
#include <cmath>
#include <numeric>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#ifdef ISORING_HAVE_SPECTRA
#include <Spectra/SymEigsShiftSolver.h>
#endif

namespace isoring::laplace {

Operator cotangent_operator(const Surface& surface) {
  const int n = surface.n_vertices();
  std::vector<Eigen::Triplet<double>> triplets;
  triplets.reserve(surface.faces.size() * 12);
  Eigen::VectorXd mass = Eigen::VectorXd::Zero(n);
  for (const Face& f : surface.faces) {
    const Vec3 p[3] = {surface.positions[f[0]], surface.positions[f[1]], surface.positions[f[2]]};
    const double twice_area = (p[1] - p[0]).cross(p[2] - p[0]).norm();
    if (!(twice_area > 0) || !std::isfinite(twice_area)) continue;
    for (int c = 0; c < 3; ++c) {
      // The corner at c weighs the opposite edge (a, b) by cot(angle c) / 2.
      const int a = (c + 1) % 3, b = (c + 2) % 3;
      const double w = 0.5 * (p[a] - p[c]).dot(p[b] - p[c]) / twice_area;
      triplets.emplace_back(f[a], f[b], -w);
      triplets.emplace_back(f[b], f[a], -w);
      triplets.emplace_back(f[a], f[a], w);
      triplets.emplace_back(f[b], f[b], w);
      mass[f[c]] += twice_area / 6.0;
    }
  }
  Operator op;
  op.stiffness.resize(n, n);
  op.stiffness.setFromTriplets(triplets.begin(), triplets.end());
  op.mass = std::move(mass);
  return op;
}

#ifdef ISORING_HAVE_SPECTRA

namespace {

// (A - sigma I)^-1 for A = M^-1/2 W M^-1/2 on the vertices that have mass, as Spectra's shift-invert
// mode wants it: y = M^1/2 (W - sigma M)^-1 M^1/2 x. W - sigma M is positive definite for sigma < 0.
class ShiftInvert {
 public:
  using Scalar = double;
  ShiftInvert(const Eigen::SparseMatrix<double>& w, const Eigen::VectorXd& mass, const std::function<void()>& check)
      : w_(w), sqrt_mass_(mass.cwiseSqrt()), mass_(mass), check_(check) {}
  Eigen::Index rows() const { return w_.rows(); }
  Eigen::Index cols() const { return w_.cols(); }
  void set_shift(double sigma) {
    Eigen::SparseMatrix<double> shifted = w_;
    for (Eigen::Index i = 0; i < shifted.rows(); ++i) shifted.coeffRef(i, i) -= sigma * mass_[i];
    solver_.compute(shifted);
    if (solver_.info() != Eigen::Success)
      throw std::runtime_error("laplace: the shifted cotangent matrix is not positive definite (a degenerate mesh)");
  }
  void perform_op(const double* x_in, double* y_out) const {
    // Spectra's restarts cannot be entered, but each one is followed by products: a stop thrown here
    // waits at most one restart (the issue measured 30 s and 124 s with no check at all).
    if (check_) check_();
    Eigen::Map<const Eigen::VectorXd> x(x_in, rows());
    Eigen::Map<Eigen::VectorXd> y(y_out, rows());
    // Into y through one scratch vector: no allocation per product (Lanczos asks for hundreds).
    scratch_ = sqrt_mass_.cwiseProduct(x);
    solver_._solve_impl(scratch_, y);
    y.array() *= sqrt_mass_.array();
  }

 private:
  const Eigen::SparseMatrix<double>& w_;
  Eigen::VectorXd sqrt_mass_, mass_;
  mutable Eigen::VectorXd scratch_;
  const std::function<void()>& check_;
  Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> solver_;
};

}  // namespace

bool available() { return true; }

Basis smallest_eigenpairs(const Surface& surface, int k, double tolerance, const std::function<void()>& check) {
  if (k < 1) throw std::invalid_argument("laplace: at least one eigenpair must be asked for");
  Operator op = cotangent_operator(surface);
  // Unit area: eigenvalues and the vectors' scale then do not depend on the mesh's unit of length.
  const double area = op.mass.sum();
  if (!(area > 0)) throw std::runtime_error("laplace: the surface has no area");
  op.mass /= area;
  // Vertices in no face (no mass) are left out of the problem and get zero rows.
  std::vector<int> active, slot(surface.n_vertices(), -1);
  for (int v = 0; v < surface.n_vertices(); ++v)
    if (op.mass[v] > 0) {
      slot[v] = static_cast<int>(active.size());
      active.push_back(v);
    }
  const int n = static_cast<int>(active.size());
  if (k >= n)
    throw std::runtime_error("laplace: " + std::to_string(k) + " eigenpairs asked of a mesh with " + std::to_string(n) +
                             " vertices in faces");
  std::vector<Eigen::Triplet<double>> triplets;
  for (int c = 0; c < op.stiffness.outerSize(); ++c)
    for (Eigen::SparseMatrix<double>::InnerIterator it(op.stiffness, c); it; ++it)
      if (slot[it.row()] >= 0 && slot[it.col()] >= 0) triplets.emplace_back(slot[it.row()], slot[it.col()], it.value());
  Eigen::SparseMatrix<double> w(n, n);
  w.setFromTriplets(triplets.begin(), triplets.end());
  Eigen::VectorXd mass(n);
  for (int i = 0; i < n; ++i) mass[i] = op.mass[active[i]];

  if (check) check();
  // The solver (its factor and Lanczos vectors) is gone before the basis is made, which then reuses its
  // memory rather than fresh pages.
  const auto solved = [&] {
    ShiftInvert shift_invert(w, mass, check);
    const int ncv = std::min(n, std::max(k + 20, 2 * k));
    // sigma below the spectrum's bottom (0) keeps W - sigma M definite; -1 is far below the first non-zero
    // eigenvalue of a unit-area shape (about 4 pi / (its elongation)) and far from 0 in floating point.
    Spectra::SymEigsShiftSolver<ShiftInvert> eigs(shift_invert, k, ncv, -1.0);
    eigs.init();
    eigs.compute(Spectra::SortRule::LargestMagn, 1000, tolerance);
    if (eigs.info() != Spectra::CompInfo::Successful)
      throw std::runtime_error("laplace: the eigen solver did not converge for " + std::to_string(k) + " eigenpairs");
    if (check) check();  // the vectors below cost about one restart
    return std::pair<Eigen::VectorXd, Eigen::MatrixXd>{eigs.eigenvalues(), eigs.eigenvectors()};
  }();
  // Named references rather than a structured binding: clang 14 (the sanitized build) cannot capture a
  // binding in the lambda below.
  const Eigen::VectorXd& values = solved.first;
  const Eigen::MatrixXd& y = solved.second;
  std::vector<int> order(k);
  std::iota(order.begin(), order.end(), 0);
  std::sort(order.begin(), order.end(), [&](int a, int b) { return values[a] < values[b]; });
  Basis basis;
  basis.eigenvalues.resize(k);
  basis.vectors = Eigen::MatrixXd::Zero(surface.n_vertices(), k);
  for (int j = 0; j < k; ++j) {
    basis.eigenvalues[j] = std::max(0.0, values[order[j]]);
    for (int i = 0; i < n; ++i) basis.vectors(active[i], j) = y(i, order[j]) / std::sqrt(mass[i]);
  }
  return basis;
}

#else

bool available() { return false; }

Basis smallest_eigenpairs(const Surface&, int, double, const std::function<void()>&) {
  throw std::runtime_error("laplace: isoring was built without Spectra, which the Laplace-Beltrami basis needs");
}

#endif

}  // namespace isoring::laplace
