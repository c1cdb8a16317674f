// The first eigenfunctions of the Laplace-Beltrami operator (cotangent stiffness, lumped mass):
// the smooth, intrinsic basis in which a near-isometric map between two shapes is a small, nearly
// diagonal matrix (functional maps, Ovsjanikov et al. 2012).
#pragma once

#include "algorithms/geometry/surface.h"

#include <Eigen/Core>
#include <Eigen/SparseCore>

#include <functional>

namespace isoring::laplace {

// W: the cotangent stiffness matrix (symmetric, positive semi-definite, rows summing to 0);
// mass: the lumped (barycentric) vertex areas. Degenerate faces contribute nothing.
struct Operator {
  Eigen::SparseMatrix<double> stiffness;
  Eigen::VectorXd mass;
};
Operator cotangent_operator(const Surface& surface);

struct Basis {
  Eigen::VectorXd eigenvalues;  // ascending, for the shape scaled to unit area
  Eigen::MatrixXd vectors;      // #V x k, orthonormal under the mass of the unit-area shape; rows of
                                // vertices in no face are 0
};

// The k eigenpairs of W x = lambda M x with the smallest eigenvalues (shift-invert Lanczos through
// Spectra, a sparse Cholesky factor of W - sigma M). Throws std::runtime_error when isoring was built
// without Spectra, or when the solver does not converge.
// `tolerance` is Spectra's, relative to each eigenvalue of the shift-inverted operator.
// `check` (when given) is called before every product with the operator and before the vectors are
// assembled; it may throw to stop the solver (a stop request), which it then does within one restart.
Basis smallest_eigenpairs(const Surface& surface, int k, double tolerance = 1e-8,
                          const std::function<void()>& check = {});

bool available();

}  // namespace isoring::laplace
