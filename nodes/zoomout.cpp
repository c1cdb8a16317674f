// zoomout: Hypotheses x source and target LaplaceBasis -> Correspondences, the map made smooth and
// near-isometric by ZoomOut in the Laplace-Beltrami bases (beyond the thesis).
#include "nodes/builtin.h"
#include "algorithms/matching/zoomout.h"
#include "algorithms/matching/zoomout_starts.h"
#include "algorithms/spectral/functional_map.h"
#include "algorithms/spectral/intrinsic_symmetry.h"
#include "algorithms/matching/map_coverage.h"
#include "algorithms/matching/geodesic_distortion.h"
#include "algorithms/matching/map_distortion.h"
#include "algorithms/matching/map_margin.h"
#include "algorithms/matching/mirror_repair.h"
#include "algorithms/matching/orientation.h"
#include "algorithms/geometry/sampling.h"
#include "engine/context.h"
#include "engine/contract.h"
#include "nodes/scale.h"
#include "nodes/persisted.h"
#include "nodes/types.h"

#include <fmt/ranges.h>
#include <oneapi/tbb/parallel_invoke.h>

#include <algorithm>
#include <cmath>
#include <optional>

namespace isoring::nodes {

using namespace engine;

namespace {

using zoomout_starts::Direction;
using zoomout_starts::Orientation;
using zoomout_starts::Part;

functional_map::Shape shape_of(const LaplaceBasis& b) { return {&b.mesh->surface, b.eigenvalues, b.vectors}; }

// Sample pairs the distortion is read on: its spread between draws is well under the gaps between
// basins.
constexpr int kDistortionPairs = 20000;
// Anchor samples the geodesic distortion's fields start from (each field reaches every sample).
constexpr int kGeodesicAnchors = 100;

constexpr Input<Hypotheses> kHypotheses{
    "hypotheses",
    "the maps to start from: a discretize or refine node's hypotheses, or an alternatives node's two maps"};
constexpr Input<LaplaceBasis> kSource{"source", "the source mesh's basis"};
constexpr Input<LaplaceBasis> kTarget{"target", "the target mesh's basis"};
constexpr Output<Correspondences> kCorrespondences{"correspondences",
                                                   "the (first hypothesis's) source vertices, placed again"};
constexpr Output<Correspondences> kDenseMap{"dense_map",
                                            "every source vertex, in vertex order, with its target vertex"};

}  // namespace

NodeType zoomout_node_type() {
  NodeType t;
  t.name = "zoomout";
  t.doc =
      "Refines a map by ZoomOut (Melzi et al. 2019): functional maps in growing Laplace-Beltrami bases, each fitted to "
      "the point map the last one induces; the input's source vertices are placed again, on any target vertex";
  t.inputs = {kHypotheses, kSource, kTarget};
  t.outputs = {kCorrespondences, kDenseMap};
  t.params = {
      int_param("k_start", 4, "basis size of the first functional map, fitted to the input's matches", 1),
      int_param("k_end", 60, "basis size of the last (at most the bases' eigenpairs)", 1),
      int_param("step", 5, "basis functions added per iteration", 1),
      int_param("starts", 3,
                "runs from first basis sizes k_start, k_start + 2, ...; the one whose final map fits best wins", 1,
                100),
      bool_param("orthogonal", true,
                 "project each functional map onto the orthogonal matrices (false: plain least squares, as ZoomOut)"),
      real_param("follow_agreement", 1.0,
                 "two runs of the same basis sizes whose maps of the samples agree on this share after an iteration "
                 "go on as one (1: only equal maps, which would go on identically; below 1 saves the iterations of "
                 "runs about to end alike)",
                 0.5, 1.0),
      bool_param("bijective", false,
                 "fit each map to the point map both ways (every target vertex paired with its nearest sample too)"),
      real_param("spacing", 0.04, "distance between the source vertices the iterations map, in `units`", 0.0,
                 std::nullopt, true),
      real_param("target_spacing", 0.03,
                 "distance between the target vertices the iterations map onto, in `units` (0: every vertex)", 0.0),
      choice_param("orientation", "both", {"any", "agreeing", "both"},
                   "start from each map as given (any), from its matches whose local orientation agrees with the map's "
                   "majority (agreeing: a map mixing a direct and a left-right flipped part keeps one), or from both; "
                   "a part too small for every start is not used, nor are the votes on meshes whose faces disagree"),
      int_param(
          "regions", 6,
          "also start from this many regions of the first map, each the matches nearest to one of as many seeds spread "
          "over the source (0: none); a map direct on one part of the shape and flipped on another holds "
          "consistent regions",
          0, 32),
      real_param("region_fraction", 0.35, "share of the first map's matches in each region", 0.0, 1.0, true),
      choice_param("direction", "direct", {"direct", "mirrored", "either"},
                   "which map wins: the best-fitting run that keeps the faces' orientation (direct), that reverses it "
                   "(mirrored: the left-right flip), or the best-fitting of all (either); meshes whose faces disagree "
                   "on orientation fall back to either, with a warning"),
      bool_param("descriptor_start", true,
                 "also start from a functional map of the wave kernel signatures with Ren et al.'s orientation term "
                 "for the direction: a start that does not descend from the feature matching"),
      bool_param(
          "flipped_starts", true,
          "also start from each input map composed with the source's left-right intrinsic symmetry (an "
          "orientation-reversing functional map of the source onto itself), so a mirrored map has a direct twin"),
      bool_param("refine_symmetry", true,
                 "refine each symmetry by ZoomOut onto its own shape, from 12 and from 20 functions, keeping the "
                 "refined map that votes most clearly for a reflection (below -0.3), else the unrefined one"),
      int_param("repair_rounds", 0,
                "after the runs, up to this many mirror repairs: the winner's samples whose nearest samples vote, on "
                "average, against the asked-for side are sent to the target's mirror image of their image (a limb "
                "mapped onto its twin), or take the source's mirror image as their source, and ZoomOut runs again "
                "from those two maps; the result wins when it scores better "
                "(0: none; not with direction either)",
                0, 10),
      int_param("repair_neighbours", 16, "the samples a sample's vote is averaged over, for the mirror repairs", 1,
                1000),
      real_param("min_vote", 0.3,
                 "a run counts for the direction when its mean orientation vote (+1 direct, -1 mirrored) is beyond "
                 "this on that side; maps mixing a direct and a mirrored part vote near 0",
                 0.0, 1.0),
      real_param("orientation_term", 0.01,
                 "weight per sample of Ren et al.'s orientation term in the fits up to orientation_term_k functions, "
                 "each run on the side its first point map votes for, so that no run ends direct on one part and "
                 "mirrored on another (0: the plain fits; bijective fits are plain too)",
                 0.0),
      int_param("orientation_term_k", 24,
                "the fits in at most this many functions carry the orientation term (at most fmap_k; each size costs "
                "a Cholesky factor of (k^2 x k^2) per side)",
                1, 40),
      real_param("vote_weight", 1.0,
                 "runs are ranked by their residual less this times their orientation vote on the asked-for side "
                 "(its size for either): of two maps that fit alike, the one oriented more clearly wins",
                 0.0),
      real_param("distortion_weight", 0.0,
                 "after the second round and the mirror repairs, every run is ranked again by its score plus this "
                 "times its map's diffusion distortion over sample pairs (map_distortion): of two maps that fit "
                 "alike pointwise, the one that keeps distances better wins (0: no second ranking)",
                 0.0),
      real_param("geodesic_distortion_weight", 0.0,
                 "in that second ranking, plus this times the map's geodesic distortion (map_geodesic_distortion): "
                 "a limb on the wrong part changes its geodesics to the rest by its length, which the diffusion "
                 "distance smooths away (0: not read)",
                 0.0),
      real_param("margin_apart", 0.05,
                 "for map_margin: a run ended elsewhere when its samples' images lie farther than this from the "
                 "winner's on average (in `units`, straight-line on the target)",
                 0.0, std::nullopt, true),
      int_param("dense_k", 40,
                "target functions the final map is read in, for the dense map and the placed matches (at most k_end)",
                1),
      int_param("fmap_k", 40,
                "basis size of those two functional maps (at most the bases' eigenpairs - 1; fewer when the bases have "
                "fewer)",
                2, 200),
      units_param(),
  };
  t.metrics = {
      {"orientation_agreeing", "share of the first start's matches whose orientation agrees with its majority"},
      {"zoomout_residual", "mean fit of the winning run's samples in the final basis (lower is better)"},
      {"zoomout_moved", "sparse matches whose target moved"},
      {"zoomout_start", "the winning run's first basis size"},
      {"zoomout_hypothesis", "which start map the winning run came from"},
      {"zoomout_oriented", "1 when the winning start was the orientation-agreeing part of a map"},
      {"zoomout_region", "1 when the winning start was the region map"},
      {"zoomout_descriptors", "1 when the winning start was the descriptor functional map"},
      {"zoomout_flipped", "1 when the winning start was a mirror twin"},
      {"zoomout_runs", "runs tried (starts x first basis sizes)"},
      {"zoomout_repairs", "mirror repairs that won (each one a part of the winner sent to its mirror image)"},
      {"zoomout_orthogonality", "|| C^T C - I ||_F / sqrt(k_end) of the winning map: near 0 when area-preserving"},
      {"map_residual", "the same fit as zoomout_residual, readable without ground truth"},
      {"map_score",
       "the criterion the winner is chosen by: map_residual less vote_weight times its orientation vote on the "
       "asked-for side, plus distortion_weight times map_distortion and geodesic_distortion_weight times "
       "map_geodesic_distortion (lower is better)"},
      {"map_distortion",
       "the winner's diffusion distortion: the mean absolute difference of the two shapes' diffusion distances "
       "over sample pairs, over their mean on the source (0: distances kept; blind to left and right)"},
      {"map_geodesic_distortion",
       "the winner's geodesic distortion: the mean absolute difference of the two shapes' geodesics (in graphs "
       "over either shape's even sample) from 100 anchor samples to every sample, over their mean on "
       "the source (when geodesic_distortion_weight is set)"},
      {"map_margin",
       "how clearly the winner won: the best map_score of the runs that ended elsewhere (margin_apart) less the "
       "winner's; small (below 0.25 on TOSCA, which every failure there had): another basin scored nearly as well, a "
       "doubtful map. Absent when "
       "every run ended with the winner"},
      {"map_competitors", "runs that ended elsewhere and could have won (0: every run agreed with the winner)"},
      {"map_residual_any",
       "the best fit of any run, on either side: well below map_residual, the direct map fits far worse than a "
       "mirrored one"},
      {"map_orientation", "the dense map's orientation vote: +1 direct, -1 mirrored"},
      {"orientation_trusted", "1 when both meshes' faces turn consistently, so left is told from right"},
      {"direction_met", "1 when a run met the direction asked for; 0: the best of all won"},
      {"source_symmetry_vote",
       "orientation vote of the source's left-right symmetry (near -1: a clean reflection; near 0: doubtful)"},
      {"target_symmetry_vote", "the same for the target's"},
      {"map_coverage", "share of the target's area the dense map reaches (a fold onto one part leaves another bare)"}};
  t.check = [](const ContractView& view) -> std::optional<ContractProblem> {
    const auto& p = view.params();
    if (p.integer("k_start") > p.integer("k_end"))
      return ContractProblem{"k_start",
                             fmt::format("k_start = {} exceeds k_end = {}", p.integer("k_start"), p.integer("k_end"))};
    return std::nullopt;
  };
  t.run = [](NodeContext& ctx) {
    auto c = ctx.in(kHypotheses);
    auto bs = ctx.in(kSource);
    auto bt = ctx.in(kTarget);
    if (bs->mesh != c->source || bt->mesh != c->target)
      throw NodeError("the bases must be those of the correspondences' source and target meshes");
    const auto& p = ctx.params();
    zoomout::Options o;
    o.k_start = static_cast<int>(p.integer("k_start"));
    o.k_end = static_cast<int>(p.integer("k_end"));
    o.step = static_cast<int>(p.integer("step"));
    o.starts = static_cast<int>(p.integer("starts"));
    o.orthogonal = p.boolean("orthogonal");
    o.bijective = p.boolean("bijective");
    o.follow_agreement = p.real("follow_agreement");
    const int k_have = static_cast<int>(std::min(bs->vectors.cols(), bt->vectors.cols()));
    if (o.k_end > k_have)
      throw NodeError(
          fmt::format("k_end = {} exceeds the bases' {} eigenpairs (laplacian eigenpairs)", o.k_end, k_have));
    // Every hypothesis is a map to start from; the first one's source vertices are placed.
    std::vector<std::vector<VertexPair>> hypotheses;
    for (const auto& map : c->maps) {
      hypotheses.emplace_back();
      for (const Match& m : map) hypotheses.back().push_back({m.source_vertex, m.target_vertex});
    }
    // An empty map at the end adds no start.
    while (!hypotheses.empty() && hypotheses.back().empty()) hypotheses.pop_back();
    if (hypotheses.empty()) throw NodeError("no matches to start from");
    const std::vector<Match>& placed = c->maps.front();
    for (size_t h = 0; h < hypotheses.size(); ++h)
      if (static_cast<int>(hypotheses[h].size()) < o.k_start)
        throw NodeError(fmt::format("{} matches{} cannot fit a functional map of k_start = {} functions",
                                    hypotheses[h].size(),
                                    hypotheses.size() > 1 ? fmt::format(" in hypothesis {}", h) : "", o.k_start));
    const Surface& ss = c->source->surface;
    const Surface& ts = c->target->surface;
    // Left from right: only the faces' turning sense tells them apart, so it must be consistent.
    const bool trusted = c->source->inconsistent_edges == 0 && c->target->inconsistent_edges == 0;
    zoomout_starts::Options so;
    so.orientation = p.choice<Orientation>(
        "orientation", {{"any", Orientation::any}, {"agreeing", Orientation::agreeing}, {"both", Orientation::both}});
    so.faces_consistent = trusted;
    so.regions = static_cast<int>(p.integer("regions"));
    so.region_fraction = p.real("region_fraction");
    auto plan = zoomout_starts::plan(hypotheses, ss, ts, bs->vectors, bs->eigenvalues, o, so);
    std::vector<zoomout_starts::Start>& starts = plan.starts;
    if (so.orientation != Orientation::any && !trusted)
      // Vertex normals of a mesh whose faces disagree flip from patch to patch: the votes would be noise.
      ctx.warn(
          fmt::format("orientation: {} and {} have {} and {} edges whose faces disagree on orientation; "
                      "starting from the maps as given",
                      c->source->name, c->target->name, c->source->inconsistent_edges, c->target->inconsistent_edges));
    if (plan.voted) {
      std::vector<std::string> notes;
      for (const auto& a : plan.agreement)
        notes.push_back(fmt::format("{} of {}{}", a.agreeing, a.total, a.used ? "" : " (too few: not used)"));
      ctx.info(fmt::format("orientation: {} matches agree with their map's majority", fmt::join(notes, ", ")));
      const auto& a = plan.agreement.front();
      ctx.metric("orientation_agreeing", static_cast<double>(a.agreeing) / static_cast<double>(a.total));
    }
    if (so.regions > 0)
      ctx.info(fmt::format("regions: {} of the {} asked for are starts (the others repeat one or are too small)",
                           plan.regions, so.regions));
    // The vertices a map's iterations fit (an even sample of a source) and those they land on (of a target).
    auto samples_on = [&](const Surface& s) { return sampling::poisson_sample(s, to_absolute(p, "spacing", s)); };
    auto candidates_on = [&](const Surface& s) {
      std::vector<int> out;
      if (p.real("target_spacing") > 0) return sampling::poisson_sample(s, to_absolute(p, "target_spacing", s));
      for (int v = 0; v < s.n_vertices(); ++v)
        if (s.vertex_faces.size(v) > 0) out.push_back(v);
      return out;
    };
    // The symmetries' refinements fit each shape onto itself: the target's samples, the source's candidates.
    const bool want_symmetry = p.boolean("flipped_starts") && trusted;
    const bool refine_symmetry = want_symmetry && p.boolean("refine_symmetry");
    const double geodesic_weight = p.real("geodesic_distortion_weight");
    // Four independent samplings (a pass over each whole mesh): side by side.
    std::vector<int> samples, candidates, target_samples, source_candidates;
    tbb::parallel_invoke([&] { samples = samples_on(ss); }, [&] { candidates = candidates_on(ts); },
                         [&] {
                           if (refine_symmetry || geodesic_weight > 0) target_samples = samples_on(ts);
                         },
                         [&] {
                           if (refine_symmetry) source_candidates = candidates_on(ss);
                         });
    if (static_cast<int>(samples.size()) < o.k_end)
      throw NodeError(
          fmt::format("{} source samples at this spacing cannot fit k_end = {} functions; lower the spacing",
                      samples.size(), o.k_end));

    Direction direction = p.choice<Direction>(
        "direction", {{"direct", Direction::direct}, {"mirrored", Direction::mirrored}, {"either", Direction::either}});
    if (!trusted && direction != Direction::either) {
      ctx.warn(
          fmt::format("direction {}: {} and {} keep {} and {} edges whose faces disagree on orientation (not "
                      "orientable as loaded); choosing among the maps as if direction were either",
                      p.string("direction"), c->source->name, c->target->name, c->source->inconsistent_edges,
                      c->target->inconsistent_edges));
      direction = Direction::either;
    }
    functional_map::Options fo;
    fo.k = static_cast<int>(p.integer("fmap_k"));
    if (!trusted) fo.orientation = 0;
    const bool orientation_term = trusted && p.real("orientation_term") > 0;
    const bool want_fmaps =
        p.boolean("descriptor_start") || (p.boolean("flipped_starts") && trusted) || orientation_term;
    if (want_fmaps && fo.k + 1 > k_have) {
      // The default suits the paper graph's 60 eigenpairs; a smaller basis takes what it has.
      if (k_have < 3)
        throw NodeError(fmt::format("the functional maps need at least 3 eigenpairs; the bases have {}", k_have));
      ctx.info(fmt::format("fmap_k = {} needs {} eigenpairs; the bases have {}: using {}", fo.k, fo.k + 1, k_have,
                           k_have - 1));
      fo.k = k_have - 1;
    }
    // Each shape prepared once (descriptors and their operators), for both functional maps.
    functional_map::Prepared source_prepared, target_prepared;
    if (want_fmaps)
      tbb::parallel_invoke([&] { source_prepared = functional_map::prepare(shape_of(*bs), fo); },
                           [&] { target_prepared = functional_map::prepare(shape_of(*bt), fo); });
    // The descriptors' functional map and the two symmetries are independent solves (a dense Cholesky
    // factor each, one thread apiece): they run side by side.
    std::optional<functional_map::Result> fm;
    std::optional<zoomout_starts::Start> descriptors;
    // The source's symmetry, over every vertex: each input map as given gets a twin with its sources
    // replaced by their mirror images, (sym(s), t), which reverses the twin's orientation.
    // The target's symmetry too, for the second round: where one shape's symmetry is poorly found,
    // the other's may not be.
    std::optional<intrinsic_symmetry::Result> found, found_t;
    // Each symmetry refined by ZoomOut onto the shape itself, as the maps are (none when refine_symmetry is off).
    auto symmetry_refinement = [&](std::vector<int> fitted, std::vector<int> onto) {
      intrinsic_symmetry::Refinement refinement;
      if (!refine_symmetry) return refinement;
      refinement.samples = std::move(fitted);
      refinement.candidates = std::move(onto);
      refinement.k_end = o.k_end;
      refinement.step = o.step;
      refinement.stop = [&] { ctx.check_stop(); };
      return refinement;
    };
    tbb::parallel_invoke(
        [&] {
          if (!p.boolean("descriptor_start")) return;
          functional_map::Options d = fo;
          d.sign = direction == Direction::mirrored ? -1 : 1;
          fm = functional_map::solve(source_prepared, target_prepared, d);
          descriptors = zoomout_starts::descriptor_start(fm->map, bs->vectors, bt->vectors, samples, candidates);
        },
        [&] {
          // Needed at the input maps' sources (their twins) and at the samples and candidates (the second round).
          if (want_symmetry)
            found = intrinsic_symmetry::find(ss, source_prepared, bs->vectors, samples,
                                             zoomout_starts::whole_sources(starts), fo,
                                             symmetry_refinement(samples, std::move(source_candidates)));
        },
        [&] {
          if (want_symmetry)
            found_t = intrinsic_symmetry::find(ts, target_prepared, bt->vectors, candidates, {}, fo,
                                               symmetry_refinement(target_samples, candidates));
        });
    if (descriptors) {
      ctx.info(fmt::format("descriptors' functional map: descriptor residual {:.3f}, orientation residual {:.3f}",
                           fm->descriptor_residual, fm->orientation_residual));
      starts.push_back(std::move(*descriptors));
    }
    std::vector<int> sym, target_sym;
    if (want_symmetry) {
      auto note = [](const intrinsic_symmetry::Result& f) {
        return f.refined_from > 0 ? fmt::format("{:+.2f} (refined from {} functions; {:+.2f} before, on its samples)",
                                                f.vote, f.refined_from, f.unrefined_vote)
                                  : fmt::format("{:+.2f}", f.vote);
      };
      ctx.info(fmt::format("left-right symmetries: orientation vote {} on the source, {} on the target", note(*found),
                           note(*found_t)));
      ctx.metric("source_symmetry_vote", found->vote);
      ctx.metric("target_symmetry_vote", found_t->vote);
      sym = std::move(found->partner);
      target_sym = std::move(found_t->partner);
      zoomout_starts::add_mirror_twins(starts, sym);
    }
    // A run counts for the direction when its orientation vote is clearly on that side: a map that is
    // direct on one part and mirrored on another votes near 0.
    const double want = direction == Direction::direct ? 1.0 : -1.0;
    const double margin = p.real("min_vote");
    // The samples' neighbours and both meshes' normals, found once for every run's vote.
    const orientation::Voter votes(ss, ts, samples);
    if (direction != Direction::either)
      o.admissible = [&, want, margin](const std::vector<int>& t) { return want * votes.mean_vote(t) > margin; };

    if (orientation_term) {
      o.orientation.source = &source_prepared.orientation;
      o.orientation.target = &target_prepared.orientation;
      o.orientation.weight = p.real("orientation_term");
      o.orientation.max_k = std::min(static_cast<int>(p.integer("orientation_term_k")), fo.k);
      o.orientation.vote = [&](const std::vector<int>& t) { return votes.mean_vote(t); };
    }
    // A fixed draw of sample pairs: every run's distortion is read on the same ones.
    // (None of a single sample, whose map has no distances.)
    std::optional<map_distortion::Distortion> distortion;
    if (samples.size() >= 2 && o.k_end >= 2)
      distortion.emplace(bs->vectors, bs->eigenvalues, bt->vectors, bt->eigenvalues, samples, o.k_end,
                         kDistortionPairs);
    if (const double weight = p.real("vote_weight"); weight > 0)
      o.preference = [&, weight, direction](const std::vector<int>& t) {
        const double v = votes.mean_vote(t);
        return weight * (direction == Direction::either ? std::abs(v) : direction == Direction::direct ? v : -v);
      };
    // The descriptors' map was solved for the asked-for side, and the second round's twins are on it by
    // construction: their runs keep that side whatever their first point map votes (a map placed
    // right as a whole can vote the other way where its limbs are turned over).
    if (orientation_term && direction != Direction::either)
      for (const auto& start : starts)
        o.orientation.sides.push_back(start.part == Part::descriptors ? static_cast<int>(want) : 0);
    const auto runs = zoomout_starts::runs_of(starts, o);
    // Every source vertex is a query: the dense map; the first hypothesis's sources are the sparse one.
    std::vector<int> every(static_cast<size_t>(ss.n_vertices()));
    for (int v = 0; v < ss.n_vertices(); ++v) every[v] = v;
    // The runs place no queries: the winner's map is read at every vertex once, at the end.
    auto r = zoomout::refine(
        bs->vectors, bt->vectors, runs.hypotheses, samples, candidates, {}, o, [&] { ctx.check_stop(); }, runs.counts);
    Part winner_part = starts[static_cast<size_t>(r.winning_hypothesis)].part;
    int winner_origin = starts[static_cast<size_t>(r.winning_hypothesis)].origin;
    // Per run, in the order the runs are merged (each later round's after the earlier ones): what it
    // started from, for the final ranking's winner.
    std::vector<Part> run_part;
    std::vector<int> run_origin;
    for (int h : r.start_hypothesis) {
      run_part.push_back(starts[static_cast<size_t>(h)].part);
      run_origin.push_back(starts[static_cast<size_t>(h)].origin);
    }
    auto later_round = [&](size_t runs, Part part, int origin) {
      run_part.insert(run_part.end(), runs, part);
      run_origin.insert(run_origin.end(), runs, origin);
    };
    // Second round: the best-fitting runs that ended on the other side are refined maps of the mirror
    // image; composed with the symmetry, they start direct runs far closer than any input map.
    if (!sym.empty() && direction != Direction::either) {
      const auto twins = zoomout_starts::second_round(r, samples, votes, direction, margin, sym, target_sym);
      if (!twins.empty()) {
        zoomout::Options o2 = zoomout_starts::second_round_options(o);
        if (!o2.orientation.sides.empty()) o2.orientation.sides.assign(twins.size(), static_cast<int>(want));
        auto r2 =
            zoomout::refine(bs->vectors, bt->vectors, twins, samples, candidates, {}, o2, [&] { ctx.check_stop(); });
        const int first_round = static_cast<int>(r.start_residuals.size());
        ctx.info(fmt::format("second round: {} mirrored runs composed with either symmetry; best residual {:.3f}{}",
                             twins.size() / 2, r2.residual,
                             r2.admissible_found ? "" : " (none on the asked-for side)"));
        later_round(r2.start_scores.size(), Part::twice_flipped, first_round);
        if (zoomout::keep_better(r, std::move(r2))) {
          winner_part = Part::twice_flipped;
          winner_origin = first_round;
        }
      }
    }
    // Mirror repairs: the winner's part that votes against the asked-for side, sent to the target's
    // mirror image of its image (a limb swapped with its twin), or sourced at the source's mirror image,
    // and ZoomOut again from those maps; kept when one scores better, then tried again on the new winner.
    int repairs = 0;
    const int repair_rounds = static_cast<int>(p.integer("repair_rounds"));
    mirror_repair::Options ro;
    ro.neighbours = static_cast<int>(p.integer("repair_neighbours"));
    if (repair_rounds > 0 && target_sym.empty() && direction != Direction::either)
      ctx.info("mirror repairs need the target's symmetry, which flipped_starts finds: none made");
    for (int round = 0;
         round < repair_rounds && !target_sym.empty() && direction != Direction::either && r.admissible_found;
         ++round) {
      const auto repaired = mirror_repair::repair(ss, samples, r.sample_targets, votes.votes(r.sample_targets), want,
                                                  target_sym, sym, ro);
      if (repaired.maps.empty()) {
        ctx.info(fmt::format("mirror repair: {:.0f}% of the samples vote against the winner's side: none made",
                             100 * repaired.share));
        break;
      }
      zoomout::Options o3 = o;
      if (!o3.orientation.sides.empty()) o3.orientation.sides.assign(repaired.maps.size(), static_cast<int>(want));
      auto r3 = zoomout::refine(bs->vectors, bt->vectors, repaired.maps, samples, candidates, {}, o3,
                                [&] { ctx.check_stop(); });
      const double before = r.score, after = r3.score;
      later_round(r3.start_scores.size(), Part::repaired, winner_origin);
      const bool better = zoomout::keep_better(r, std::move(r3));
      ctx.info(
          fmt::format("mirror repair {}: {:.0f}% of the samples sent to their mirror image (through either shape's "
                      "symmetry); score {:.3f} against {:.3f}{}",
                      round + 1, 100 * repaired.share, after, before, better ? ": it wins" : ""));
      if (!better) break;
      winner_part = Part::repaired;
      ++repairs;
    }
    ctx.metric("zoomout_repairs", repairs);
    // Last, every run ranked again with its distortion: a map that fits as well pointwise but keeps
    // distances worse (a limb placed on the wrong part) loses. After the rounds, which each start from
    // the winner by fit and vote, so that they are made as without it.
    // The geodesic distortion adds the distances themselves, read from the samples' graphs.
    // Its target graph is over the target's own even sample, as the source's is over the samples.
    std::optional<geodesic_distortion::Distortion> geodesic;
    if (geodesic_weight > 0 && samples.size() >= 2 && !target_samples.empty())
      geodesic.emplace(ss, samples, ts, target_samples, kGeodesicAnchors);
    if (const double weight = p.real("distortion_weight"); (weight > 0 && distortion) || geodesic) {
      if (run_part.size() != r.start_scores.size()) throw std::logic_error("zoomout: a round's runs were not counted");
      const size_t w = zoomout::rerank(r, [&](const std::vector<int>& t) {
        return (distortion && weight > 0 ? weight * (*distortion)(t) : 0.0) +
               (geodesic ? geodesic_weight * (*geodesic)(t) : 0.0);
      });
      winner_part = run_part[w];
      winner_origin = run_origin[w];
    }
    if (!r.admissible_found)
      ctx.warn(fmt::format("no run gave a {} map (by the orientation votes); the best-fitting of all is kept",
                           p.string("direction")));
    // The dense map: every source vertex's row of PhiS C, nearest among the target vertices' rows.
    // In the first dense_k target functions: nearest-neighbour search in 60 dimensions costs ten times
    // that in 40 on these embeddings.
    // Each vertex's search starts bounded by the image of its nearest sample, which prunes most of the
    // tree; the answer is the same exact nearest row whatever the guess.
    const int dense_k = std::min(static_cast<int>(p.integer("dense_k")), o.k_end);
    std::vector<char> is_sample(static_cast<size_t>(ss.n_vertices()), 0);
    std::vector<int> sample_slot(static_cast<size_t>(ss.n_vertices()), -1);
    for (size_t i = 0; i < samples.size(); ++i) {
      is_sample[static_cast<size_t>(samples[i])] = 1;
      sample_slot[static_cast<size_t>(samples[i])] = static_cast<int>(i);
    }
    std::vector<int> guesses;
    for (int nearest : sampling::nearest_labelled(ss, is_sample))
      guesses.push_back(nearest < 0 ? -1
                                    : r.sample_targets[static_cast<size_t>(sample_slot[static_cast<size_t>(nearest)])]);
    r.targets = zoomout::dense_targets(bs->vectors.leftCols(o.k_end) * r.map.leftCols(dense_k),
                                       bt->vectors.leftCols(dense_k), ss, ts, guesses);
    auto out = std::make_shared<Correspondences>();
    out->source = c->source;
    out->target = c->target;
    int moved = 0;
    for (const Match& m : placed) {
      const int target = r.targets[static_cast<size_t>(m.source_vertex)];
      out->matches.push_back({m.source_vertex, target, m.score});
      moved += target != m.target_vertex;
    }
    auto dense = std::make_shared<Correspondences>();
    dense->source = c->source;
    dense->target = c->target;
    dense->matches.reserve(every.size());
    for (int v : every) dense->matches.push_back({v, r.targets[static_cast<size_t>(v)], 1.0});
    const double orientation_vote = votes.mean_vote(r.sample_targets);
    ctx.info(fmt::format(
        "{} runs, {} iterations up to {} functions over {} samples and {} target vertices; the run from "
        "hypothesis {}{} and {} functions won (residual {:.3f}, orientation vote {:+.2f}); {} of {} matches moved",
        r.start_residuals.size(), r.iterations, o.k_end, samples.size(), candidates.size(), winner_origin,
        zoomout_starts::part_note(winner_part), r.winning_start, r.residual, orientation_vote, moved, placed.size()));
    ctx.metric("zoomout_residual", r.residual);
    ctx.metric("zoomout_moved", moved);
    ctx.metric("zoomout_start", r.winning_start);
    ctx.metric("zoomout_hypothesis", winner_origin);
    ctx.metric("zoomout_oriented", static_cast<int>(winner_part == Part::agreeing));
    ctx.metric("zoomout_region", static_cast<int>(winner_part == Part::region));
    ctx.metric("zoomout_descriptors", static_cast<int>(winner_part == Part::descriptors));
    ctx.metric("zoomout_flipped", static_cast<int>(winner_part == Part::flipped || winner_part == Part::twice_flipped));
    ctx.metric("zoomout_runs", static_cast<int>(r.start_residuals.size()));
    ctx.metric("zoomout_orthogonality", r.orthogonality);
    // What a user without ground truth can read off the map: how well it fits (lower is better), and
    // its orientation (+1 direct, -1 mirrored).
    ctx.metric("map_residual", r.residual);
    ctx.metric("map_orientation", orientation_vote);
    ctx.metric("map_score", r.score);
    if (distortion) ctx.metric("map_distortion", (*distortion)(r.sample_targets));
    if (geodesic) ctx.metric("map_geodesic_distortion", (*geodesic)(r.sample_targets));
    ctx.metric("map_residual_any", *std::min_element(r.start_residuals.begin(), r.start_residuals.end()));
    const auto contest = map_margin::margin({&r.start_scores, &r.start_admissible, &r.start_sample_targets}, r.score,
                                            r.sample_targets, ts, to_absolute(p, "margin_apart", ts));
    ctx.metric("map_competitors", contest ? contest->competitors : 0);
    if (contest) ctx.metric("map_margin", contest->gap);
    ctx.metric("orientation_trusted", static_cast<int>(trusted));
    ctx.metric("direction_met", static_cast<int>(r.admissible_found));
    ctx.metric("map_coverage", map_coverage::area_share(r.targets, ts));
    ctx.out(kDenseMap, std::move(dense));
    ctx.out(kCorrespondences, std::move(out));
  };
  // The refined matches and the dense map, both between the input map's meshes.
  t.persistence = Persistence{
      [](const std::vector<Value>& outputs, std::ostream& out) {
        for (const Value& v : outputs)
          persisted::write_correspondences(out, *std::static_pointer_cast<const Correspondences>(v.data));
      },
      [](std::istream& in, const std::vector<Value>& inputs, const Params&) {
        auto c = persisted::input<Hypotheses>(inputs, 0);
        std::vector<Value> outputs;
        for (int k = 0; k < 2; ++k)
          outputs.push_back(Value{persisted::read_correspondences(in, c->source, c->target), typeid(Correspondences)});
        return outputs;
      }};
  return t;
}

}  // namespace isoring::nodes
