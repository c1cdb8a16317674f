// A complete node type in one file: `scale` multiplies a mesh's coordinates by a factor.
// It is the example of docs/adding-a-node.md; tests/test_pipeline.cpp uses it to check scale invariance.
#include "engine/context.h"  // NodeContext, NodeType, Input<T>, Output<T>, params, ISORING_REGISTER_NODE
#include "nodes/types.h"     // the port types: Mesh, Geodesics, ...

namespace isoring::examples {

// The algorithm is a plain function that a test can call without the engine.
Mesh scaled(const Mesh& mesh, double factor) {
  Mesh out = mesh;  // keeps name, path and original indices
  std::vector<Vec3> positions = mesh.surface.positions;
  for (Vec3& p : positions) p *= factor;
  out.surface = Surface::build(std::move(positions), mesh.surface.faces);
  return out;
}

namespace {

// Each port is declared once, with its name, type and doc; the node type lists it and the run function
// reads or writes through it.
constexpr engine::Input<Mesh> kMeshIn{"mesh", "the mesh to scale"};
constexpr engine::Output<Mesh> kMeshOut{"mesh", "the scaled mesh, same vertices and faces"};

engine::NodeType scale_node_type() {
  engine::NodeType t;
  t.name = "scale";
  t.doc = "Multiplies a mesh's coordinates by a factor (the example node of docs/adding-a-node.md)";
  t.inputs = {kMeshIn};
  t.outputs = {kMeshOut};
  t.params = {engine::real_param("factor", 1.0, "scale factor", 0.0, std::nullopt, /*min_exclusive=*/true)};
  t.run = [](engine::NodeContext& ctx) {
    auto mesh = ctx.in(kMeshIn);
    ctx.out(kMeshOut, std::make_shared<Mesh>(scaled(*mesh, ctx.params().real("factor"))));
  };
  return t;
}

}  // namespace

ISORING_REGISTER_NODE(scale_node_type)

}  // namespace isoring::examples
