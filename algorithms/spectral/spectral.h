// Spectral matching (Leordeanu & Hebert 2005) on an affinity matrix M over candidate assignments: the
// principal eigenvector of M scores each candidate, and IPFP (Leordeanu, Hebert & Sukthankar 2009) turns a
// continuous score vector into a one-to-one binary solution that climbs x^T M x.
//
// M must be square, symmetric and non-negative with finite entries. Symmetry is not checked (it would cost a
// transpose of a large matrix); the solvers read M as if it were symmetric (power iteration multiplies by
// M^T, Lanczos reads the lower triangle), so a non-symmetric M gives solver-dependent results.
#pragma once

#include "algorithms/matching/assignment.h"

#include <Eigen/Core>
#include <Eigen/SparseCore>

#include <vector>

namespace isoring::spectral {

struct EigenOptions {
  int max_iterations = 1000;
  double tolerance = 1e-10;  // power iteration: change of the unit vector; lanczos: relative Ritz residual
};

struct EigenResult {
  Eigen::VectorXd vector;   // unit norm, entries >= 0
  double eigenvalue = 0.0;  // Rayleigh quotient x^T M x
  int iterations = 0;       // update steps (power iteration) or restarts (lanczos)
  double residual = 0.0;    // ||M x - eigenvalue x||
  bool converged = false;
};

// Power iteration from the uniform vector (deterministic; it cannot be orthogonal to the Perron vector of a
// non-negative M). It iterates with M + s I, where s is a tenth of the uniform vector's Rayleigh quotient
// (a lower bound of the top eigenvalue): for non-negative M the most negative eigenvalue can be -lambda_max
// (bipartite structure), where plain iteration oscillates forever; the shift makes the top eigenvalue
// strictly dominant and slows ordinary cases only slightly. An all-zero M returns the uniform vector with
// eigenvalue 0. Throws std::invalid_argument for non-square M or negative or non-finite entries.
EigenResult power_iteration(const Eigen::SparseMatrix<double>& M, const EigenOptions& options = {});

// True when the library was built with Spectra, so that lanczos() works.
bool lanczos_available();

// Largest algebraic eigenpair by Spectra's restarted Lanczos (SymEigsSolver on the lower triangle of M),
// started from the uniform vector; same conventions and checks as power_iteration. For a non-negative M the
// largest algebraic eigenvalue is the spectral radius. Throws std::runtime_error when built without Spectra.
EigenResult lanczos(const Eigen::SparseMatrix<double>& M, const EigenOptions& options = {});

struct IpfpOptions {
  int max_iterations = 50;
  // How each step projects onto the discrete set: the optimal assignment, or the greedy one (the
  // thesis's second matcher), so the matcher choice still matters with IPFP on.
  bool greedy_projection = false;
};

struct IpfpResult {
  std::vector<int> row_to_col;  // best binary solution seen; -1 for unassigned rows
  double score = 0.0;           // x^T M x of that solution
  int iterations = 0;           // fixed-point steps taken
};

// Integer projected fixed point for max x^T M x over one-to-one binary x. Index k of M and of start stands
// for candidates[k] (source row candidates[k].row to target column candidates[k].col; .weight is ignored).
// Each step projects M x on the discrete set with assignment::solve_max_sparse (or assignment::greedy
// with greedy_projection), so candidates with
// (M x)_k <= 0 are never chosen and rows may stay unassigned; then it line-searches x towards that binary
// point, clamping the step to [0, 1]. Stops when x no longer changes or after max_iterations; returns the
// best binary point by score. Throws std::invalid_argument on mismatched sizes, out-of-range candidates,
// a pair listed twice or a non-finite start.
IpfpResult ipfp(const Eigen::SparseMatrix<double>& M, const std::vector<assignment::Candidate>& candidates, int rows,
                int cols, const Eigen::VectorXd& start, const IpfpOptions& options = {});

// x^T M x for the binary x that is 1 at the given candidate indices (a repeated index counts once).
// Throws std::invalid_argument for indices outside M.
double score(const Eigen::SparseMatrix<double>& M, const std::vector<int>& chosen_candidate_indices);

}  // namespace isoring::spectral
