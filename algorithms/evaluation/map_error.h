// A map's geodesic error against ground truth (thesis 5.4; the field's protocol of ../shared/BENCHMARK.md):
// each match's error is the geodesic distance on the target from its image to its true image, over
// sqrt(target area). A map is scored against the direct and the left-right flipped ground truth, and the
// better of the two is its error, as a map of a symmetric shape is as good one way as the other.
// Ground truth names the files' vertices: a decimated source vertex takes its file vertex's, and a true
// image that decimation removed goes to the nearest kept vertex.
#pragma once

#include "algorithms/evaluation/ground_truth.h"
#include "algorithms/geodesic/distance_oracle.h"
#include "algorithms/geodesic/pair_distances.h"
#include "algorithms/geometry/vertex_pair.h"

#include <cmath>
#include <functional>
#include <string>
#include <vector>

namespace isoring::map_error {

// The landmark fields the bounds come from (pair_distances.h): beyond this many a pair's bounds do not get
// much tighter.
inline constexpr int kLandmarks = 24;

struct Options {
  bool listed_only = false;  // only the source vertices a .vts file names, not those filled (the dense protocol)
  // Errors up to this many sqrt(target area) are measured; larger ones come from landmark bounds
  // (pair_distances.h), so a dense map's far errors cost no propagation each. 0: every error measured.
  double exact_within = 0;
  // With flipped truth: when the landmark bounds show which truth the map is nearer, the other side's
  // errors are the middle of their bounds, not measured. The nearer side is measured as without it, so
  // the best error, its side and the hit rates are the same; only the farther side's mean is an estimate.
  // Its errors are the costly ones: each is a propagation across much of the shape.
  bool bound_worse_side = false;
};

// Where the errors are measured.
struct Target {
  const Surface* surface = nullptr;                  // the mesh of the distances: its positions spread the landmarks
  double area = 0;                                   // the target's: errors are reported over its square root
  const geodesic::DistanceOracle* oracle = nullptr;  // for the landmark bounds
  std::function<double(int, int)> distance;          // between two of its vertices, in mesh units
  std::vector<int> vertex_of_file;                   // per vertex of its file, its vertex (vertex_of_file())
  // The target's kLandmarks landmark fields when they are shared (made once for every evaluation on the
  // target); empty: each evaluation makes its own.
  std::function<const pair_distances::Landmarks&()> landmarks;
};

// Per vertex of a mesh's file, the mesh vertex it is: `original_index` (per mesh vertex, its file vertex)
// inverted, and a file vertex decimation removed going to the nearest kept one along `original`'s edges.
// `original_index` empty: the mesh is its file, the identity on n vertices.
std::vector<int> vertex_of_file(int n, const std::vector<int>& original_index, const Surface* original);

struct Errors {
  std::vector<double> errors;  // per match, mesh units; NaN where the source vertex has no ground truth
  double mean = NAN;
  int estimated = 0;  // errors taken from the landmark bounds (beyond exact_within, or of the worse side)
};

struct Result {
  double scale = 1;  // sqrt(target area)
  Errors direct;
  Errors flipped;  // empty without flipped ground truth
  bool best_is_flipped = false;
  std::vector<double> best;  // the better truth's errors over scale; NaN where none
  int with_truth = 0;        // matches whose source vertex has ground truth on the target's surface
  int unreachable = 0;       // of those, matches with no path to their true image: misses, out of the means
  bool bounded = false;      // landmark bounds were made (exact_within, or the worse side bounded)
  // The share of the matches with ground truth whose error (best, over scale) is at most `threshold` (the
  // unreachable ones count as beyond it).
  double share_within(double threshold) const;
};

// The thresholds of the cumulative error curve: 0, 0.01, ..., 0.25.
std::vector<double> curve_thresholds();

// `matches`: source vertex -> target vertex. `source_file_index`: per source vertex, its vertex in the file
// the ground truth names (empty: the same). `flipped` may be empty (no flipped truth); `direct` must not.
// `poll` (may be empty) is called between blocks of measurements; it throws to stop.
Result evaluate(const std::vector<VertexPair>& matches, const std::vector<int>& source_file_index,
                const ground_truth::Map& direct, const ground_truth::Map& flipped, const Target& target,
                const Options& options, const std::function<void()>& poll = {});

// The metrics an evaluation is reported by, under these names: first the columns benchmark tables show,
// in their order (../shared/BENCHMARK.md), then the others.
struct Metric {
  std::string name;
  std::string doc;
};
const std::vector<Metric>& benchmark_columns();
const std::vector<Metric>& other_metrics();

}  // namespace isoring::map_error
