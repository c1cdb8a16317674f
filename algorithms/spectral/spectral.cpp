#include "algorithms/spectral/spectral.h"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>
#include <stdexcept>
#include <string>
#include <unordered_map>

#ifdef ISORING_HAVE_SPECTRA
#include <Spectra/MatOp/SparseSymMatProd.h>
#include <Spectra/SymEigsSolver.h>
#endif

namespace isoring::spectral {

namespace {

using SpMat = Eigen::SparseMatrix<double>;

// Fraction of the uniform Rayleigh quotient used as the power-iteration shift (see spectral.h).
constexpr double kShiftFraction = 0.1;

// Checks the documented preconditions that are cheap (one pass over the stored entries) and reports
// whether any entry is non-zero.
bool check_affinity(const char* who, const SpMat& M) {
  if (M.rows() != M.cols()) {
    throw std::invalid_argument(std::string(who) + ": M is " + std::to_string(M.rows()) + " x " +
                                std::to_string(M.cols()) + ", not square");
  }
  bool nonzero = false;
  for (Eigen::Index j = 0; j < M.outerSize(); ++j) {
    for (SpMat::InnerIterator it(M, j); it; ++it) {
      const double v = it.value();
      if (!std::isfinite(v) || v < 0.0) {
        throw std::invalid_argument(std::string(who) + ": M(" + std::to_string(it.row()) + ", " +
                                    std::to_string(it.col()) + ") = " + std::to_string(v) +
                                    " is negative or not finite");
      }
      nonzero = nonzero || v > 0.0;
    }
  }
  return nonzero;
}

// M x for a symmetric M: the transposed product reads each stored column as a dot product, which is
// faster than scattering columns and gives the same result.
void multiply(const SpMat& M, const Eigen::VectorXd& x, Eigen::VectorXd& y) { y.noalias() = M.transpose() * x; }

// Sign, clamping and the reported eigenvalue and residual, shared by both eigen solvers. Negative entries
// left after the sign flip are round-off around the zeros of a reducible M.
void finish(const SpMat& M, Eigen::VectorXd x, EigenResult& result) {
  if (x.sum() < 0.0) x = -x;
  x = x.cwiseMax(0.0);
  const double norm = x.norm();
  if (norm > 0.0) x /= norm;
  Eigen::VectorXd y;
  multiply(M, x, y);
  result.eigenvalue = x.dot(y);
  result.residual = (y - result.eigenvalue * x).norm();
  result.vector = std::move(x);
}

// The answer for an empty or all-zero M: every unit vector is an eigenvector, the uniform one is the
// deterministic choice.
EigenResult trivial(Eigen::Index n) {
  EigenResult result;
  result.vector = n > 0 ? Eigen::VectorXd::Constant(n, 1.0 / std::sqrt(static_cast<double>(n))) : Eigen::VectorXd();
  result.converged = true;
  return result;
}

}  // namespace

EigenResult power_iteration(const SpMat& M, const EigenOptions& options) {
  const bool nonzero = check_affinity("spectral::power_iteration", M);
  const Eigen::Index n = M.rows();
  if (n == 0 || !nonzero) return trivial(n);

  EigenResult result;
  Eigen::VectorXd x = Eigen::VectorXd::Constant(n, 1.0 / std::sqrt(static_cast<double>(n)));
  Eigen::VectorXd y, next;
  multiply(M, x, y);
  // x^T M x > 0 here: M is non-negative, not all zero, and x is positive.
  const double shift = kShiftFraction * x.dot(y);
  while (result.iterations < options.max_iterations) {
    next = y + shift * x;
    next /= next.norm();
    ++result.iterations;
    const double change = (next - x).norm();
    x.swap(next);
    if (change < options.tolerance) {
      result.converged = true;
      break;
    }
    multiply(M, x, y);
  }
  finish(M, std::move(x), result);
  return result;
}

#ifdef ISORING_HAVE_SPECTRA

bool lanczos_available() { return true; }

EigenResult lanczos(const SpMat& M, const EigenOptions& options) {
  const bool nonzero = check_affinity("spectral::lanczos", M);
  const Eigen::Index n = M.rows();
  if (n == 0 || !nonzero) return trivial(n);
  EigenResult result;
  if (n == 1) {
    // Spectra needs n >= 2 (it asks for nev < n).
    result.converged = true;
    finish(M, Eigen::VectorXd::Ones(1), result);
    return result;
  }

  Spectra::SparseSymMatProd<double> op(M);
  // 20 Lanczos vectors is Spectra's usual advice for a single eigenpair; it cannot exceed n.
  const Eigen::Index ncv = std::min<Eigen::Index>(n, 20);
  Spectra::SymEigsSolver<Spectra::SparseSymMatProd<double>> eigs(op, 1, ncv);
  const Eigen::VectorXd start = Eigen::VectorXd::Constant(n, 1.0 / std::sqrt(static_cast<double>(n)));
  eigs.init(start.data());
  eigs.compute(Spectra::SortRule::LargestAlge, std::max(options.max_iterations, 1), options.tolerance);
  result.iterations = static_cast<int>(eigs.num_iterations());
  result.converged = eigs.info() == Spectra::CompInfo::Successful;
  // Spectra hands out converged vectors only; otherwise the start vector is reported with its residual.
  finish(M, result.converged ? Eigen::VectorXd(eigs.eigenvectors(1).col(0)) : start, result);
  return result;
}

#else

bool lanczos_available() { return false; }

EigenResult lanczos(const SpMat&, const EigenOptions&) {
  throw std::runtime_error("spectral::lanczos: isoring was built without Spectra; use power_iteration");
}

#endif

double score(const SpMat& M, const std::vector<int>& chosen_candidate_indices) {
  if (M.rows() != M.cols()) throw std::invalid_argument("spectral::score: M is not square");
  const Eigen::Index n = M.rows();
  std::vector<char> chosen(n, 0);
  std::vector<int> columns;
  columns.reserve(chosen_candidate_indices.size());
  for (const int k : chosen_candidate_indices) {
    if (k < 0 || k >= n) {
      throw std::invalid_argument("spectral::score: index " + std::to_string(k) + " is outside M (" +
                                  std::to_string(n) + ")");
    }
    if (!chosen[k]) columns.push_back(k);
    chosen[k] = 1;
  }
  double total = 0.0;
  for (const int j : columns) {
    for (SpMat::InnerIterator it(M, j); it; ++it) {
      if (chosen[it.index()]) total += it.value();
    }
  }
  return total;
}

IpfpResult ipfp(const SpMat& M, const std::vector<assignment::Candidate>& candidates, int rows, int cols,
                const Eigen::VectorXd& start, const IpfpOptions& options) {
  const Eigen::Index n = static_cast<Eigen::Index>(candidates.size());
  if (M.rows() != n || M.cols() != n || start.size() != n) {
    throw std::invalid_argument("spectral::ipfp: M is " + std::to_string(M.rows()) + " x " + std::to_string(M.cols()) +
                                " and start has " + std::to_string(start.size()) + " entries, but there are " +
                                std::to_string(n) + " candidates");
  }
  if (!start.allFinite()) throw std::invalid_argument("spectral::ipfp: start is not finite");
  if (rows < 0 || cols < 0) throw std::invalid_argument("spectral::ipfp: negative problem size");
  // The projection reports (row, col) pairs; this maps them back to candidate indices.
  std::unordered_map<long long, int> index_of;
  index_of.reserve(candidates.size());
  for (int k = 0; k < n; ++k) {
    const assignment::Candidate& c = candidates[k];
    if (c.row < 0 || c.row >= rows || c.col < 0 || c.col >= cols) {
      throw std::invalid_argument("spectral::ipfp: candidate " + std::to_string(k) + " is outside " +
                                  std::to_string(rows) + " x " + std::to_string(cols));
    }
    const long long key = static_cast<long long>(c.row) * cols + c.col;
    if (!index_of.emplace(key, k).second) {
      throw std::invalid_argument("spectral::ipfp: candidates " + std::to_string(index_of[key]) + " and " +
                                  std::to_string(k) + " are the same pair");
    }
  }

  IpfpResult result;
  result.row_to_col.assign(rows, -1);
  std::vector<int> best, chosen;
  double best_score = -std::numeric_limits<double>::infinity();
  std::vector<assignment::Candidate> entries = candidates, positive;
  Eigen::VectorXd x = start, b(n), d(n), Mx, Mb, Md;
  multiply(M, x, Mx);
  while (result.iterations < options.max_iterations) {
    ++result.iterations;
    // Discrete maximizer of the linear approximation (M x)^T b.
    for (Eigen::Index k = 0; k < n; ++k) entries[k].weight = Mx[k];
    assignment::Result projected;
    if (options.greedy_projection) {
      positive.clear();
      for (const auto& e : entries)
        if (e.weight > 0) positive.push_back(e);
      projected = assignment::greedy(rows, cols, positive);
    } else {
      projected = assignment::solve_max_sparse(rows, cols, entries);
    }
    b.setZero();
    chosen.clear();
    for (int r = 0; r < rows; ++r) {
      if (projected.row_to_col[r] < 0) continue;
      const int k = index_of.at(static_cast<long long>(r) * cols + projected.row_to_col[r]);
      b[k] = 1.0;
      chosen.push_back(k);
    }
    multiply(M, b, Mb);
    const double b_score = b.dot(Mb);
    if (b_score > best_score) {
      best_score = b_score;
      best = chosen;
    }

    // Exact line search of the quadratic x^T M x on the segment from x to b (M is symmetric).
    d = b - x;
    Md = Mb - Mx;
    const double C = Mx.dot(d);
    const double D = d.dot(Md);
    double step = 1.0;
    if (D < 0.0) step = std::clamp(-C / D, 0.0, 1.0);
    const double change = step * d.lpNorm<Eigen::Infinity>();
    if (step == 1.0) {
      x = b;
      Mx = Mb;
    } else {
      x += step * d;
      Mx += step * Md;
    }
    if (change <= 1e-12 * std::max(1.0, x.lpNorm<Eigen::Infinity>())) break;
  }

  for (const int k : best) result.row_to_col[candidates[k].row] = candidates[k].col;
  result.score = score(M, best);
  return result;
}

}  // namespace isoring::spectral
