// The functional map's reduced operators (k x k on the first k basis functions) of many fields at
// once, as functional_map.h's energy uses them:
//   multiplication by f:  Phi^T M diag(f) Phi
//   orientation by f:     g -> <n x grad f, grad g> per face, carried to the vertices by area: Phi^T K Phi
// Made together, a block of rows at a time, so that each block of Phi is read once for every field
// and the products are few and wide (one per block) rather than two per field over the whole mesh.
#pragma once

#include "algorithms/geometry/surface.h"

#include <Eigen/Core>

#include <vector>

namespace isoring::reduced_operators {

// Phi^T M diag(f_i) Phi for each column f_i of `fields`. phi: #V x k; mass: #V (lumped); fields: #V x n.
std::vector<Eigen::MatrixXd> multiplication(const Eigen::Ref<const Eigen::MatrixXd>& phi, const Eigen::VectorXd& mass,
                                            const Eigen::Ref<const Eigen::MatrixXd>& fields);

// Phi^T K_i Phi for each column f_i of `fields`. The face normals follow the face order, so the surface
// must be consistently oriented for these to mean anything. Faces of no area (or a non-finite one)
// add nothing.
std::vector<Eigen::MatrixXd> orientation(const Surface& surface, const Eigen::Ref<const Eigen::MatrixXd>& phi,
                                         const Eigen::Ref<const Eigen::MatrixXd>& fields);

}  // namespace isoring::reduced_operators
