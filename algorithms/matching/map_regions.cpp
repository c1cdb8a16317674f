#include "algorithms/matching/map_regions.h"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <stdexcept>

namespace isoring::map_regions {

Eigen::MatrixXd embedding(const Eigen::MatrixXd& vectors, const Eigen::VectorXd& eigenvalues,
                          const std::vector<int>& vertices, int dimensions) {
  if (eigenvalues.size() != vectors.cols())
    throw std::invalid_argument("map_regions: one eigenvalue per eigenfunction is needed");
  if (dimensions < 1) throw std::invalid_argument("map_regions: at least one dimension");
  for (int v : vertices)
    if (v < 0 || v >= vectors.rows()) throw std::invalid_argument("map_regions: vertex out of range");
  // A component's constant has eigenvalue 0 up to the solver's tolerance. The eigenvalues are those of
  // the shape scaled to unit area (laplace::Basis), where the first non-constant one is of order 10
  // (a sphere's is 8 pi), so one absolute cut fits every mesh.
  constexpr double kZero = 1e-6;
  std::vector<Eigen::Index> used;
  for (Eigen::Index j = 0; j < eigenvalues.size() && static_cast<int>(used.size()) < dimensions; ++j)
    if (eigenvalues[j] > kZero) used.push_back(j);
  Eigen::MatrixXd out(static_cast<Eigen::Index>(vertices.size()), static_cast<Eigen::Index>(used.size()));
  for (size_t c = 0; c < used.size(); ++c) {
    const double scale = 1.0 / std::sqrt(eigenvalues[used[c]]);
    for (size_t r = 0; r < vertices.size(); ++r)
      out(static_cast<Eigen::Index>(r), static_cast<Eigen::Index>(c)) = vectors(vertices[r], used[c]) * scale;
  }
  return out;
}

std::vector<std::vector<int>> regions(const Eigen::MatrixXd& points, const Options& options) {
  if (options.count < 0) throw std::invalid_argument("map_regions: a negative count of regions");
  if (!(options.fraction > 0.0 && options.fraction <= 1.0))
    throw std::invalid_argument("map_regions: the fraction of matches in a region must be in (0, 1]");
  if (!points.allFinite()) throw std::invalid_argument("map_regions: the embedded points must be finite");
  const Eigen::Index n = points.rows();
  std::vector<std::vector<int>> out;
  // No columns (a basis of constants only) give no distances to tell regions apart by.
  if (n == 0 || points.cols() == 0 || options.count == 0) return out;
  const auto size = static_cast<size_t>(std::max(1.0, std::ceil(options.fraction * static_cast<double>(n))));
  auto distances_to = [&](const Eigen::RowVectorXd& p) -> Eigen::VectorXd {
    return (points.rowwise() - p).rowwise().norm();
  };
  Eigen::VectorXd nearest_seed = distances_to(points.colwise().mean());
  for (int r = 0; r < options.count; ++r) {
    Eigen::Index seed = 0;
    nearest_seed.maxCoeff(&seed);
    const Eigen::VectorXd d = distances_to(points.row(seed));
    nearest_seed = r == 0 ? d : nearest_seed.cwiseMin(d);
    std::vector<int> order(static_cast<size_t>(n));
    std::iota(order.begin(), order.end(), 0);
    // Ties by index, so that the regions do not depend on the sort's whims.
    std::stable_sort(order.begin(), order.end(), [&](int a, int b) { return d[a] < d[b]; });
    order.resize(size);
    std::sort(order.begin(), order.end());
    if (std::find(out.begin(), out.end(), order) == out.end()) out.push_back(std::move(order));
  }
  return out;
}

}  // namespace isoring::map_regions
