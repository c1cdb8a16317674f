// perturb: a seeded Gaussian displacement of every vertex, for robustness studies (a scan's noise).
#include "nodes/builtin.h"

#include "algorithms/geometry/perturb.h"
#include "engine/context.h"
#include "nodes/types.h"

#include <fmt/format.h>

#include <stdexcept>

namespace isoring::nodes {

using namespace engine;

namespace {

constexpr Input<Mesh> kMeshIn{"mesh", "the mesh to move"};
constexpr Output<Mesh> kMeshOut{"mesh", "the same vertices and faces, each vertex moved; ground truth still applies"};

}  // namespace

NodeType perturb_node_type() {
  NodeType t;
  t.name = "perturb";
  t.doc =
      "Moves every vertex by a seeded Gaussian step scaled to the mean edge length (a scan's noise); the faces and the "
      "vertex order stay, so ground truth by vertex still applies and errors are measured on the moved mesh";
  t.inputs = {kMeshIn};
  t.outputs = {kMeshOut};
  t.params = {
      real_param("sigma", 0.3, "root mean square of the steps, in mean edge lengths (0: the input unchanged)", 0.0),
      choice_param("direction", "any", {"any", "normal"},
                   "any: an isotropic 3D Gaussian step; normal: a 1D Gaussian step along the vertex normal"),
      int_param("seed", 1, "the random sequence; the same seed gives the same mesh on every platform", 0),
  };
  t.metrics = {{"rms_displacement", "root mean square of the steps taken, in the input's mean edge lengths"},
               {"faces_turned", "faces whose normal now points against their old one (the noise folded them)"},
               {"area", "surface area after the steps (noise adds area: errors over sqrt(area) are over this one)"}};
  t.run = [](NodeContext& ctx) {
    auto mesh = ctx.in(kMeshIn);
    perturb::Options options;
    options.sigma = ctx.params().real("sigma");
    options.direction =
        ctx.params().string("direction") == "normal" ? perturb::Direction::normal : perturb::Direction::any;
    options.seed = static_cast<std::uint64_t>(ctx.params().integer("seed"));
    if (options.sigma == 0) {
      ctx.info(fmt::format("{}: sigma 0, the mesh as it came", mesh->name));
      ctx.metric("rms_displacement", 0.0);
      ctx.metric("faces_turned", 0);
      ctx.metric("area", mesh->surface.area);
      ctx.out(kMeshOut, std::move(mesh));
      return;
    }
    perturb::Result r;
    try {
      r = perturb::perturb(mesh->surface, options);
    } catch (const std::invalid_argument& e) {
      throw NodeError(fmt::format("{}: {}", mesh->name, e.what()));
    }
    auto out = std::make_shared<Mesh>(*mesh);
    out->surface = std::move(r.surface);
    if (r.faces_turned > 0)
      ctx.warn(fmt::format("{}: {} of {} faces turned over by the noise (folds)", mesh->name, r.faces_turned,
                           out->surface.n_faces()));
    ctx.info(fmt::format("{}: {} vertices moved by {:.3f} mean edge lengths (rms), area {:.6g} -> {:.6g}", mesh->name,
                         out->surface.n_vertices(), r.rms_displacement, mesh->surface.area, out->surface.area));
    ctx.metric("rms_displacement", r.rms_displacement);
    ctx.metric("faces_turned", r.faces_turned);
    ctx.metric("area", out->surface.area);
    ctx.out(kMeshOut, std::shared_ptr<const Mesh>(std::move(out)));
  };
  return t;
}

}  // namespace isoring::nodes
