#include "algorithms/spectral/functional_map.h"

#include "algorithms/geometry/kd_tree.h"
#include "algorithms/spectral/commuting_normal.h"
#include "algorithms/spectral/procrustes.h"
#include "algorithms/spectral/reduced_operators.h"
#include "algorithms/matching/zoomout.h"

#include <Eigen/Cholesky>
#include <Eigen/Geometry>
#include <Eigen/SparseCore>
#include <oneapi/tbb/parallel_invoke.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

namespace isoring::functional_map {

Eigen::MatrixXd wave_kernel_signature(const Eigen::Ref<const Eigen::VectorXd>& eigenvalues,
                                      const Eigen::Ref<const Eigen::MatrixXd>& vectors, int count, double variance) {
  if (count < 1) throw std::invalid_argument("wave kernel signature: at least one energy");
  if (eigenvalues.size() != vectors.cols())
    throw std::invalid_argument("wave kernel signature: eigenvalues and vectors differ in count");
  std::vector<int> used;  // the non-constant eigenfunctions
  for (Eigen::Index i = 0; i < eigenvalues.size(); ++i)
    if (eigenvalues[i] > 1e-9) used.push_back(static_cast<int>(i));
  if (used.size() < 2) throw std::invalid_argument("wave kernel signature: needs at least two non-zero eigenvalues");
  const double lo = std::log(eigenvalues[used.front()]), hi = std::log(eigenvalues[used.back()]);
  const double sigma = variance * (hi - lo) / count;
  // Energies inside the band the eigenvalues cover, two widths from either end (as Aubry et al.).
  const double first = lo + 2 * sigma, last = hi - 2 * sigma;
  Eigen::MatrixXd weights(static_cast<Eigen::Index>(used.size()), count);  // eigenfunction x energy
  for (int j = 0; j < count; ++j) {
    const double e = count == 1 ? 0.5 * (first + last) : first + (last - first) * j / (count - 1);
    double total = 0;
    for (size_t i = 0; i < used.size(); ++i) {
      const double d = e - std::log(eigenvalues[used[i]]);
      weights(static_cast<Eigen::Index>(i), j) = std::exp(-d * d / (2 * sigma * sigma));
      total += weights(static_cast<Eigen::Index>(i), j);
    }
    weights.col(j) /= total;
  }
  // The squared eigenfunctions by blocks of rows: a #V x k copy of them all would be fresh pages to clear.
  // Blocks are a multiple of the product kernel's rows, so every row is summed as in one product.
  constexpr Eigen::Index kRows = 24 * 128;
  const Eigen::Index n = vectors.rows(), used_count = static_cast<Eigen::Index>(used.size());
  Eigen::MatrixXd out(n, count);
  Eigen::MatrixXd squares(std::min(n, kRows), used_count);
  for (Eigen::Index first = 0; first < n; first += kRows) {
    const Eigen::Index rows = std::min(kRows, n - first);
    for (Eigen::Index i = 0; i < used_count; ++i)
      squares.col(i).head(rows) = vectors.col(used[static_cast<size_t>(i)]).segment(first, rows).array().square();
    out.middleRows(first, rows).noalias() = squares.topRows(rows) * weights;
  }
  return out;
}

Eigen::VectorXd unit_area_mass(const Surface& surface) {
  Eigen::VectorXd mass = Eigen::VectorXd::Zero(surface.n_vertices());
  for (int f = 0; f < surface.n_faces(); ++f)
    for (int v : surface.faces[f]) mass[v] += surface.face_areas[f] / 3.0;
  if (surface.area > 0) mass /= surface.area;
  return mass;
}

Eigen::MatrixXd multiplication_operator(const Eigen::Ref<const Eigen::MatrixXd>& phi, const Eigen::VectorXd& mass,
                                        const Eigen::VectorXd& f) {
  return reduced_operators::multiplication(phi, mass, f).front();
}

Eigen::MatrixXd orientation_operator(const Surface& surface, const Eigen::MatrixXd& phi, const Eigen::VectorXd& f) {
  return reduced_operators::orientation(surface, phi, f).front();
}

namespace {

// Descriptors normalised to unit norm under the mass, so that no energy band outweighs the others.
Eigen::MatrixXd normalised(Eigen::MatrixXd d, const Eigen::VectorXd& mass) {
  for (Eigen::Index j = 0; j < d.cols(); ++j) {
    const double norm = std::sqrt(d.col(j).cwiseProduct(mass).dot(d.col(j)));
    if (norm > 0) d.col(j) /= norm;
  }
  return d;
}

}  // namespace

Prepared prepare(const Shape& shape, const Options& o) {
  if (o.k < 2) throw std::invalid_argument("functional map: k must be at least 2");
  if (o.descriptors < 1 || o.operator_descriptors < 0 || o.operator_descriptors > o.descriptors)
    throw std::invalid_argument("functional map: need 1 <= descriptors and 0 <= operator_descriptors <= descriptors");
  if (!shape.surface) throw std::invalid_argument("functional map: a shape without a surface");
  if (shape.vectors.cols() < o.k + 1 || shape.eigenvalues.size() != shape.vectors.cols())
    throw std::invalid_argument("functional map: the basis needs more than k = " + std::to_string(o.k) + " eigenpairs");
  if (shape.vectors.rows() != shape.surface->n_vertices())
    throw std::invalid_argument("functional map: the basis and the surface differ in vertex count");
  Prepared p;
  p.eigenvalues = shape.eigenvalues.head(o.k);
  // The first k functions (a view: they are contiguous).
  const Eigen::Ref<const Eigen::MatrixXd> phi = shape.vectors.leftCols(o.k);
  p.mass = unit_area_mass(*shape.surface);
  p.descriptors = normalised(wave_kernel_signature(shape.eigenvalues, shape.vectors, o.descriptors), p.mass);
  p.coefficients = phi.transpose() * p.mass.asDiagonal() * p.descriptors;
  const int n = o.operator_descriptors;
  Eigen::MatrixXd chosen(p.descriptors.rows(), n);
  for (int i = 0; i < n; ++i)
    chosen.col(i) =
        p.descriptors.col(n == 1 ? o.descriptors / 2 : static_cast<Eigen::Index>(i) * (o.descriptors - 1) / (n - 1));
  tbb::parallel_invoke([&] { p.multiplication = reduced_operators::multiplication(phi, p.mass, chosen); },
                       [&] {
                         if (o.orientation > 0)
                           p.orientation = reduced_operators::orientation(*shape.surface, phi, chosen);
                       });
  return p;
}

Result solve(const Shape& source, const Shape& target, const Options& o) {
  return solve(prepare(source, o), prepare(target, o), o);
}

Result solve(const Prepared& s, const Prepared& t, const Options& o) {
  if (s.eigenvalues.size() != o.k || t.eigenvalues.size() != o.k ||
      s.multiplication.size() != static_cast<size_t>(o.operator_descriptors) ||
      t.multiplication.size() != s.multiplication.size() ||
      (o.orientation > 0 &&
       (s.orientation.size() != s.multiplication.size() || t.orientation.size() != s.multiplication.size())))
    throw std::invalid_argument("functional map: the shapes were prepared with other options");
  const Eigen::Index k = o.k, kk = k * k;
  Eigen::MatrixXd normal = Eigen::MatrixXd::Zero(kk, kk);
  Eigen::VectorXd rhs = Eigen::VectorXd::Zero(kk);

  // ||C B - A||^2: C (B B^T) = A B^T (B B^T enters with the operators' right parts below).
  const Eigen::MatrixXd& a = s.coefficients;
  const Eigen::MatrixXd& b = t.coefficients;
  const Eigen::MatrixXd ab = a * b.transpose();
  rhs += Eigen::Map<const Eigen::VectorXd>(ab.data(), kk);

  // ||Lambda_S C - C Lambda_T||^2 is diagonal in vec(C).
  const double scale = std::max(s.eigenvalues[k - 1], t.eigenvalues[k - 1]);
  for (Eigen::Index j = 0; j < k; ++j)
    for (Eigen::Index i = 0; i < k; ++i) {
      const double d = (s.eigenvalues[i] - t.eigenvalues[j]) / (scale > 0 ? scale : 1.0);
      normal(i + j * k, i + j * k) += o.laplacian * d * d;
    }

  // The operators' commutativity terms, and the descriptors' fit as C (B B^T) = A B^T.
  std::vector<commuting_normal::Term> terms;
  for (size_t i = 0; i < s.multiplication.size(); ++i) {
    terms.push_back({o.commutativity, s.multiplication[i], t.multiplication[i], 1});
    if (o.orientation > 0) terms.push_back({o.orientation, s.orientation[i], t.orientation[i], o.sign});
  }
  commuting_normal::add(normal, Eigen::MatrixXd::Zero(k, k), b * b.transpose(), terms);
  const std::vector<Eigen::MatrixXd> none;
  const std::vector<Eigen::MatrixXd>& orient_s = o.orientation > 0 ? s.orientation : none;
  const std::vector<Eigen::MatrixXd>& orient_t = o.orientation > 0 ? t.orientation : none;
  // A ridge far below every term keeps the system definite when descriptors are too few or alike.
  normal.diagonal().array() += 1e-9 * normal.diagonal().mean() + 1e-12;
  // Positive definite (the ridge): a blocked Cholesky factor of the lower triangle (all that was filled),
  // in place: a copy would be another 20 MB at k = 40, fresh pages the kernel must clear.
  const Eigen::VectorXd x = Eigen::LLT<Eigen::Ref<Eigen::MatrixXd>, Eigen::Lower>(normal).solve(rhs);
  Result r;
  r.map = Eigen::Map<const Eigen::MatrixXd>(x.data(), k, k);
  r.descriptor_residual = (r.map * b - a).norm() / std::max(a.norm(), 1e-300);
  double num = 0, den = 0;
  for (size_t i = 0; i < orient_s.size(); ++i) {
    num += (orient_s[i] * r.map - o.sign * r.map * orient_t[i]).norm();
    den += orient_s[i].norm();
  }
  r.orientation_residual = den > 0 ? num / den : 0;
  return r;
}

std::vector<int> pointwise(const Eigen::MatrixXd& c, const Eigen::MatrixXd& phi_s, const Eigen::MatrixXd& phi_t,
                           const std::vector<int>& samples, const std::vector<int>& candidates, bool orthogonal) {
  const Eigen::Index k = c.rows();
  if (c.cols() != k || phi_s.cols() < k || phi_t.cols() < k)
    throw std::invalid_argument("functional map: pointwise needs a square map and bases of at least its size");
  if (candidates.empty()) throw std::invalid_argument("functional map: no candidate target vertices");
  const Eigen::MatrixXd map = orthogonal ? procrustes::nearest_orthogonal(c) : c;
  Eigen::MatrixXd moved(static_cast<Eigen::Index>(samples.size()), k),
      sites(static_cast<Eigen::Index>(candidates.size()), k);
  for (size_t i = 0; i < samples.size(); ++i) moved.row(static_cast<Eigen::Index>(i)) = phi_s.row(samples[i]).head(k);
  for (size_t i = 0; i < candidates.size(); ++i)
    sites.row(static_cast<Eigen::Index>(i)) = phi_t.row(candidates[i]).head(k);
  // A few queries among many sites (a symmetry read at some vertices of a whole mesh): one product
  // of the two sets beats building a k-d tree in k dimensions.
  const bool few = samples.size() * 8 <= candidates.size();
  const std::vector<int> nearest =
      few ? zoomout::nearest_rows(moved * map, sites) : kd_tree::Index(sites).nearest(moved * map);
  std::vector<int> out;
  out.reserve(samples.size());
  for (int n : nearest) out.push_back(candidates[static_cast<size_t>(n)]);
  return out;
}

}  // namespace isoring::functional_map
