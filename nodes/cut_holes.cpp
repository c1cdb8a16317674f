// cut_holes: faces within a radius of a few seeded centres removed, for partial-shape studies.
#include "nodes/builtin.h"

#include "algorithms/geometry/holes.h"
#include "algorithms/io/mesh_io.h"
#include "engine/context.h"
#include "nodes/scale.h"
#include "nodes/types.h"

#include <fmt/format.h>

#include <stdexcept>

namespace isoring::nodes {

using namespace engine;

namespace {

constexpr Input<Mesh> kMeshIn{"mesh", "the mesh to cut"};
constexpr Output<Mesh> kMeshOut{"mesh",
                                "the same vertices, the faces near the centres gone; ground truth still applies"};

}  // namespace

NodeType cut_holes_node_type() {
  NodeType t;
  t.name = "cut_holes";
  t.doc =
      "Removes every face whose centroid lies within `radius` (straight-line) of one of `holes` seeded vertices (a "
      "scan's occlusions); the vertices stay, those of the cut faces in no face, so ground truth by vertex still "
      "applies";
  t.inputs = {kMeshIn};
  t.outputs = {kMeshOut};
  t.params = {
      int_param("holes", 1, "how many holes (0: the input unchanged)", 0, 1000),
      real_param("radius", 0.08, "each hole's radius around its centre vertex, in `units`", 0.0),
      units_param(),
      int_param("seed", 1, "the centres drawn; the same seed gives the same holes on every platform", 0),
  };
  t.metrics = {{"faces_removed", "faces cut"},
               {"components", "connected components after the cut (a hole can cut a limb off)"},
               {"boundary_loops", "boundary loops after the cut"},
               {"area", "surface area after the cut"}};
  t.run = [](NodeContext& ctx) {
    auto mesh = ctx.in(kMeshIn);
    holes::Options options;
    options.count = static_cast<int>(ctx.params().integer("holes"));
    options.radius = to_absolute(ctx.params(), "radius", mesh->surface);
    options.seed = static_cast<std::uint64_t>(ctx.params().integer("seed"));
    if (options.count == 0 || options.radius == 0) {
      ctx.info(fmt::format("{}: no hole asked for, the mesh as it came", mesh->name));
      ctx.metric("faces_removed", 0);
      ctx.metric("components", mesh->components);
      ctx.metric("boundary_loops", mesh->boundary_loops);
      ctx.metric("area", mesh->surface.area);
      ctx.out(kMeshOut, std::move(mesh));
      return;
    }
    holes::Result r;
    try {
      r = holes::cut(mesh->surface, options);
    } catch (const std::invalid_argument& e) {
      throw NodeError(fmt::format("{}: {}", mesh->name, e.what()));
    }
    if (r.surface.n_faces() == 0)
      throw NodeError(fmt::format("{}: the holes cut every face (radius {:g} mesh units); give a smaller radius",
                                  mesh->name, options.radius));
    auto out = std::make_shared<Mesh>(*mesh);
    out->surface = std::move(r.surface);
    const mesh_io::Topology topo = mesh_io::analyze(out->surface);
    out->components = topo.components;
    out->boundary_loops = topo.boundary_loops;
    out->inconsistent_edges = topo.inconsistent_edges;
    ctx.info(fmt::format("{}: {} holes cut {} of {} faces; {} components, {} boundary loops, area {:.6g} -> {:.6g}",
                         mesh->name, options.count, r.faces_removed, mesh->surface.n_faces(), out->components,
                         out->boundary_loops, mesh->surface.area, out->surface.area));
    ctx.metric("faces_removed", r.faces_removed);
    ctx.metric("components", out->components);
    ctx.metric("boundary_loops", out->boundary_loops);
    ctx.metric("area", out->surface.area);
    ctx.out(kMeshOut, std::shared_ptr<const Mesh>(std::move(out)));
  };
  return t;
}

}  // namespace isoring::nodes
