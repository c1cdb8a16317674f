// alternatives: two Correspondences -> Hypotheses, the two maps, for a node that chooses among maps
// (zoomout keeps the one that fits best).
#include "nodes/builtin.h"
#include "engine/context.h"
#include "nodes/types.h"

namespace isoring::nodes {

using namespace engine;

namespace {

constexpr Input<Correspondences> kFirst{"first", "hypothesis 0"};
constexpr Input<Correspondences> kSecond{"second", "hypothesis 1"};
constexpr Output<Hypotheses> kHypotheses{"hypotheses", "both maps, the first preferred"};

}  // namespace

NodeType alternatives_node_type() {
  NodeType t;
  t.name = "alternatives";
  t.doc =
      "Passes two maps between the same meshes on as hypotheses for a zoomout node to choose from; the first "
      "one's source vertices are the ones zoomout places";
  t.inputs = {kFirst, kSecond};
  t.outputs = {kHypotheses};
  t.run = [](NodeContext& ctx) {
    auto a = ctx.in(kFirst);
    auto b = ctx.in(kSecond);
    if (a->source != b->source || a->target != b->target)
      throw NodeError("the two maps must be between the same source and target meshes");
    if (!a->group.empty() || !b->group.empty())
      throw NodeError("an input already holds hypotheses (consensus groups); pass single maps");
    auto out = std::make_shared<Hypotheses>();
    out->source = a->source;
    out->target = a->target;
    out->maps = {a->matches, b->matches};
    ctx.info(fmt::format("{} and {} matches as two hypotheses", a->matches.size(), b->matches.size()));
    ctx.out(kHypotheses, std::move(out));
  };
  return t;
}

}  // namespace isoring::nodes
