// A sweep: the cartesian product of values for vars and node params (lists, linspace, logspace) and,
// optionally, of the pairs in a list file, from a graph file's `sweep:` block and the command line.
// Every point's graph is loaded and validated before anything runs.
//
//   sweep:
//     radius: {linspace: [0.04, 0.08, 9]}     # a var
//     affinity.sd1: [0.05, 0.1, 0.2]          # a node param, as NODE.PARAM (or nodes.NODE.PARAM)
//     spectral.method: [power, lanczos]
//     desc_src.rings,desc_tgt.rings: [1, 5, 9] # several keys set to the same value
//     pairs: ../shared/data/tosca5k/pairs.txt # or {file: F, dir: D, source: "{dir}/{a}.off", ...}
//
// On the command line, NAME=[a, b] or NAME={linspace: [a, b, n]} (YAML flow) adds or replaces an axis,
// pairs=FILE sweeps over a pairs file, and NAME=VALUE pins a value for every point (and drops an axis
// of that name from the file).
#pragma once

#include "engine/graph.h"

#include <string>
#include <vector>

namespace isoring::engine {

struct SweepAxis {
  std::string name;  // the override key, or "pairs"
  SourceLocation where;
  std::vector<std::string> labels;                 // one per value: what results.csv shows
  std::vector<std::vector<std::string>> settings;  // one per value: the overrides it makes
};

struct SweepPoint {
  int index = 0;
  std::string id;                                           // stable across runs: what --resume matches on
  std::vector<std::string> overrides;                       // base overrides, then the axes' settings
  std::vector<std::pair<std::string, std::string>> values;  // (axis name, label)
  Graph graph;
};

struct SweepPlan {
  std::string file;
  std::string text;  // the graph file's text, kept in the sweep folder
  std::vector<SweepAxis> axes;
  std::vector<std::string> base_overrides;
  std::vector<SweepPoint> points;
};

// Loads the graph file, its sweep block and the command-line arguments into validated points.
// Throws GraphError naming the file and place of a bad axis or of the first point that fails to load.
// More points than `max_points` are refused (each point's graph is held in memory).
constexpr size_t kMaxSweepPoints = 100000;
SweepPlan plan_sweep(const std::string& file, const std::vector<std::string>& arguments,
                     const Registry& registry = Registry::global(), size_t max_points = kMaxSweepPoints);
SweepPlan plan_sweep_text(const std::string& text, const std::string& file, const std::vector<std::string>& arguments,
                          const Registry& registry = Registry::global(), size_t max_points = kMaxSweepPoints);

// The values of a range or list node, formatted as override text: [a, b], {linspace: [a, b, n]},
// {logspace: [a, b, n]} (10^a .. 10^b). Exposed for tests.
std::vector<std::string> expand_values(const std::string& yaml_text, const std::string& axis);

}  // namespace isoring::engine
