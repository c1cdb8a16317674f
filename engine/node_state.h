// Where one node of a run or of a sweep stands; the executor's NodeRecord and the sweep's merged nodes
// share it, and nodes.json and the reports show it by name.
#pragma once

namespace isoring::engine {

enum class NodeState {
  pending,    // not run yet
  ok,         // ran (or was read from a cache) and made every output
  failed,     // ran and failed
  skipped,    // not run: a producer failed (sweeps; a single run stops instead)
  cancelled,  // not run or cut short: the run was stopped, or another node failed first
};

constexpr const char* to_string(NodeState s) {
  switch (s) {
    case NodeState::pending:
      return "pending";
    case NodeState::ok:
      return "ok";
    case NodeState::failed:
      return "failed";
    case NodeState::skipped:
      return "skipped";
    case NodeState::cancelled:
      return "cancelled";
  }
  return "unknown";
}

}  // namespace isoring::engine
