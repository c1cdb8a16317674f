// landmarks: the error nodes' landmark fields and the geodesic diameter of a mesh, made as soon as its
// geodesics are. An error node makes them itself when it first needs them, after the map it scores,
// so they lengthen the run by their time; made here, apart from the map's chain, the scheduler runs
// them while a core would otherwise wait (its priority is that of a node near the end of the graph).
#include "nodes/builtin.h"
#include "engine/context.h"
#include "nodes/types.h"

namespace isoring::nodes {

using namespace engine;

namespace {

constexpr Input<Geodesics> kGeodesicsIn{"geodesics", "the geodesics the error nodes will score on (the target's)"};
constexpr Output<Geodesics> kGeodesicsOut{"geodesics", "the same geodesics, their landmark fields and diameter made"};

}  // namespace

NodeType landmarks_node_type() {
  NodeType t;
  t.name = "landmarks";
  t.doc =
      "Makes the landmark geodesic fields and the diameter that error nodes bound and scale errors by, as soon as the "
      "geodesics are ready rather than after the map (in time a core would wait), and passes the geodesics on; "
      "results are the same without it";
  t.inputs = {kGeodesicsIn};
  t.outputs = {kGeodesicsOut};
  t.params = {string_param("truth", "",
                           "the error nodes' direct ground truth, as they are given it: empty, they measure no "
                           "errors and no fields are made (the diameter still is)")};
  t.run = [](NodeContext& ctx) {
    auto g = ctx.in(kGeodesicsIn);
    g->diameter();
    if (!ctx.params().string("truth").empty()) g->landmarks();
    ctx.out(kGeodesicsOut, std::move(g));
  };
  return t;
}

}  // namespace isoring::nodes
