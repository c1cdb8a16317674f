#include "algorithms/geometry/kd_tree.h"

#include <nanoflann.hpp>
#include <oneapi/tbb/parallel_for.h>
#include <oneapi/tbb/task_group.h>

#include <cstdint>
#include <limits>
#include <stdexcept>

namespace isoring::kd_tree {

namespace {

// The sites row-major and contiguous, as nanoflann reads them one coordinate at a time.
struct Cloud {
  std::vector<double> coords;
  size_t dims = 0;
  size_t kdtree_get_point_count() const { return dims == 0 ? 0 : coords.size() / dims; }
  double kdtree_get_pt(size_t i, size_t d) const { return coords[i * dims + d]; }
  template <class Box>
  bool kdtree_get_bbox(Box&) const {
    return false;
  }
};

// One nearest site, its search bounded from the start by a known site's distance (nanoflann's result
// set interface). Ties go to the lower index, as the brute-force search.
class Bounded {
 public:
  Bounded(double bound, std::uint32_t index) : best_(bound), index_(index) {}
  size_t size() const { return 1; }
  bool full() const { return true; }
  bool addPoint(double dist, std::uint32_t index) {
    if (dist < best_ || (dist == best_ && index < index_)) {
      best_ = dist;
      index_ = index;
    }
    return true;
  }
  // Slightly above the best, so that a site at exactly the same distance is still visited for the tie.
  double worstDist() const { return best_ * (1 + 1e-12) + 1e-300; }
  std::uint32_t index() const { return index_; }

 private:
  double best_;
  std::uint32_t index_;
};

using Tree = nanoflann::KDTreeSingleIndexAdaptor<nanoflann::L2_Simple_Adaptor<double, Cloud>, Cloud, -1, std::uint32_t>;

}  // namespace

struct Index::Tree {
  Cloud cloud;
  std::unique_ptr<kd_tree::Tree> tree;
};

Index::Index(const Eigen::Ref<const Eigen::MatrixXd>& sites) : tree_(std::make_unique<Tree>()) {
  if (sites.rows() == 0) throw std::invalid_argument("kd_tree: no sites");
  tree_->cloud.dims = static_cast<size_t>(sites.cols());
  tree_->cloud.coords.resize(static_cast<size_t>(sites.size()));
  Eigen::Map<Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>>(
      tree_->cloud.coords.data(), sites.rows(), sites.cols()) = sites;
  // Leaves of 8: on michael's dense read-out (52k sites, 40 dimensions) 3-6% faster than 16, and 64 or
  // more much slower (docs/performance.md); the answers do not depend on it.
  tree_->tree = std::make_unique<kd_tree::Tree>(static_cast<int>(sites.cols()), tree_->cloud,
                                                nanoflann::KDTreeSingleIndexAdaptorParams(8));
}

Index::~Index() = default;

std::vector<int> Index::nearest(const Eigen::MatrixXd& points) const {
  return nearest(points, std::vector<int>(static_cast<size_t>(points.rows()), -1));
}

std::vector<int> Index::nearest(const Eigen::MatrixXd& points, const std::vector<int>& guesses) const {
  if (guesses.size() != static_cast<size_t>(points.rows()))
    throw std::invalid_argument("kd_tree: one guess per point is needed");
  const size_t n_sites = tree_->cloud.kdtree_get_point_count();
  for (int g : guesses)
    if (g < -1 || g >= static_cast<int>(n_sites)) throw std::invalid_argument("kd_tree: a guess is not a site");
  if (static_cast<size_t>(points.cols()) != tree_->cloud.dims)
    throw std::invalid_argument("kd_tree: points and sites differ in dimension");
  const Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> rows = points;
  std::vector<int> out(static_cast<size_t>(points.rows()), -1);
  // Its own task group, so that a cancellation elsewhere (a stop in a sibling task) cannot skip rows.
  tbb::task_group_context own(tbb::task_group_context::isolated);
  tbb::parallel_for(
      tbb::blocked_range<Eigen::Index>(0, points.rows(), 64),
      [&](const tbb::blocked_range<Eigen::Index>& range) {
        for (Eigen::Index i = range.begin(); i < range.end(); ++i) {
          const double* q = rows.row(i).data();
          const int g = guesses[static_cast<size_t>(i)];
          double bound = std::numeric_limits<double>::infinity();
          if (g >= 0) {
            bound = 0;
            const double* site = tree_->cloud.coords.data() + static_cast<size_t>(g) * tree_->cloud.dims;
            for (size_t d = 0; d < tree_->cloud.dims; ++d) bound += (q[d] - site[d]) * (q[d] - site[d]);
          }
          Bounded result(bound, g >= 0 ? static_cast<std::uint32_t>(g) : 0);
          tree_->tree->findNeighbors(result, q, nanoflann::SearchParams(32, 0.0f, false));
          out[static_cast<size_t>(i)] = static_cast<int>(result.index());
        }
      },
      own);
  return out;
}

}  // namespace isoring::kd_tree
