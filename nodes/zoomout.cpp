// zoomout: Correspondences x source and target LaplaceBasis -> Correspondences, the map made smooth and
// near-isometric by ZoomOut in the Laplace-Beltrami bases (beyond the thesis).
#include "algorithms/zoomout.h"
#include "algorithms/map_regions.h"
#include "algorithms/orientation.h"
#include "algorithms/sampling.h"
#include "engine/context.h"
#include "nodes/scale.h"
#include "nodes/types.h"

#include <fmt/ranges.h>

namespace isoring::nodes {

using namespace engine;

namespace {

// Which part of which input map (group label) a start is.
enum class Part { whole, agreeing, region };

struct Start {
  std::vector<zoomout::Pair> pairs;
  int origin = 0;
  Part kind = Part::whole;
  int runs = 0; // 0: the starts param
};

const char* kind_note(Part kind) {
  return kind == Part::agreeing ? " (its agreeing part)" : kind == Part::region ? " (a region of it)" : "";
}

// The starts the orientation param asks for: each map as given and/or its matches whose local
// orientation agrees with the map's majority.
std::vector<Start> oriented_starts(NodeContext& ctx, const Correspondences& c,
                                   const std::vector<std::vector<zoomout::Pair>>& hypotheses,
                                   const std::string& orientation, size_t enough) {
  auto as_given = [&] {
    std::vector<Start> given;
    for (size_t h = 0; h < hypotheses.size(); ++h)
      given.push_back({hypotheses[h], static_cast<int>(h), Part::whole});
    return given;
  };
  if (orientation == "any")
    return as_given();
  if (c.source->inconsistent_edges > 0 || c.target->inconsistent_edges > 0) {
    // Vertex normals of a mesh whose faces disagree flip from patch to patch: the votes would be noise.
    ctx.warn(fmt::format("orientation: {} and {} have {} and {} edges whose faces disagree on orientation; "
                         "starting from the maps as given",
                         c.source->name, c.target->name, c.source->inconsistent_edges, c.target->inconsistent_edges));
    return as_given();
  }
  std::vector<Start> starts;
  std::vector<std::string> notes;
  double first_agreeing = 1.0;
  for (size_t h = 0; h < hypotheses.size(); ++h) {
    const auto& pairs = hypotheses[h];
    std::vector<int> sv, tv;
    for (const auto& q : pairs) {
      sv.push_back(q.source);
      tv.push_back(q.target);
    }
    std::vector<zoomout::Pair> agree;
    for (int i : orientation::agreeing(orientation::votes(c.source->surface, c.target->surface, sv, tv)))
      agree.push_back(pairs[i]);
    if (h == 0)
      first_agreeing = static_cast<double>(agree.size()) / static_cast<double>(pairs.size());
    const bool usable = agree.size() >= enough;
    const bool differs = agree.size() < pairs.size();
    notes.push_back(
        fmt::format("{} of {}{}", agree.size(), pairs.size(), !differs || usable ? "" : " (too few: not used)"));
    // The map as given: always with `both`, and with `agreeing` when its agreeing part is unusable.
    if (orientation == "both" || !usable)
      starts.push_back({pairs, static_cast<int>(h), Part::whole});
    // Its agreeing part, unless it is the whole map (already there) or too small.
    if (usable && (differs || orientation == "agreeing"))
      starts.push_back({std::move(agree), static_cast<int>(h), Part::agreeing});
  }
  ctx.info(fmt::format("orientation: {} matches agree with their map's majority", fmt::join(notes, ", ")));
  ctx.metric("orientation_agreeing", first_agreeing);
  return starts;
}

// Starts from regions of the first map (map_regions.h): a map that is direct on one part of the shape
// and flipped on another holds consistent regions.
int add_region_starts(std::vector<Start>& starts, const std::vector<zoomout::Pair>& first, const LaplaceBasis& source,
                      int count, double fraction, size_t enough) {
  if (count == 0)
    return 0;
  std::vector<int> vertices;
  for (const auto& q : first)
    vertices.push_back(q.source);
  map_regions::Options ro;
  ro.count = count;
  ro.fraction = fraction;
  const auto regions =
      map_regions::regions(map_regions::embedding(source.vectors, source.eigenvalues, vertices, ro.dimensions), ro);
  int added = 0;
  for (const auto& region : regions) {
    if (region.size() < enough || region.size() == first.size())
      continue;
    // One run each, from k_start: a consistent region needs no other first basis size, and there are many.
    Start s{{}, 0, Part::region, 1};
    for (int i : region)
      s.pairs.push_back(first[i]);
    starts.push_back(std::move(s));
    ++added;
  }
  return added;
}

NodeType zoomout_node_type() {
  NodeType t;
  t.name = "zoomout";
  t.doc =
      "Refines a map by ZoomOut (Melzi et al. 2019): functional maps in growing Laplace-Beltrami bases, each fitted to "
      "the point map the last one induces; the input's source vertices are placed again, on any target vertex";
  t.inputs = {port<Correspondences>("correspondences",
                                    "the map to start from, or several labelled as hypotheses (an alternatives node)"),
              port<LaplaceBasis>("source", "the source mesh's basis"),
              port<LaplaceBasis>("target", "the target mesh's basis")};
  t.outputs = {port<Correspondences>("correspondences", "the (first hypothesis's) source vertices, placed again")};
  t.params = {
      int_param("k_start", 4, "basis size of the first functional map, fitted to the input's matches", 1),
      int_param("k_end", 60, "basis size of the last (at most the bases' eigenpairs)", 1),
      int_param("step", 5, "basis functions added per iteration", 1),
      int_param("starts", 3,
                "runs from first basis sizes k_start, k_start + 2, ...; the one whose final map fits best wins", 1,
                100),
      bool_param("orthogonal", true,
                 "project each functional map onto the orthogonal matrices (false: plain least squares, as ZoomOut)"),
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
      units_param(),
  };
  t.run = [](NodeContext& ctx) {
    auto c = ctx.in<Correspondences>("correspondences");
    auto bs = ctx.in<LaplaceBasis>("source");
    auto bt = ctx.in<LaplaceBasis>("target");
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
    if (o.k_start > o.k_end)
      throw NodeError(fmt::format("k_start = {} exceeds k_end = {}", o.k_start, o.k_end));
    const int k_have = static_cast<int>(std::min(bs->vectors.cols(), bt->vectors.cols()));
    if (o.k_end > k_have)
      throw NodeError(
          fmt::format("k_end = {} exceeds the bases' {} eigenpairs (laplacian eigenpairs)", o.k_end, k_have));
    // Hypotheses (group labels, as an alternatives node gives) are maps to start from; the first
    // one's source vertices are placed.
    std::vector<std::vector<zoomout::Pair>> hypotheses;
    std::vector<int> queries;
    std::vector<const Match*> first;
    for (size_t i = 0; i < c->matches.size(); ++i) {
      const Match& m = c->matches[i];
      const size_t h = c->group.empty() ? 0 : static_cast<size_t>(c->group[i]);
      if (h >= hypotheses.size())
        hypotheses.resize(h + 1);
      hypotheses[h].push_back({m.source_vertex, m.target_vertex});
      if (h == 0) {
        queries.push_back(m.source_vertex);
        first.push_back(&m);
      }
    }
    if (hypotheses.empty())
      throw NodeError("no matches to start from");
    for (size_t h = 0; h < hypotheses.size(); ++h)
      if (static_cast<int>(hypotheses[h].size()) < o.k_start)
        throw NodeError(fmt::format("{} matches{} cannot fit a functional map of k_start = {} functions",
                                    hypotheses[h].size(),
                                    hypotheses.size() > 1 ? fmt::format(" in hypothesis {}", h) : "", o.k_start));
    const Surface& ss = c->source->surface;
    const Surface& ts = c->target->surface;
    // Enough pairs for every start's first fit (k_start + 2 (starts - 1) functions), with room.
    const size_t enough = static_cast<size_t>(o.k_start + 2 * (o.starts - 1) + 4);
    std::vector<Start> starts = oriented_starts(ctx, *c, hypotheses, p.string("orientation"), enough);
    const int regions = add_region_starts(starts, hypotheses.front(), *bs, static_cast<int>(p.integer("regions")),
                                          p.real("region_fraction"), static_cast<size_t>(o.k_start + 4));
    if (p.integer("regions") > 0)
      ctx.info(fmt::format("regions: {} of the {} asked for are starts (the others repeat one or are too small)",
                           regions, p.integer("regions")));
    hypotheses.clear();
    std::vector<int> runs;
    for (const Start& s : starts) {
      hypotheses.push_back(s.pairs);
      runs.push_back(s.runs > 0 ? s.runs : o.starts);
    }
    const std::vector<int> samples = sampling::poisson_sample(ss, to_absolute(p, "spacing", ss));
    std::vector<int> candidates;
    if (p.real("target_spacing") > 0) {
      candidates = sampling::poisson_sample(ts, to_absolute(p, "target_spacing", ts));
    } else {
      for (int v = 0; v < ts.n_vertices(); ++v)
        if (ts.vertex_faces.size(v) > 0)
          candidates.push_back(v);
    }
    if (static_cast<int>(samples.size()) < o.k_end)
      throw NodeError(
          fmt::format("{} source samples at this spacing cannot fit k_end = {} functions; lower the spacing",
                      samples.size(), o.k_end));
    auto r = zoomout::refine(
        bs->vectors, bt->vectors, hypotheses, samples, candidates, queries, o, [&] { ctx.check_stop(); }, runs);
    auto out = std::make_shared<Correspondences>();
    out->source = c->source;
    out->target = c->target;
    int moved = 0;
    for (size_t q = 0; q < queries.size(); ++q) {
      out->matches.push_back({queries[q], r.targets[q], first[q]->score});
      moved += r.targets[q] != first[q]->target_vertex;
    }
    const auto winner = static_cast<size_t>(r.winning_hypothesis);
    ctx.info(fmt::format(
        "{} runs, {} iterations up to {} functions over {} samples and {} target vertices; the run from "
        "hypothesis {}{} and {} functions won (residual {:.3f}); {} of {} matches moved",
        r.start_residuals.size(), r.iterations, o.k_end, samples.size(), candidates.size(), starts[winner].origin,
        kind_note(starts[winner].kind), r.winning_start, r.residual, moved, queries.size()));
    ctx.metric("zoomout_residual", r.residual);
    ctx.metric("zoomout_moved", moved);
    ctx.metric("zoomout_start", r.winning_start);
    ctx.metric("zoomout_hypothesis", starts[winner].origin);
    ctx.metric("zoomout_oriented", static_cast<int>(starts[winner].kind == Part::agreeing));
    ctx.metric("zoomout_region", static_cast<int>(starts[winner].kind == Part::region));
    ctx.metric("zoomout_runs", static_cast<int>(r.start_residuals.size()));
    ctx.metric("zoomout_orthogonality", r.orthogonality);
    ctx.out<Correspondences>("correspondences", std::move(out));
  };
  return t;
}

} // namespace

ISORING_REGISTER_NODE(zoomout_node_type)

} // namespace isoring::nodes
