#include "algorithms/matching/zoomout_starts.h"

#include "algorithms/matching/map_regions.h"
#include "algorithms/matching/orientation.h"
#include "algorithms/spectral/functional_map.h"

#include <algorithm>

namespace isoring::zoomout_starts {

namespace {

// The second round's first basis size: from 4 functions its twins returned to the mirrored map on most
// pairs where it mattered; from 6 they stay direct (10 and more lock in the symmetry's errors). Chosen
// on 48 tosca5k pairs (docs/results.md).
constexpr int kSecondRoundFirstBasis = 6;

std::vector<Start> as_given(const std::vector<std::vector<VertexPair>>& hypotheses) {
  std::vector<Start> given;
  for (size_t h = 0; h < hypotheses.size(); ++h) given.push_back({hypotheses[h], static_cast<int>(h), Part::whole});
  return given;
}

// Each map as it is and/or its matches whose local orientation agrees with the map's majority.
void add_oriented_starts(Result& r, const std::vector<std::vector<VertexPair>>& hypotheses, const Surface& source,
                         const Surface& target, Orientation orientation, size_t enough) {
  r.voted = true;
  for (size_t h = 0; h < hypotheses.size(); ++h) {
    const auto& pairs = hypotheses[h];
    std::vector<int> sv, tv;
    for (const auto& q : pairs) {
      sv.push_back(q.source);
      tv.push_back(q.target);
    }
    std::vector<VertexPair> agree;
    for (int i : orientation::agreeing(orientation::votes(source, target, sv, tv))) agree.push_back(pairs[i]);
    const bool usable = agree.size() >= enough;
    const bool differs = agree.size() < pairs.size();
    r.agreement.push_back({agree.size(), pairs.size(), !differs || usable});
    // The map as it is: always with `both`, and with `agreeing` when its agreeing part is unusable.
    if (orientation == Orientation::both || !usable) r.starts.push_back({pairs, static_cast<int>(h), Part::whole});
    // Its agreeing part, unless it is the whole map (already there) or too small.
    if (usable && (differs || orientation == Orientation::agreeing))
      r.starts.push_back({std::move(agree), static_cast<int>(h), Part::agreeing});
  }
}

// Starts from regions of the first map: a map that is direct on one part of the shape and flipped on
// another holds consistent regions.
int add_region_starts(std::vector<Start>& starts, const std::vector<VertexPair>& first, const Eigen::MatrixXd& vectors,
                      const Eigen::VectorXd& eigenvalues, const Options& options, size_t enough) {
  if (options.regions == 0) return 0;
  std::vector<int> vertices;
  for (const auto& q : first) vertices.push_back(q.source);
  map_regions::Options ro;
  ro.count = options.regions;
  ro.fraction = options.region_fraction;
  const auto regions = map_regions::regions(map_regions::embedding(vectors, eigenvalues, vertices, ro.dimensions), ro);
  int added = 0;
  for (const auto& region : regions) {
    if (region.size() < enough || region.size() == first.size()) continue;
    // One run each, from k_start: a consistent region needs no other first basis size, and there are many.
    Start s{{}, 0, Part::region, 1};
    for (int i : region) s.pairs.push_back(first[i]);
    starts.push_back(std::move(s));
    ++added;
  }
  return added;
}

}  // namespace

const char* part_note(Part part) {
  switch (part) {
    case Part::whole:
      return "";
    case Part::agreeing:
      return " (its agreeing part)";
    case Part::region:
      return " (a region of it)";
    case Part::descriptors:
      return " (the descriptors' functional map)";
    case Part::flipped:
      return " (composed with the source's symmetry)";
    case Part::twice_flipped:
      return " (a mirrored run composed with the source's symmetry)";
    case Part::repaired:
      return " (its part voting against the direction sent to the mirror image)";
  }
  return "";
}

Result plan(const std::vector<std::vector<VertexPair>>& hypotheses, const Surface& source, const Surface& target,
            const Eigen::MatrixXd& vectors, const Eigen::VectorXd& eigenvalues, const zoomout::Options& refinement,
            const Options& options) {
  Result r;
  // Enough pairs for every run's first fit, with room.
  const size_t enough = static_cast<size_t>(zoomout::first_basis_size(refinement, refinement.starts - 1) + 4);
  if (options.orientation == Orientation::any || !options.faces_consistent)
    r.starts = as_given(hypotheses);
  else
    add_oriented_starts(r, hypotheses, source, target, options.orientation, enough);
  // A region is tried from k_start alone.
  r.regions = add_region_starts(r.starts, hypotheses.front(), vectors, eigenvalues, options,
                                static_cast<size_t>(zoomout::first_basis_size(refinement, 0) + 4));
  return r;
}

Start descriptor_start(const Eigen::MatrixXd& c, const Eigen::MatrixXd& phi_s, const Eigen::MatrixXd& phi_t,
                       const std::vector<int>& samples, const std::vector<int>& candidates) {
  const std::vector<int> images = functional_map::pointwise(c, phi_s, phi_t, samples, candidates);
  Start s{{}, -1, Part::descriptors};
  for (size_t i = 0; i < samples.size(); ++i) s.pairs.push_back({samples[i], images[i]});
  return s;
}

std::vector<int> whole_sources(const std::vector<Start>& starts) {
  std::vector<int> at;
  for (const Start& st : starts)
    if (st.part == Part::whole)
      for (const auto& q : st.pairs) at.push_back(q.source);
  return at;
}

void add_mirror_twins(std::vector<Start>& starts, const std::vector<int>& mirror) {
  const size_t before = starts.size();
  for (size_t i = 0; i < before; ++i) {
    if (starts[i].part != Part::whole) continue;
    Start twin{{}, starts[i].origin, Part::flipped};
    for (const auto& q : starts[i].pairs) twin.pairs.push_back({mirror[static_cast<size_t>(q.source)], q.target});
    starts.push_back(std::move(twin));
  }
}

Runs runs_of(const std::vector<Start>& starts, const zoomout::Options& refinement) {
  Runs out;
  for (const Start& s : starts) {
    out.hypotheses.push_back(s.pairs);
    out.counts.push_back(s.runs > 0 ? s.runs : refinement.starts);
  }
  return out;
}

std::vector<std::vector<VertexPair>> second_round(const zoomout::Result& first_round, const std::vector<int>& samples,
                                                  const orientation::Voter& votes, Direction direction, double margin,
                                                  const std::vector<int>& mirror,
                                                  const std::vector<int>& target_mirror) {
  const double want = direction == Direction::direct ? 1.0 : -1.0;
  const auto& r = first_round;
  std::vector<size_t> wrong_side;
  for (size_t i = 0; i < r.start_residuals.size(); ++i)
    if (want * votes.mean_vote(r.start_sample_targets[i]) < -margin) wrong_side.push_back(i);
  std::sort(wrong_side.begin(), wrong_side.end(),
            [&](size_t a, size_t b) { return r.start_residuals[a] < r.start_residuals[b]; });
  std::vector<std::vector<VertexPair>> twins;
  for (size_t i = 0; i < std::min<size_t>(wrong_side.size(), 2); ++i) {
    std::vector<VertexPair> twin, target_twin;
    const auto& t = r.start_sample_targets[wrong_side[i]];
    for (size_t k = 0; k < samples.size(); ++k) {
      twin.push_back({mirror[static_cast<size_t>(samples[k])], t[k]});
      target_twin.push_back({samples[k], target_mirror[static_cast<size_t>(t[k])]});
    }
    twins.push_back(std::move(twin));
    twins.push_back(std::move(target_twin));
  }
  return twins;
}

zoomout::Options second_round_options(const zoomout::Options& first_round) {
  zoomout::Options o = first_round;
  o.k_start = std::min(first_round.k_end, std::max(first_round.k_start, kSecondRoundFirstBasis));
  return o;
}

}  // namespace isoring::zoomout_starts
