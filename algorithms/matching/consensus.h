// Consensus matching: the largest group of candidate assignments that agree geodesically, grown from
// several seeds (the strongest entries of the eigenvector) and kept when it is the largest. Unlike a
// one-to-one assignment of every feature, it leaves out features with no counterpart, which is most of
// them when the two shapes are tessellated differently.
#pragma once

#include "algorithms/matching/affinity.h"

#include <Eigen/Core>

#include <vector>

namespace isoring::consensus {

struct Options {
  double tolerance = 0.1;  // mean relative distortion against the group that still counts as agreement
  double floor = 0.0;      // mesh units, added to the distances in the relative distortion
  int seeds = 20;          // how many of the strongest candidates are tried as seeds
};

struct Result {
  std::vector<int> chosen;  // candidate indices, one-to-one: the largest group
  int seed = -1;
  int hypotheses = 0;
  // The distinct groups, largest first (ties: stronger seed); groups.front() == chosen.
  std::vector<std::vector<int>> groups;
};

// `scores` has one entry per candidate (the eigenvector); distances are among the features of each side.
Result grow(const std::vector<affinity::Candidate>& candidates, const Eigen::VectorXd& scores,
            const Eigen::MatrixXd& source_distances, const Eigen::MatrixXd& target_distances, const Options& options);

}  // namespace isoring::consensus
