// alternatives: two Correspondences -> Hypotheses, the two maps, for a node that chooses among maps
// (zoomout keeps the one that fits best).
#include "nodes/builtin.h"
#include "engine/context.h"
#include "nodes/types.h"

namespace isoring::nodes {

using namespace engine;

NodeType alternatives_node_type() {
  NodeType t;
  t.name = "alternatives";
  t.doc = "Passes two maps between the same meshes on as hypotheses for a zoomout node to choose from; the first "
          "one's source vertices are the ones zoomout places";
  t.inputs = {port<Correspondences>("first", "hypothesis 0"), port<Correspondences>("second", "hypothesis 1")};
  t.outputs = {port<Hypotheses>("correspondences", "both maps, the first preferred")};
  t.run = [](NodeContext& ctx) {
    auto a = ctx.in<Correspondences>("first");
    auto b = ctx.in<Correspondences>("second");
    if (a->source != b->source || a->target != b->target)
      throw NodeError("the two maps must be between the same source and target meshes");
    if (!a->group.empty() || !b->group.empty())
      throw NodeError("an input already holds hypotheses (consensus groups); pass single maps");
    auto out = std::make_shared<Hypotheses>();
    out->source = a->source;
    out->target = a->target;
    out->maps = {a->matches, b->matches};
    ctx.info(fmt::format("{} and {} matches as two hypotheses", a->matches.size(), b->matches.size()));
    ctx.out<Hypotheses>("correspondences", std::move(out));
  };
  return t;
}

}  // namespace isoring::nodes
