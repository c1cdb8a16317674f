// load: a mesh file (OFF, PLY, OBJ) or a procedural shape ("builtin:NAME") -> Mesh.
#include "nodes/load.h"

#include "nodes/builtin.h"
#include "algorithms/io/mesh_io.h"
#include "algorithms/geometry/outward_orientation.h"
#include "algorithms/geometry/procedural.h"
#include "engine/context.h"
#include "engine/contract.h"
#include <filesystem>
#include <fstream>

namespace isoring::nodes {

using namespace engine;

std::shared_ptr<Mesh> load_mesh(const std::string& path, NodeContext* ctx) {
  auto mesh = std::make_shared<Mesh>();
  mesh->path = path;
  if (path.rfind("builtin:", 0) == 0) {
    mesh->name = path.substr(8);
    try {
      mesh->surface = procedural::builtin(mesh->name);
    } catch (const std::invalid_argument& e) {
      throw NodeError(e.what());
    }
  } else {
    mesh_io::RawMesh raw;
    try {
      raw = mesh_io::read_mesh(path);
    } catch (const mesh_io::MeshError& e) {
      throw NodeError(e.what());
    }
    for (const auto& w : raw.warnings)
      if (ctx) ctx->warn(path + ": " + w);
    mesh->name = std::filesystem::path(path).stem().string();
    // Left and right are told apart by the faces' turning sense: make it consistent, and outward.
    const auto oriented = outward_orientation::orient(raw.positions, raw.faces);
    if (oriented.flipped > 0 && ctx)
      ctx->warn(
          fmt::format("{}: {} of {} faces re-oriented (made to agree with their neighbours, each of the {} parts "
                      "outward by signed volume)",
                      path, oriented.flipped, raw.faces.size(), oriented.components));
    mesh->surface = Surface::build(std::move(raw.positions), std::move(raw.faces));
  }
  const mesh_io::Topology topo = mesh_io::analyze(mesh->surface);
  mesh->components = topo.components;
  mesh->boundary_loops = topo.boundary_loops;
  mesh->inconsistent_edges = topo.inconsistent_edges;
  if (ctx) {
    if (topo.components > 1)
      ctx->warn(fmt::format("{}: {} components; geodesics do not cross between them", path, topo.components));
    // Said at load, before the geodesics: a soup makes every later node's answer meaningless.
    if (topo.components > 100 && topo.components * 4 > mesh->surface.n_faces())
      ctx->warn(
          fmt::format("{}: {} components for {} faces looks like a triangle soup (faces sharing no vertices); "
                      "weld its duplicate vertices: the laplacian node refuses a mesh with as many components "
                      "as eigenpairs",
                      path, topo.components, mesh->surface.n_faces()));
    if (topo.boundary_loops > 0) ctx->warn(fmt::format("{}: {} boundary loops", path, topo.boundary_loops));
    if (topo.nonmanifold_edges > 0) ctx->warn(fmt::format("{}: {} non-manifold edges", path, topo.nonmanifold_edges));
    if (topo.inconsistent_edges > 0)
      ctx->warn(
          fmt::format("{}: {} edges where faces disagree on orientation even after re-orienting (a "
                      "non-orientable part): left cannot be told from right",
                      path, topo.inconsistent_edges));
    if (topo.isolated_vertices > 0)
      ctx->warn(fmt::format("{}: {} vertices in no face (kept, unreachable)", path, topo.isolated_vertices));
  }
  return mesh;
}

namespace {

// What loading a file costs, from its size: measured peaks were about 7 to 10 times a text mesh (OFF,
// ASCII PLY, OBJ: the text, its lines and the surface's arrays) and 15 times a binary PLY.
double load_estimate_mib(const std::string& path) {
  std::error_code ec;
  if (path.rfind("builtin:", 0) == 0 || !std::filesystem::is_regular_file(path, ec)) return 0;
  const double bytes = static_cast<double>(std::filesystem::file_size(path, ec));
  if (ec) return 0;
  std::ifstream in(path, std::ios::binary);
  std::string head(256, '\0');
  in.read(head.data(), static_cast<std::streamsize>(head.size()));
  const bool binary = head.find("format binary") != std::string::npos || head.find("BINARY") != std::string::npos;
  return bytes * (binary ? 16 : 10) / (1024.0 * 1024.0);
}

constexpr Output<Mesh> kMesh{"mesh", "the mesh, validated"};

}  // namespace

NodeType load_node_type() {
  NodeType t;
  t.name = "load";
  t.doc =
      "Reads a triangle mesh (OFF, PLY ascii/binary, OBJ) keeping the file's vertices and order, or makes a "
      "procedural one from builtin:NAME (creature, creature-bent, creature-fine, creature-fine-bent)";
  t.outputs = {kMesh};
  t.params = {string_param("path", "", "mesh file, relative to the working directory, or builtin:NAME")};
  // Before any node runs: a missing mesh is named at once, not after the other half of the graph ran.
  t.params[0].check_input = [](const std::string& path) -> std::string {
    std::error_code ec;
    if (path.empty() || path.rfind("builtin:", 0) == 0 ||
        std::filesystem::exists(std::filesystem::symlink_status(path, ec)))
      return "";
    return "no such file \"" + path + "\"";
  };
  t.metrics = {{"vertices", "vertices of the mesh"},
               {"faces", "faces of the mesh"},
               {"area", "surface area, in mesh units squared"}};
  t.check = [](const ContractView& view) -> std::optional<ContractProblem> {
    if (view.params().string("path").empty())
      return ContractProblem{"path", "param path is empty: give a mesh file or builtin:NAME"};
    return std::nullopt;
  };
  t.run = [](NodeContext& ctx) {
    const std::string& path = ctx.params().string("path");
    ctx.check_memory(load_estimate_mib(path), path + " (an estimate from the file's size)");
    auto mesh = load_mesh(path, &ctx);
    const Surface& s = mesh->surface;
    ctx.info(fmt::format("{}: {} vertices, {} faces, {} components, {} boundary loops, area {:.6g}, mean edge {:.4g}",
                         mesh->name, s.n_vertices(), s.n_faces(), mesh->components, mesh->boundary_loops, s.area,
                         s.mean_edge_length));
    ctx.metric("vertices", s.n_vertices());
    ctx.metric("faces", s.n_faces());
    ctx.metric("area", s.area);
    ctx.out(kMesh, std::move(mesh));
  };
  return t;
}

}  // namespace isoring::nodes
