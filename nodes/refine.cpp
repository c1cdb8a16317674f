// refine: Correspondences (anchors) x source and target Geodesics -> Correspondences placed on any
// target vertex by geodesic trilateration, after dropping inconsistent anchors.
#include "nodes/builtin.h"
#include "algorithms/matching/trilateration.h"
#include "algorithms/geometry/sampling.h"
#include "engine/context.h"
#include "nodes/scale.h"
#include "nodes/persisted.h"
#include "nodes/types.h"

#include <cmath>

namespace isoring::nodes {

using namespace engine;

namespace {

constexpr Input<Correspondences> kCorrespondencesIn{"correspondences", "matches to use as anchors"};
constexpr Input<Geodesics> kSource{"source", "source geodesics"};
constexpr Input<Geodesics> kTarget{"target", "target geodesics"};
constexpr Output<Correspondences> kCorrespondencesOut{"correspondences", "refined matches"};
constexpr Output<Hypotheses> kHypotheses{"hypotheses", "the refined matches as the one hypothesis, for a zoomout node"};

}  // namespace

NodeType refine_node_type() {
  NodeType t;
  t.name = "refine";
  t.doc =
      "Keeps the best-fitting group of mutually consistent matches, then places source points on any target vertex by "
      "geodesic "
      "trilateration from the kept matches (beyond the thesis)";
  t.inputs = {kCorrespondencesIn, kSource, kTarget};
  t.outputs = {kCorrespondencesOut, kHypotheses};
  t.params = {
      choice_param("queries", "samples", {"anchors", "samples"},
                   "what is placed: the anchors' source vertices, or an even sample of the source"),
      real_param("spacing", 0.08, "samples: distance between sampled source vertices, in `units`", 0.0, std::nullopt,
                 true),
      units_param(),
      real_param("alpha", 0.1, "relative distortion tolerated per unit of distance", 0.0, std::nullopt, true),
      real_param("floor", 0.01, "smallest tolerance, in `units`", 0.0),
      real_param("outlier_distortion", 0.15,
                 "mean relative distortion against a group of anchors that still counts as agreement", 0.0),
      int_param("min_anchors", 4, "groups of consistent anchors smaller than this are not tried", 3),
      int_param("hypotheses", 1,
                "how many consistent groups are tried, the best-fitting one winning (more than 1 favours small groups, "
                "which fit more easily: measured worse on tosca5k)",
                1),
      int_param("iterations", 2, "leave-one-out re-placements of the anchors' images", 0, 20),
  };
  t.metrics = {{"anchors_kept", "matches kept as trilateration anchors"},
               {"refine_cost", "mean placement cost of the placed vertices (lower is better)"},
               {"refine_hypotheses", "groups of anchors tried"}};
  t.run = [](NodeContext& ctx) {
    auto c = ctx.in(kCorrespondencesIn);
    auto src = ctx.in(kSource);
    auto tgt = ctx.in(kTarget);
    if (src->mesh != c->source || tgt->mesh != c->target)
      throw NodeError("the geodesics must be those of the correspondences' source and target meshes");
    const auto& p = ctx.params();
    trilateration::Options o;
    o.alpha = p.real("alpha");
    o.floor = to_absolute(p, "floor", tgt->mesh->surface);
    o.outlier_distortion = p.real("outlier_distortion");
    o.min_anchors = static_cast<int>(p.integer("min_anchors"));
    o.hypotheses = static_cast<int>(p.integer("hypotheses"));
    o.iterations = static_cast<int>(p.integer("iterations"));
    std::vector<VertexPair> anchors;
    for (const auto& m : c->matches) anchors.push_back({m.source_vertex, m.target_vertex});
    if (static_cast<int>(anchors.size()) < o.min_anchors)
      throw NodeError(
          fmt::format("{} matches to refine from, fewer than min_anchors = {}", anchors.size(), o.min_anchors));
    std::vector<int> queries;
    if (p.choice<bool>("queries", {{"samples", false}, {"anchors", true}})) {
      for (size_t k = 0; k < anchors.size(); ++k)
        if (c->group.empty() || c->group[k] == 0) queries.push_back(anchors[k].source);
    } else {
      queries = sampling::poisson_sample(src->mesh->surface, to_absolute(p, "spacing", src->mesh->surface));
    }
    // Hypotheses given by the matcher (consensus groups) replace the refine node's own grouping.
    std::vector<std::vector<int>> groups;
    for (size_t k = 0; k < c->group.size(); ++k) {
      if (c->group[k] >= static_cast<int>(groups.size())) groups.resize(c->group[k] + 1);
      groups[c->group[k]].push_back(static_cast<int>(k));
    }
    auto r = trilateration::run(
        *src->oracle, *tgt->oracle, anchors, queries, o, [&] { ctx.check_stop(); }, groups);
    auto out = std::make_shared<Correspondences>();
    out->source = c->source;
    out->target = c->target;
    for (size_t q = 0; q < queries.size(); ++q)
      if (r.placements[q].target >= 0)
        out->matches.push_back({queries[q], r.placements[q].target, std::exp(-r.placements[q].cost)});
    ctx.info(fmt::format("{} of {} anchors kept (best of {} groups, fit {:.3f}); {} points placed", r.anchors.size(),
                         anchors.size(), r.hypotheses, r.winning_cost, out->matches.size()));
    ctx.metric("anchors_kept", static_cast<int>(r.anchors.size()));
    double cost = 0;
    for (const auto& pl : r.placements) cost += pl.cost;
    ctx.metric("refine_cost", r.placements.empty() ? 0.0 : cost / r.placements.size());
    ctx.metric("refine_hypotheses", r.hypotheses);
    ctx.out(kHypotheses, hypotheses_of(*out));
    ctx.out(kCorrespondencesOut, std::move(out));
  };
  t.persistence = persisted::map_and_hypotheses([](const std::vector<Value>& inputs) {
    auto c = persisted::input<Correspondences>(inputs, 0);
    return std::pair{c->source, c->target};
  });
  return t;
}

}  // namespace isoring::nodes
