// decimate: quadric edge collapse to a target vertex count, keeping the map to the file's vertices.
#include "nodes/builtin.h"

#include "algorithms/geometry/decimate.h"
#include "algorithms/io/mesh_io.h"
#include "engine/context.h"
#include "engine/contract.h"
#include "nodes/persisted.h"

#include <algorithm>
#include <chrono>
#include <stdexcept>

namespace isoring::nodes {

using namespace engine;

namespace {

struct DecimatedMesh {
  std::shared_ptr<const Mesh> mesh;  // the input itself when nothing was to be removed
  int refused_faces = 0;
};

// Decimates `mesh` keeping name and path. original_index is composed with the input's own, so it
// always indexes the file; original_surface is the input's, or the input surface itself (shared, not
// copied) when the input was not decimated. Throws what decimate::decimate throws.
DecimatedMesh decimate_mesh(const std::shared_ptr<const Mesh>& mesh, const decimate::Options& options) {
  decimate::Result r = decimate::decimate(mesh->surface, options);
  // Nothing removed (small enough, or no legal collapse): the input is the better answer, unreoriented.
  if (r.surface.n_vertices() == mesh->surface.n_vertices()) return {mesh, r.refused_faces};
  auto out = std::make_shared<Mesh>();
  out->name = mesh->name;
  out->path = mesh->path;
  out->original_index = std::move(r.original_index);
  if (!mesh->original_index.empty())
    for (int& i : out->original_index) i = mesh->original_index[i];
  // Aliasing: shares the input Mesh's surface instead of copying it.
  out->original_surface =
      mesh->original_surface ? mesh->original_surface : std::shared_ptr<const Surface>(mesh, &mesh->surface);
  out->surface = std::move(r.surface);
  const mesh_io::Topology topo = mesh_io::analyze(out->surface);
  out->components = topo.components;
  out->boundary_loops = topo.boundary_loops;
  out->inconsistent_edges = topo.inconsistent_edges;
  return {std::move(out), r.refused_faces};
}

constexpr Input<Mesh> kMeshIn{"mesh", "the mesh to simplify"};
constexpr Output<Mesh> kMeshOut{"mesh", "the decimated mesh, consistently oriented; the input itself if small enough"};

}  // namespace

NodeType decimate_node_type() {
  NodeType t;
  t.name = "decimate";
  t.doc =
      "Quadric edge collapse (OpenMesh Decimater) to a vertex count; kept vertices stay where they were and map "
      "back to the file's vertices (original_index), so ground truth still applies";
  t.inputs = {kMeshIn};
  t.outputs = {kMeshOut};
  t.params = {
      int_param("vertices", 6000,
                "vertices to keep (6000 is the thesis's scale); a smaller mesh passes unchanged; "
                "0: use ratio",
                0.0),
      real_param("ratio", 1.0, "fraction of the vertices to keep, used when vertices is 0 (1: unchanged)", 0.0, 1.0,
                 /*min_exclusive=*/true),
  };
  t.metrics = {{"vertices", "vertices after decimation"},
               {"faces", "faces after decimation"},
               {"refused_faces", "collapses refused because they would have folded or degenerated a face"}};
  t.check = [](const ContractView& view) -> std::optional<ContractProblem> {
    const std::int64_t vertices = view.params().integer("vertices");
    if (vertices > 0 && vertices < 4)
      return ContractProblem{"vertices", fmt::format("param vertices = {} is below 4, the smallest closed mesh; give 0 "
                                                     "to use ratio",
                                                     vertices)};
    return std::nullopt;
  };
  t.run = [](NodeContext& ctx) {
    auto mesh = ctx.in(kMeshIn);
    const std::int64_t vertices = ctx.params().integer("vertices");
    decimate::Options options;
    options.target_vertices = static_cast<int>(std::min<std::int64_t>(vertices, mesh->surface.n_vertices()));
    options.ratio = ctx.params().real("ratio");
    const int before = mesh->surface.n_vertices();
    const auto start = std::chrono::steady_clock::now();
    DecimatedMesh d;
    int target = 0;
    try {
      target = decimate::resolve_target(before, options);
      d = decimate_mesh(mesh, options);
    } catch (const std::invalid_argument& e) {
      throw NodeError(fmt::format("{}: {}", mesh->name, e.what()));
    } catch (const std::runtime_error& e) {  // more than 1% non-manifold faces
      throw NodeError(fmt::format("{}: {}", mesh->name, e.what()));
    }
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    const int after = d.mesh->surface.n_vertices();
    if (d.refused_faces > 0)
      ctx.warn(fmt::format("{}: {} non-manifold faces left out before decimating", mesh->name, d.refused_faces));
    if (after > target)
      ctx.warn(fmt::format("{}: no legal collapse left at {} vertices (asked for {})", mesh->name, after, target));
    if (d.mesh == mesh)
      ctx.info(fmt::format("{}: {} vertices, nothing to decimate", mesh->name, before));
    else
      ctx.info(fmt::format("{}: {} -> {} vertices, {} faces, area {:.6g} -> {:.6g}, {:.2f} s", mesh->name, before,
                           after, d.mesh->surface.n_faces(), mesh->surface.area, d.mesh->surface.area, seconds));
    ctx.metric("vertices", after);
    ctx.metric("faces", d.mesh->surface.n_faces());
    ctx.metric("refused_faces", d.refused_faces);
    ctx.out(kMeshOut, std::move(d.mesh));
  };
  t.persistence = persisted::one_output<Mesh>(persisted::write_decimated, [](std::istream& in, const auto& inputs) {
    return persisted::read_decimated(in, persisted::input<Mesh>(inputs, 0));
  });
  return t;
}

}  // namespace isoring::nodes
