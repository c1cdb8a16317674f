// affinity: Features x2 -> Affinity, the candidate assignments and the spectral matching matrix.
#include "nodes/builtin.h"
#include "algorithms/matching/affinity.h"
#include "engine/context.h"
#include "nodes/scale.h"
#include "nodes/persisted.h"
#include "nodes/types.h"

namespace isoring::nodes {

using namespace engine;

namespace {

constexpr Input<Features> kSource{"source", "source features"};
constexpr Input<Features> kTarget{"target", "target features"};
constexpr Output<Affinity> kAffinity{"affinity", "candidates and the sparse symmetric matrix"};

}  // namespace

NodeType affinity_node_type() {
  NodeType t;
  t.name = "affinity";
  t.doc =
      "Candidate assignments and the affinity matrix: first order (eq. 5.4) on the diagonal, second order "
      "(eq. 5.7) off it; feature-to-feature distances come from each side's geodesics";
  t.inputs = {kSource, kTarget};
  t.outputs = {kAffinity};
  t.params = {
      choice_param("order", "double", {"first", "second", "double"},
                   "first: descriptor agreement only; second: geodesic consistency only; double: both (thesis)"),
      real_param("sd1", 0.1, "first-order tolerance on ring scores (eq. 5.4)", 0.0, std::nullopt, true),
      real_param("sd2", 0.05, "second-order tolerance: a length in `units` (absolute) or a fraction (distortion)", 0.0,
                 std::nullopt, true),
      choice_param("tolerance", "absolute", {"absolute", "distortion"},
                   "absolute: sd2 is a length (thesis); distortion: sd2 is a fraction of the two distances"),
      real_param("sd2_floor", 0.01, "distortion mode: the smallest second-order sigma, in `units`", 0.0),
      units_param(),
      int_param("candidates", 0, "0: all source x target pairs (thesis); k: the k most alike per feature, both ways",
                0),
      real_param("cutoff", 1e-3, "second-order terms below this are left out (sparsity)", 0.0, 1.0),
      real_param("memory_budget_mib", 4096,
                 "refused when the matrix could exceed this (candidates^2 x 12 bytes / 2, the worst case)", 1.0),
      choice_param("conflicts", "zero", {"zero", "literal"},
                   "pairs sharing a feature: 0 as in Leordeanu-Hebert, or the thesis's literal formula"),
  };
  t.metrics = {{"n_candidates", "candidate matches (source feature, target feature) the matrix is over"},
               {"affinity_nonzeros", "non-zero entries of the affinity matrix"},
               {"affinity_mib", "the matrix's size in MiB"}};
  t.run = [](NodeContext& ctx) {
    auto src = ctx.in(kSource);
    auto tgt = ctx.in(kTarget);
    if (src->vertices.empty() || tgt->vertices.empty())
      throw NodeError(fmt::format("no features to match ({} source, {} target); lower the descriptor radius",
                                  src->vertices.size(), tgt->vertices.size()));
    if (src->scores.cols() != tgt->scores.cols())
      throw NodeError(fmt::format("the source descriptor has {} rings and the target {}; they must agree",
                                  src->scores.cols(), tgt->scores.cols()));
    const auto& p = ctx.params();
    const Surface& ts = tgt->descriptor->geodesics->mesh->surface;
    affinity::Options o;
    const std::string order = p.string("order");
    o.order = p.choice<affinity::Order>(
        "order",
        {{"first", affinity::Order::first}, {"second", affinity::Order::second}, {"double", affinity::Order::both}});
    o.sd1 = p.real("sd1");
    o.tolerance = p.choice<affinity::Tolerance>(
        "tolerance", {{"absolute", affinity::Tolerance::absolute}, {"distortion", affinity::Tolerance::distortion}});
    // Lengths are scaled by the target's size; the two shapes are near-isometric.
    o.sd2 = o.tolerance == affinity::Tolerance::absolute ? to_absolute(p, "sd2", ts) : p.real("sd2");
    o.sd2_floor = to_absolute(p, "sd2_floor", ts);
    o.candidates_per_feature = static_cast<int>(p.integer("candidates"));
    o.cutoff = p.real("cutoff");
    o.literal_conflicts = p.choice<bool>("conflicts", {{"zero", false}, {"literal", true}});

    // Refuse before allocating: all pairs of hundreds of features is billions of entries.
    const auto [n_candidates, worst_mib] = affinity::estimate(src->vertices.size(), tgt->vertices.size(), o);
    if (o.order != affinity::Order::first && worst_mib > p.real("memory_budget_mib"))
      throw NodeError(fmt::format(
          "{} x {} features give up to {:.0f} candidates, a matrix of up to {:.0f} MiB, over "
          "memory_budget_mib = {:.0f}; cap the features (nms max_features) or use candidates: k",
          src->vertices.size(), tgt->vertices.size(), n_candidates, worst_mib, p.real("memory_budget_mib")));
    if (o.order != affinity::Order::first)
      ctx.check_memory(worst_mib, fmt::format("the affinity matrix of {} x {} features", src->vertices.size(),
                                              tgt->vertices.size()));
    Eigen::MatrixXd sd, td;
    if (o.order != affinity::Order::first) {
      sd = src->descriptor->geodesics->among(src->vertices);
      ctx.check_stop();
      td = tgt->descriptor->geodesics->among(tgt->vertices);
    }
    ctx.check_stop();
    auto result = affinity::build(src->scores, tgt->scores, sd, td, o);
    auto a = std::make_shared<Affinity>();
    a->source = src;
    a->target = tgt;
    a->candidates = std::move(result.candidates);
    a->matrix = std::move(result.matrix);
    a->order = order;
    a->source_distances = std::move(sd);
    a->target_distances = std::move(td);
    const double mib = affinity::matrix_bytes(a->matrix) / (1024.0 * 1024.0);
    ctx.info(fmt::format("{} x {} features, {} candidates, {} nonzeros ({:.1f} MiB)", src->vertices.size(),
                         tgt->vertices.size(), a->candidates.size(), a->matrix.nonZeros(), mib));
    ctx.metric("n_candidates", static_cast<int>(a->candidates.size()));
    ctx.metric("affinity_nonzeros", static_cast<long long>(a->matrix.nonZeros()));
    ctx.metric("affinity_mib", mib);
    ctx.out(kAffinity, std::move(a));
  };
  t.persistence = persisted::one_output<Affinity>(persisted::write_affinity, [](std::istream& in, const auto& inputs) {
    return persisted::read_affinity(in, persisted::input<Features>(inputs, 0), persisted::input<Features>(inputs, 1));
  });
  // Measured on the thesis grid (729 points, tosca5k cats): 3.2 GB of matrices, and slower to read back,
  // checksum and all, than to compute (docs/sweeps.md); kept only with --cache-all.
  t.persistence->by_default = false;
  return t;
}

}  // namespace isoring::nodes
