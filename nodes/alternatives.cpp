// alternatives: two Correspondences -> one, labelled as two hypotheses (group 0 and 1), for a node that
// chooses among maps (zoomout keeps the one that fits best).
#include "nodes/builtin.h"
#include "engine/context.h"
#include "nodes/types.h"

namespace isoring::nodes {

using namespace engine;

NodeType alternatives_node_type() {
  NodeType t;
  t.name = "alternatives";
  t.doc = "Passes two maps between the same meshes on as hypotheses (group labels 0 and 1) for a zoomout node to choose "
          "from; the first one's source vertices are the ones zoomout places";
  t.inputs = {port<Correspondences>("first", "hypothesis 0"), port<Correspondences>("second", "hypothesis 1")};
  t.outputs = {port<Correspondences>("correspondences", "both maps, labelled")};
  t.run = [](NodeContext& ctx) {
    auto a = ctx.in<Correspondences>("first");
    auto b = ctx.in<Correspondences>("second");
    if (a->source != b->source || a->target != b->target)
      throw NodeError("the two maps must be between the same source and target meshes");
    if (!a->group.empty() || !b->group.empty())
      throw NodeError("an input already holds hypotheses (group labels); pass single maps");
    auto out = std::make_shared<Correspondences>();
    out->source = a->source;
    out->target = a->target;
    const Correspondences* maps[2] = {a.get(), b.get()};
    for (int h = 0; h < 2; ++h)
      for (const Match& m : maps[h]->matches) {
        out->matches.push_back(m);
        out->group.push_back(h);
      }
    ctx.info(fmt::format("{} and {} matches as two hypotheses", a->matches.size(), b->matches.size()));
    ctx.out<Correspondences>("correspondences", std::move(out));
  };
  return t;
}

}  // namespace isoring::nodes
