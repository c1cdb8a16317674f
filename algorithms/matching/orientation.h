// Orientation agreement of a point map between two consistently oriented surfaces. A near-isometry
// either keeps the orientation everywhere (the direct map) or reverses it everywhere (a left-right
// flip); intrinsic distances cannot tell the two apart, so a matching can mix them: the arms direct
// and the legs flipped. Orientation can: each match votes with the small triangles it spans with its
// nearest matches, which keep their turning sense about the surface normal under the first kind of map
// and swap it under the second.
#pragma once

#include "algorithms/geometry/surface.h"

#include <vector>

namespace isoring::orientation {

struct Options {
  int neighbours = 6;     // nearest other matches (by source position) whose triangles vote
  double min_sine = 0.2;  // triangles with a corner angle's sine below this, on either side, abstain
};

// Area-weighted vertex normals (unit; zero for vertices in no face), oriented by the face order.
std::vector<Vec3> vertex_normals(const Surface& surface);

// The votes of many maps of the same source vertices: the normals and each match's nearest matches
// are found once, where each call of votes() finds them again.
class Voter {
 public:
  // The surfaces must outlive the voter.
  Voter(const Surface& source, const Surface& target, std::vector<int> source_vertices, const Options& options = {});
  // As votes() and mean_vote() below, for source_vertices[i] -> target_vertices[i].
  std::vector<double> votes(const std::vector<int>& target_vertices) const;
  double mean_vote(const std::vector<int>& target_vertices) const;

 private:
  const Surface* source_;
  const Surface* target_;
  std::vector<int> source_vertices_;
  Options options_;
  std::vector<Vec3> source_normals_, target_normals_;
  std::vector<std::vector<size_t>> neighbours_;
};

// For match i (source[i] -> target[i]), the mean over the pairs (j, k) of its nearest matches of
// sign(n_s . (p_j - p_i) x (p_k - p_i)) * sign(n_t . (q_j - q_i) x (q_k - q_i)): +1 where the map keeps
// the orientation around i, -1 where it reverses it, 0 when no pair spans a proper triangle.
std::vector<double> votes(const Surface& source, const Surface& target, const std::vector<int>& source_vertices,
                          const std::vector<int>& target_vertices, const Options& options = {});

// The mean of votes(): +1 for a map direct everywhere, -1 for one mirrored everywhere, near 0 for one
// that mixes a direct and a mirrored part (0 for no matches).
double mean_vote(const Surface& source, const Surface& target, const std::vector<int>& source_vertices,
                 const std::vector<int>& target_vertices, const Options& options = {});

// The indices of the matches that do not vote against the majority (the sign of the votes' sum): the
// consistently oriented part of a mixed map. All of them when the votes sum to 0.
std::vector<int> agreeing(const std::vector<double>& votes);

}  // namespace isoring::orientation
