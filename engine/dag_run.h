// Running a graph's nodes on a oneTBB flow graph: each node once all of its producers have finished,
// independent branches at once. The executor (with critical-path priorities) and the sweep (with
// point-order ones) both schedule through this.
#pragma once

#include <cstddef>
#include <functional>
#include <vector>

namespace isoring::engine {

// For each node of a DAG (given by each node's producers, repeats allowed), the number of nodes on the
// longest chain from it down to a sink: 1 for a sink. Used as the node's flow-graph priority, so that
// when the cores are short the start of a long chain (geodesics -> affinity -> refine -> zoomout) runs
// before a long but short-chained node (the Laplacian) rather than after it: the whole run then ends
// sooner (the critical-path rule of list scheduling). Nodes on a cycle, which a valid graph has none of,
// get their weight.
// `weights` (one per node, or empty for all 1) counts a node as that many steps of a chain: a long node
// that runs on one thread (the Laplacian's eigen-solve) then starts while the other cores still have a
// longer chain's short steps to share, rather than last, alone on one core.
std::vector<unsigned> chain_priorities(const std::vector<std::vector<int>>& producers,
                                       const std::vector<unsigned>& weights = {});

// Calls task(i) for every node, each after all of its producers' tasks returned. Throws
// std::invalid_argument, before running anything, for a producer that is not another node or a cycle. Among ready
// nodes, a higher `priorities[i]` goes first; empty: no priorities (oneTBB's own order, which finishes a branch it has
// started before it starts another, but picks among ready branches last first). An exception thrown by a task cancels
// the nodes not yet started and is rethrown here once the running ones have finished.
void run_dag(const std::vector<std::vector<int>>& producers, const std::function<void(size_t)>& task,
             const std::vector<unsigned>& priorities = {});

// Calls `body` in a oneTBB arena of `threads` workers, so that everything it runs in parallel stays
// within them (a run's or a sweep's --threads); 0: in the default arena, on every core.
void with_threads(int threads, const std::function<void()>& body);

}  // namespace isoring::engine
