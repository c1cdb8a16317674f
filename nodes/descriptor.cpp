// descriptor: Geodesics -> Descriptor, the multi-ring vicinity area of every vertex.
#include "nodes/builtin.h"
#include "algorithms/descriptor/vicinity_area.h"
#include "engine/context.h"
#include "nodes/scale.h"
#include "nodes/persisted.h"
#include "nodes/types.h"

namespace isoring::nodes {

using namespace engine;

namespace {

constexpr Input<Geodesics> kGeodesics{"geodesics",
                                      "geodesics in local mode (or all_pairs) reaching at least the radius"};
constexpr Output<Descriptor> kDescriptor{"descriptor", "#V by R normalized ring areas"};

// Below this many mean edges in the base radius the descriptor is coarse. Full-resolution TOSCA
// decimated: at 3,000 vertices radius 0.065 spans 2.6-2.8 mean edges and every run held; at 2,000 (2.2
// on michael) and fewer the humans fell into wrong basins in 4-5 of 16 runs. tosca5k: 3.5.
constexpr double kCoarseEdges = 2.5;

}  // namespace

NodeType descriptor_node_type() {
  NodeType t;
  t.name = "descriptor";
  t.doc = "Vicinity area descriptor (thesis 4.2-4.3): area within each of R isorings over pi*rho^2";
  t.inputs = {kGeodesics};
  t.outputs = {kDescriptor};
  t.params = {
      real_param("radius", 0.075, "base radius rho_B, in `units`", 0.0, std::nullopt, true),
      units_param(),
      int_param("rings", 9, "number of isorings R", 1, 64),
      choice_param("spacing", "exponential", {"exponential", "linear"},
                   "ring radii: geometric from rho_B/R to rho_B, or rho_B*d/R"),
      choice_param("area", "whole", {"whole", "partial"},
                   "whole triangles only (thesis), or also the part of a triangle inside the isoline"),
  };
  t.metrics = {{"base_score_mean", "mean of the base ring's normalized area over the vicinities"},
               {"radius_edges", "the base radius rho_B in mean edge lengths of the mesh: below " +
                                    fmt::format("{:g}", kCoarseEdges) +
                                    " the rings hold few triangles and the matching is doubtful (a warning says so)"}};
  t.run = [](NodeContext& ctx) {
    auto geo = ctx.in(kGeodesics);
    const Surface& s = geo->mesh->surface;
    const double radius = to_absolute(ctx.params(), "radius", s);
    if (geo->balls.empty() || geo->balls.radius < radius * (1 - 1e-9))
      throw NodeError(
          fmt::format("the geodesics reach {:.6g} around each vertex, but the descriptor radius is {:.6g}; "
                      "give the geodesic node a radius at least as large",
                      geo->balls.radius, radius));
    descriptor::Options options;
    const auto spacing = ctx.params().choice<descriptor::Spacing>(
        "spacing", {{"exponential", descriptor::Spacing::exponential}, {"linear", descriptor::Spacing::linear}});
    options.radii = descriptor::ring_radii(radius, static_cast<int>(ctx.params().integer("rings")), spacing);
    options.area = ctx.params().choice<descriptor::Area>(
        "area", {{"whole", descriptor::Area::whole}, {"partial", descriptor::Area::partial}});
    auto d = std::make_shared<Descriptor>();
    d->geodesics = geo;
    d->radii = options.radii;
    d->spacing = ctx.params().string("spacing");
    d->area = ctx.params().string("area");
    d->scores = descriptor::vicinity_areas(s, geo->balls, options);
    ctx.metric("base_score_mean", d->scores.col(d->scores.cols() - 1).mean());
    if (s.mean_edge_length > 0) {
      const double edges = radius / s.mean_edge_length;
      ctx.metric("radius_edges", edges);
      if (edges < kCoarseEdges)
        ctx.warn(
            fmt::format("the descriptor radius spans {:.1f} mean edges of {} ({} vertices): the rings hold few "
                        "triangles, and maps of meshes this coarse are doubtful (docs/results.md, Coarse "
                        "triangulations: the humans' wrong basins at 2,000 vertices and below)",
                        edges, geo->mesh->name, s.n_vertices()));
    }
    ctx.out(kDescriptor, std::move(d));
  };
  t.persistence =
      persisted::one_output<Descriptor>(persisted::write_descriptor, [](std::istream& in, const auto& inputs) {
        return persisted::read_descriptor(in, persisted::input<Geodesics>(inputs, 0));
      });
  return t;
}

}  // namespace isoring::nodes
