// Exact nearest neighbours among the rows of a matrix, through a k-d tree (nanoflann). The spectral
// embeddings ZoomOut searches have 30-100 dimensions but are surfaces (intrinsic dimension 2), where a
// tree still prunes most of the points; a dense map of 28k x 28k vertices then costs a fraction of the
// all-pairs products.
#pragma once

#include <Eigen/Core>

#include <memory>
#include <vector>

namespace isoring::kd_tree {

class Index {
 public:
  // sites: one point per row (a view such as leftCols needs no copy of its own). The rows are copied; the
  // index owns them.
  explicit Index(const Eigen::Ref<const Eigen::MatrixXd>& sites);
  ~Index();
  Index(const Index&) = delete;
  Index& operator=(const Index&) = delete;

  // For each row of `points` (as many columns as the sites), the index of its nearest site (Euclidean).
  // Parallel over the points; each answer depends on its point alone, so on no thread count.
  std::vector<int> nearest(const Eigen::MatrixXd& points) const;

  // The same, given a guess per point (a site index, or -1 for none): the search starts bounded by the
  // guess's distance, so a good guess (a neighbouring point's answer) prunes most of the tree. The
  // answers are exact whatever the guesses: the nearest site is never farther than the guess.
  std::vector<int> nearest(const Eigen::MatrixXd& points, const std::vector<int>& guesses) const;

 private:
  struct Tree;
  std::unique_ptr<Tree> tree_;
};

}  // namespace isoring::kd_tree
