// A node type of one's own, wired into a graph next to the built-in ones, through the public API.
// `translate` moves a mesh by a vector; the graph computes the vicinity area descriptor of a mesh and of
// its translated copy, and the program checks that the two agree, as a rigid motion must leave them.
// Usage: example_custom_node_in_graph      (exit 0 when the descriptors agree)
#include <isoring/isoring.h>

#include "engine/context.h"  // NodeContext, Input<T>, Output<T>, params: what a node type's definition needs

#include <cmath>
#include <iostream>

namespace {

constexpr isoring::engine::Input<isoring::Mesh> kMeshIn{"mesh", "the mesh to move"};
constexpr isoring::engine::Output<isoring::Mesh> kMeshOut{"mesh", "the moved mesh, same vertices and faces"};

isoring::engine::NodeType translate_node_type() {
  using namespace isoring;
  engine::NodeType t;
  t.name = "translate";
  t.doc = "Moves a mesh by (dx, dy, dz)";
  t.inputs = {kMeshIn};
  t.outputs = {kMeshOut};
  t.params = {engine::real_param("dx", 0.0, "x offset"), engine::real_param("dy", 0.0, "y offset"),
              engine::real_param("dz", 0.0, "z offset")};
  t.run = [](engine::NodeContext& ctx) {
    auto mesh = ctx.in(kMeshIn);
    const Vec3 offset(ctx.params().real("dx"), ctx.params().real("dy"), ctx.params().real("dz"));
    auto out = std::make_shared<Mesh>(*mesh);  // keeps name, path and the map to the file
    std::vector<Vec3> positions = mesh->surface.positions;
    for (Vec3& p : positions) p += offset;
    out->surface = Surface::build(std::move(positions), mesh->surface.faces);
    ctx.out(kMeshOut, std::move(out));
  };
  return t;
}

const char* kGraph = R"(graph: translated
nodes:
  mesh:   {type: load, params: {path: builtin:creature}}
  moved:  {type: translate, in: {mesh: mesh.mesh}, params: {dx: 10, dy: -3, dz: 0.5}}
  geo_a:  {type: geodesic, in: {mesh: mesh.mesh}, params: {radius: 0.08}}
  geo_b:  {type: geodesic, in: {mesh: moved.mesh}, params: {radius: 0.08}}
  desc_a: {type: descriptor, in: {geodesics: geo_a.geodesics}, params: {radius: 0.06, rings: 4}}
  desc_b: {type: descriptor, in: {geodesics: geo_b.geodesics}, params: {radius: 0.06, rings: 4}}
)";

}  // namespace

int main() {
  try {
    // The built-in types plus ours, in a registry of our own: only graphs loaded against it see it.
    isoring::engine::Registry registry = isoring::builtin_registry();
    registry.add(translate_node_type());
    const auto experiment = isoring::Experiment::from_text(kGraph, "translated.yaml", {}, registry);
    const isoring::Result result = experiment.run();
    if (!result.ok()) {
      std::cerr << "example: " << result.error() << "\n";
      return 1;
    }
    const auto a = result.output<isoring::Descriptor>("desc_a", "descriptor");
    const auto b = result.output<isoring::Descriptor>("desc_b", "descriptor");
    const double difference = (a->scores - b->scores).cwiseAbs().maxCoeff();
    std::cout << "descriptor of " << a->scores.rows() << " vertices x " << a->scores.cols()
              << " rings; largest difference after translating: " << difference << "\n";
    // Geodesics are measured in floating point from moved coordinates: equal up to rounding.
    return difference <= 1e-6 ? 0 : 1;
  } catch (const std::exception& e) {
    std::cerr << e.what() << "\n";
    return 1;
  }
}
