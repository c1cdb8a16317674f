// The nodes that gather maps as hypotheses for a node that chooses among them (zoomout keeps the one
// that fits best):
//   alternatives: two Correspondences -> Hypotheses, the two maps;
//   join: two Hypotheses -> Hypotheses, the first's maps then the second's (the paper graph's two
//   feature radii).
#include "nodes/builtin.h"
#include "engine/context.h"
#include "nodes/types.h"

namespace isoring::nodes {

using namespace engine;

namespace {

constexpr Input<Correspondences> kFirst{"first", "hypothesis 0"};
constexpr Input<Correspondences> kSecond{"second", "hypothesis 1"};
constexpr Output<Hypotheses> kHypotheses{"hypotheses", "both maps, the first preferred"};

constexpr Input<Hypotheses> kFirstSet{"first", "hypotheses kept first (a zoomout node places the first map's sources)"};
constexpr Input<Hypotheses> kSecondSet{"second", "hypotheses added after them"};
constexpr Output<Hypotheses> kJoined{"hypotheses", "the first's maps, then the second's"};

// Hypotheses of one zoomout node are maps between one pair of meshes.
template <class A, class B>
void require_same_meshes(const A& a, const B& b, const char* what) {
  if (a.source != b.source || a.target != b.target)
    throw NodeError(fmt::format("the two {} must be between the same source and target meshes", what));
}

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
    require_same_meshes(*a, *b, "maps");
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

NodeType join_node_type() {
  NodeType t;
  t.name = "join";
  t.doc =
      "Joins two sets of hypotheses between the same meshes, the first's maps first, for a zoomout node to choose "
      "from (starts from two matchings, such as two feature radii)";
  t.inputs = {kFirstSet, kSecondSet};
  t.outputs = {kJoined};
  t.run = [](NodeContext& ctx) {
    auto a = ctx.in(kFirstSet);
    auto b = ctx.in(kSecondSet);
    require_same_meshes(*a, *b, "sets of hypotheses");
    auto out = std::make_shared<Hypotheses>(*a);
    out->maps.insert(out->maps.end(), b->maps.begin(), b->maps.end());
    ctx.info(fmt::format("{} and {} hypotheses joined", a->maps.size(), b->maps.size()));
    ctx.out(kJoined, std::move(out));
  };
  return t;
}

}  // namespace isoring::nodes
