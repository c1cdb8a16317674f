// How a sweep's points are split among the processes of an MPI sweep without losing the sharing one
// process gets. Points that need the same expensive node (a node of a type that persists: a mesh's
// geodesics, descriptor or Laplace-Beltrami basis), directly or through other points, form one group; each group is
// cut into batches of consecutive points (points next to each other share the most: the last axis
// varies fastest). The dispatcher hands batches out on request, so a rank that drew cheap points asks
// again sooner, and keeps a rank on its group while the group has batches left, so the rank's kept
// outputs (KeptOutputs) serve its next batch.
#pragma once

#include "engine/sweep.h"

#include <deque>
#include <mutex>
#include <optional>
#include <vector>

namespace isoring::engine {

struct SweepBatch {
  int group = 0;
  std::vector<int> points;  // indices into plan.points, ascending
};

// The batches of `todo` (indices into plan.points, ascending), in point order, for `ranks` processes:
// about four batches a rank in all, so the last ones to finish are short, and never a batch across
// two groups.
std::vector<SweepBatch> plan_batches(const SweepPlan& plan, const std::vector<int>& todo, const SweepOptions& options,
                                     int ranks);

// Hands out batches to ranks; safe from several threads.
class BatchDispatcher {
 public:
  BatchDispatcher(std::vector<SweepBatch> batches, int ranks);
  // The next batch for `rank`: more of the group it worked on last; else a group no rank has started;
  // else a batch of the group with the most left. Nothing when every batch is handed out.
  std::optional<SweepBatch> next(int rank);
  // A batch back in front of its group's queue (the unfinished points of a rank that died).
  void give_back(SweepBatch batch);
  int left() const;  // batches not handed out

 private:
  mutable std::mutex mutex_;
  std::vector<std::deque<SweepBatch>> queues_;  // per group, in point order
  std::vector<int> working_;                    // per group, the ranks handed one of its batches
  std::vector<int> last_group_;                 // per rank, -1 before its first batch
};

}  // namespace isoring::engine
