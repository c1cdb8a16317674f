// The maps a ZoomOut refinement (zoomout.h) starts from, planned from the maps it is given: each given
// map as it is and/or its matches whose local orientation agrees with the map's majority
// (orientation.h), regions of the first map (map_regions.h), a descriptor functional map's point map,
// each given map's mirror twin through the source's left-right symmetry, and a second round from the
// twins of the best runs that ended on the side not asked for.
// A map that is direct on one part of the shape and flipped on another holds consistent parts and
// regions; a mirrored map's twin is direct. So a start exists on the asked-for side even when no given
// map is on it.
#pragma once

#include "algorithms/geometry/surface.h"
#include "algorithms/matching/orientation.h"
#include "algorithms/matching/zoomout.h"

#include <Eigen/Core>

#include <vector>

namespace isoring::zoomout_starts {

// Which part of which given map a start is, or a start of its own.
enum class Part { whole, agreeing, region, descriptors, flipped, twice_flipped, repaired };

// What the part adds to "the run from hypothesis H" in a log line ("" for a given map as it is).
const char* part_note(Part part);

// Which starts the orientation votes make of each given map: the map as it is (any), its agreeing part
// (agreeing), or both.
enum class Orientation { any, agreeing, both };

// Which side the winning map must be on: keeping the faces' orientation (direct), reversing it
// (mirrored: the left-right flip), or either.
enum class Direction { direct, mirrored, either };

struct Start {
  std::vector<VertexPair> pairs;
  int origin = 0;  // the given map it came from (-1: none, the descriptors' map)
  Part part = Part::whole;
  int runs = 0;  // first basis sizes tried from it (0: zoomout::Options::starts)
};

struct Options {
  Orientation orientation = Orientation::both;
  // false when a mesh's faces disagree on orientation: its vertex normals flip from patch to patch, so
  // the votes would be noise and every map starts as it is.
  bool faces_consistent = true;
  int regions = 6;                // regions of the first map to start from (0: none)
  double region_fraction = 0.35;  // share of the first map's matches in each region
};

// How many of a given map's matches agree with its majority.
struct Agreement {
  size_t agreeing = 0;
  size_t total = 0;
  bool used = true;  // false: its agreeing part differs from the map and is too small to start from
};

struct Result {
  std::vector<Start> starts;
  bool voted = false;  // the orientation votes were taken: one Agreement per given map
  std::vector<Agreement> agreement;
  int regions = 0;  // region starts made (the others repeat the first map or are too small)
};

// The starts from the given maps (the first preferred, each of at least refinement.k_start pairs),
// their orientation on `source` and `target` and the first map's regions in the source's basis
// (`vectors`, `eigenvalues`, one row per vertex). `refinement` is zoomout::refine's options: a part must
// be large enough for every first basis size it is tried from, with room.
Result plan(const std::vector<std::vector<VertexPair>>& hypotheses, const Surface& source, const Surface& target,
            const Eigen::MatrixXd& vectors, const Eigen::VectorXd& eigenvalues, const zoomout::Options& refinement,
            const Options& options);

// The start from a functional map `c` between the bases `phi_s` and `phi_t`: its point map of the
// samples onto the candidates.
Start descriptor_start(const Eigen::MatrixXd& c, const Eigen::MatrixXd& phi_s, const Eigen::MatrixXd& phi_t,
                       const std::vector<int>& samples, const std::vector<int>& candidates);

// The source vertices of the given maps as they are, at which their mirror twins need the symmetry.
std::vector<int> whole_sources(const std::vector<Start>& starts);

// Appends to `starts` a twin of each given map as it is, its sources replaced by their mirror images
// (`mirror[v]`: the source's left-right symmetry), which reverses the twin's orientation.
void add_mirror_twins(std::vector<Start>& starts, const std::vector<int>& mirror);

// The pairs and the number of runs of each start, as zoomout::refine takes them.
struct Runs {
  std::vector<std::vector<VertexPair>> hypotheses;
  std::vector<int> counts;
};
Runs runs_of(const std::vector<Start>& starts, const zoomout::Options& refinement);

// The second round's starts: the best-fitting two first-round runs whose final map of the `samples`
// votes (`votes`, of the samples) beyond `margin` on the side opposite `direction` (not either) are refined maps of the
// mirror image; each gives two twins, composed with the source's symmetry (`mirror`) and with the target's
// (`target_mirror`): where one shape's symmetry is poorly found, the other's may not be.
std::vector<std::vector<VertexPair>> second_round(const zoomout::Result& first_round, const std::vector<int>& samples,
                                                  const orientation::Voter& votes, Direction direction, double margin,
                                                  const std::vector<int>& mirror,
                                                  const std::vector<int>& target_mirror);

// The second round's refinement: `first_round`'s from a larger first basis. The first few
// eigenfunctions are even under the symmetry, so a fit in them is the same for a map and its mirror
// image, and ZoomOut from there forgets which side it started on.
zoomout::Options second_round_options(const zoomout::Options& first_round);

}  // namespace isoring::zoomout_starts
