// How far a map of samples is from preserving geodesic distances: the mean |d_S - d_T| over the mean
// d_S, from a fixed set of anchor samples to every sample, with d read in each shape's sample graph
// (algorithms/geometry/sample_graph.h). It weighs what the diffusion distortion (map_distortion.h)
// smooths away: a limb placed on the wrong part changes its geodesics to the rest of the shape by
// the limb's length, where the diffusion distance at a coarse time changes little. Like it, it is blind
// to left and right (the orientation votes handle that). The two graphs' detours differ (they pass
// through different vertices), so even a near-isometric map reads some distortion: a floor every map
// onto the same target shares, which the ranking of runs does not see. On the test creatures it is
// 0.15 with the target's graph over a denser sample, 0.08 over one spread like the samples, where the
// two graphs detour more alike.
//
// The source's fields are made once; the target's, from each anchor's image, as the maps ask for them
// (the runs of a ZoomOut share most images), once each, from any thread.
#pragma once

#include "algorithms/geometry/sample_graph.h"

#include <memory>
#include <mutex>
#include <vector>

namespace isoring::geodesic_distortion {

class Distortion {
 public:
  // samples: the maps' domain on `source`; target_nodes: the target vertices its graph is over (best an
  // even sample at the samples' spacing); an image is read at its nearest node. `anchors` of the
  // samples, spread evenly through their order, are the fields' origins. Throws std::invalid_argument on
  // fewer than two samples, no target nodes or anchors < 1.
  Distortion(const Surface& source, const std::vector<int>& samples, const Surface& target,
             const std::vector<int>& target_nodes, int anchors);

  // One target vertex per sample. Pairs the source graph does not join are skipped; a pair the source
  // joins and the target does not counts its whole source distance. Throws std::invalid_argument on a
  // wrong size or a vertex out of range.
  double operator()(const std::vector<int>& sample_targets) const;

 private:
  const std::vector<double>& target_field(int slot) const;

  std::unique_ptr<SampleGraph> target_graph_;
  std::vector<int> anchors_;                        // sample slots
  std::vector<std::vector<double>> source_fields_;  // per anchor, to every sample
  double source_sum_ = 0;
  // Per target node, its field once made.
  std::unique_ptr<std::once_flag[]> made_;
  mutable std::vector<std::vector<double>> target_fields_;
};

}  // namespace isoring::geodesic_distortion
