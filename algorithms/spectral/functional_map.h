// A functional map from descriptors alone (Ovsjanikov et al. 2012), with the orientation-aware
// operator term of Ren, Poulenard, Wonka and Ovsjanikov (2018): a start for ZoomOut that owes nothing
// to the sparse feature matching, and that tells a direct map from its left-right mirror.
//
// Convention (as zoomout.h): C is k x k with PhiS(s) C ~ PhiT(t(s)) for the point map t, so C takes a
// target function's coefficients to those of its pull-back onto the source. Descriptor f_S ~ f_T o t
// then reads A ~ C B (A, B the descriptors' coefficients), and an operator P_T that the map carries to
// P_S reads P_S C ~ C P_T. The energy, minimised in closed form (a k^2 x k^2 linear system):
//   ||C B - A||^2 + laplacian ||Lambda_S C - C Lambda_T||^2
//     + commutativity sum_f ||X_S^f C - C X_T^f||^2          (multiplication by f, Nogneng & Ovsjanikov 2017)
//     + orientation  sum_f ||O_S^f C - sign C O_T^f||^2      (g -> <n x grad f, grad g>, Ren et al. 2018)
// sign = +1 asks for a direct map, -1 for a mirrored one. A mirrored map of a shape onto itself is its
// left-right intrinsic symmetry: the identity, the other minimiser of the first terms, is excluded.
#pragma once

#include "algorithms/geometry/surface.h"

#include <Eigen/Core>

#include <vector>

namespace isoring::functional_map {

// The wave kernel signature (Aubry, Schlickewei and Cremers 2011) at every vertex: `count` log-energies
// spread over the basis's eigenvalues, each a band-pass of the squared eigenfunctions. eigenvalues:
// ascending, the first (constant function) is skipped; vectors: #V x k. Returns #V x count.
Eigen::MatrixXd wave_kernel_signature(const Eigen::Ref<const Eigen::VectorXd>& eigenvalues,
                                      const Eigen::Ref<const Eigen::MatrixXd>& vectors, int count,
                                      double variance = 6.0);

// The lumped (barycentric) vertex areas of the surface scaled to unit area: the mass under which the
// bases of laplace_basis.h are orthonormal.
Eigen::VectorXd unit_area_mass(const Surface& surface);

// Reduced operators (k x k) on the first k basis functions, of one field (reduced_operators.h makes
// many at once):
// multiplication by f: Phi^T M diag(f) Phi;
Eigen::MatrixXd multiplication_operator(const Eigen::Ref<const Eigen::MatrixXd>& phi, const Eigen::VectorXd& mass,
                                        const Eigen::VectorXd& f);
// g -> <n x grad f, grad g> per face, carried to the vertices by area: Phi^T K Phi. The face normals
// follow the face order, so the surface must be consistently oriented.
Eigen::MatrixXd orientation_operator(const Surface& surface, const Eigen::MatrixXd& phi, const Eigen::VectorXd& f);

struct Options {
  int k = 40;                     // basis functions of the map
  int descriptors = 60;           // wave kernel energies fitted
  int operator_descriptors = 10;  // of those, evenly chosen, the ones whose operators enter the energy
  double laplacian = 1e-2;        // weight of the commutativity with the Laplacians (eigenvalues over the largest)
  double commutativity = 1e-1;    // weight of the descriptors' multiplication operators
  double orientation = 1.0;       // weight of the orientation operators (0: an orientation-blind map)
  int sign = 1;                   // +1 direct, -1 mirrored
};

// Views of a basis held elsewhere (a LaplaceBasis): no copy of its #V x 60 vectors.
struct Shape {
  const Surface* surface = nullptr;
  Eigen::Ref<const Eigen::VectorXd> eigenvalues;  // ascending, unit-area shape
  Eigen::Ref<const Eigen::MatrixXd> vectors;      // #V x (at least k)
};

struct Result {
  Eigen::MatrixXd map;              // C, k x k
  double descriptor_residual = 0;   // ||C B - A|| / ||A||
  double orientation_residual = 0;  // sum_f ||O_S C - sign C O_T|| / sum_f ||O_S||
};

// What a shape brings to any map it takes part in, computed once (a shape matched to another and to
// itself need not pay twice): its first k functions, mass, normalised descriptors and their
// coefficients, and the reduced operators of the chosen descriptors.
struct Prepared {
  Eigen::VectorXd eigenvalues;                  // the first k (their count is the maps' basis size)
  Eigen::VectorXd mass;                         // unit-area lumped mass
  Eigen::MatrixXd descriptors;                  // #V x descriptors, unit norm under the mass
  Eigen::MatrixXd coefficients;                 // k x descriptors
  std::vector<Eigen::MatrixXd> multiplication;  // per chosen descriptor, k x k
  std::vector<Eigen::MatrixXd> orientation;     // per chosen descriptor, k x k (empty when its weight is 0)
};

// Throws std::invalid_argument on bad sizes (too few eigenpairs for k, mismatched vertex counts).
Prepared prepare(const Shape& shape, const Options& options);

// Both shapes prepared with the same options (k, descriptors, operator_descriptors, orientation > 0).
Result solve(const Prepared& source, const Prepared& target, const Options& options);
Result solve(const Shape& source, const Shape& target, const Options& options);

// The point map a functional map induces on `samples` (source vertices): each sample's row of PhiS C,
// nearest among the `candidates`' rows of PhiT (target vertices), all in C's k functions. With
// `orthogonal`, C is first replaced by the nearest orthogonal matrix: a least-squares map is shrunk
// towards 0, which would pull every image to the vertices nearest the embedding's origin.
// Returns one target vertex per sample.
std::vector<int> pointwise(const Eigen::MatrixXd& c, const Eigen::MatrixXd& phi_s, const Eigen::MatrixXd& phi_t,
                           const std::vector<int>& samples, const std::vector<int>& candidates, bool orthogonal = true);

}  // namespace isoring::functional_map
