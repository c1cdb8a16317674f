// nms: Descriptor -> Features, the local maxima of the base-ring score (thesis 4.4, Algorithm 1).
#include "nodes/builtin.h"
#include "algorithms/descriptor/nms.h"
#include "engine/context.h"
#include "nodes/persisted.h"
#include "nodes/types.h"

namespace isoring::nodes {

using namespace engine;

namespace {

constexpr Input<Descriptor> kDescriptor{"descriptor", "the vicinity area descriptor"};
constexpr Output<Features> kFeatures{"features", "feature vertices and their ring scores, by decreasing score"};

}  // namespace

NodeType nms_node_type() {
  NodeType t;
  t.name = "nms";
  t.doc = "Non-maximum suppression of the base-ring score over geodesic vicinities, with the exclusion step";
  t.inputs = {kDescriptor};
  t.outputs = {kFeatures};
  t.params = {
      real_param("radius_factor", 1.0, "suppression radius as a multiple of the descriptor's base radius", 0.0,
                 std::nullopt, true),
      int_param("max_features", 0,
                "keep at most this many, spread out: the best scoring, then the farthest from those kept (0: all)", 0),
  };
  t.metrics = {{"n_features", "features kept"}};
  t.run = [](NodeContext& ctx) {
    auto d = ctx.in(kDescriptor);
    const auto& balls = d->geodesics->balls;
    nms::Options options;
    options.radius = d->radii.back() * ctx.params().real("radius_factor");
    options.max_features = static_cast<int>(ctx.params().integer("max_features"));
    if (balls.radius < options.radius * (1 - 1e-9))
      throw NodeError(
          fmt::format("the suppression radius {:.6g} exceeds the geodesics' vicinity radius {:.6g}; "
                      "lower radius_factor or raise the geodesic radius",
                      options.radius, balls.radius));
    auto f = std::make_shared<Features>();
    f->descriptor = d;
    const std::vector<int> rows =
        nms::suppress(d->scores.col(d->scores.cols() - 1), balls, options, d->geodesics->mesh->surface.positions);
    f->scores.resize(static_cast<int>(rows.size()), d->scores.cols());
    for (size_t i = 0; i < rows.size(); ++i) {
      f->vertices.push_back(balls.centre(rows[i]));
      f->scores.row(static_cast<int>(i)) = d->scores.row(rows[i]);
    }
    ctx.info(fmt::format("{}: {} features", d->geodesics->mesh->name, f->vertices.size()));
    ctx.metric("n_features", static_cast<int>(f->vertices.size()));
    ctx.out(kFeatures, std::move(f));
  };
  t.persistence = persisted::one_output<Features>(persisted::write_features, [](std::istream& in, const auto& inputs) {
    return persisted::read_features(in, persisted::input<Descriptor>(inputs, 0));
  });
  return t;
}

}  // namespace isoring::nodes
