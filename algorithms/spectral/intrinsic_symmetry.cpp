#include "algorithms/spectral/intrinsic_symmetry.h"

#include "algorithms/matching/orientation.h"

#include <algorithm>

namespace isoring::intrinsic_symmetry {

Result find(const Surface& surface, const functional_map::Prepared& shape, const Eigen::MatrixXd& vectors,
            const std::vector<int>& samples, const std::vector<int>& at, const functional_map::Options& options) {
  functional_map::Options o = options;
  o.sign = -1;
  const Eigen::MatrixXd c = functional_map::solve(shape, shape, o).map;
  std::vector<int> every(static_cast<size_t>(surface.n_vertices()));
  for (int v = 0; v < surface.n_vertices(); ++v) every[v] = v;
  std::vector<int> asked = at;
  asked.insert(asked.end(), samples.begin(), samples.end());
  std::sort(asked.begin(), asked.end());
  asked.erase(std::unique(asked.begin(), asked.end()), asked.end());
  const std::vector<int> images = functional_map::pointwise(c, vectors, vectors, asked, every);
  Result r;
  r.partner.assign(static_cast<size_t>(surface.n_vertices()), -1);
  for (size_t i = 0; i < asked.size(); ++i) r.partner[static_cast<size_t>(asked[i])] = images[i];
  std::vector<int> sample_images;
  for (int v : samples) sample_images.push_back(r.partner[static_cast<size_t>(v)]);
  r.vote = orientation::mean_vote(surface, surface, samples, sample_images);
  return r;
}

}  // namespace isoring::intrinsic_symmetry
