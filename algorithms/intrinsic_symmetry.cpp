#include "algorithms/intrinsic_symmetry.h"

#include "algorithms/orientation.h"

namespace isoring::intrinsic_symmetry {

Result find(const Surface& surface, const functional_map::Prepared& shape, const Eigen::MatrixXd& vectors,
            const std::vector<int>& samples, const functional_map::Options& options) {
  functional_map::Options o = options;
  o.sign = -1;
  const Eigen::MatrixXd c = functional_map::solve(shape, shape, o).map;
  std::vector<int> every(static_cast<size_t>(surface.n_vertices()));
  for (int v = 0; v < surface.n_vertices(); ++v) every[v] = v;
  Result r;
  r.partner = functional_map::pointwise(c, vectors, vectors, every, every);
  std::vector<int> images;
  for (int v : samples) images.push_back(r.partner[static_cast<size_t>(v)]);
  r.vote = orientation::mean_vote(surface, surface, samples, images);
  return r;
}

}  // namespace isoring::intrinsic_symmetry
