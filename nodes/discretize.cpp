// discretize: Scores -> Correspondences, one-to-one assignments from the eigenvector (thesis 5.3),
// optionally refined by integer projected fixed point (IPFP).
#include "nodes/builtin.h"
#include "algorithms/matching/assignment.h"
#include "algorithms/matching/consensus.h"
#include "algorithms/spectral/spectral.h"
#include "engine/context.h"
#include "engine/contract.h"
#include "nodes/persisted.h"
#include "nodes/types.h"

#include <cmath>

namespace isoring::nodes {

using namespace engine;

namespace {

constexpr Input<Scores> kScores{"scores", "the eigenvector over the candidates"};
constexpr Output<Correspondences> kCorrespondences{"correspondences", "matched source and target vertices"};
constexpr Output<Hypotheses> kHypotheses{"hypotheses",
                                         "the same matches as hypotheses for a zoomout node: each "
                                         "consensus group one (method consensus, groups > 1), else the "
                                         "one map"};

}  // namespace

NodeType discretize_node_type() {
  NodeType t;
  t.name = "discretize";
  t.version = 2;  // 2: with refine ipfp, method greedy projects greedily (it was ignored)
  t.doc =
      "One-to-one correspondences from the eigenvector: Hungarian (max sum of entries) or greedy "
      "(Leordeanu-Hebert); optional IPFP refinement of x^T M x";
  t.inputs = {kScores};
  t.outputs = {kCorrespondences, kHypotheses};
  t.params = {
      choice_param("method", "hungarian", {"hungarian", "greedy", "consensus"},
                   "hungarian or greedy: every feature matched one-to-one (thesis); consensus: the largest group of "
                   "candidates that agree geodesically, grown from the strongest eigenvector entries"),
      real_param("tolerance", 0.1, "consensus: mean relative distortion against the group that still agrees", 0.0,
                 std::nullopt, true),
      real_param("floor", 0.01,
                 "consensus: added to the distances in the relative distortion, over sqrt(target "
                 "area), so that near features are not held to a tolerance finer than the mesh",
                 0.0),
      int_param("seeds", 20, "consensus: strongest candidates tried as seeds", 1),
      int_param("groups", 1, "consensus: how many distinct groups to pass on as hypotheses (a refine node picks)", 1),
      choice_param("refine", "none", {"none", "ipfp"},
                   "ipfp: integer projected fixed point from the eigenvector, each step projected by `method` "
                   "(hungarian or greedy)"),
      int_param("ipfp_iterations", 50, "IPFP iteration cap", 1),
      real_param("min_score", 0.0, "drop matches whose eigenvector entry is below this fraction of the largest", 0.0,
                 1.0),
  };
  t.metrics = {{"ipfp_iterations", "refine: ipfp: iterations of the integer projected fixed point"},
               {"ipfp_score", "refine: ipfp: the affinity score of the assignment it reached"},
               {"consensus_size", "method: consensus: matches in the grown consensus"}};
  t.check = [](const ContractView& view) -> std::optional<ContractProblem> {
    const engine::Params* affinity = view.upstream("affinity");
    if (view.params().string("method") == "consensus" && affinity && affinity->string("order") == "first")
      return ContractProblem{"method",
                             "method consensus needs geodesic distances among the features, and the "
                             "affinity upstream has order first; use order second or double"};
    return std::nullopt;
  };
  t.run = [](NodeContext& ctx) {
    auto s = ctx.in(kScores);
    const Affinity& a = *s->affinity;
    const auto& p = ctx.params();
    const int rows = static_cast<int>(a.source->vertices.size()), cols = static_cast<int>(a.target->vertices.size());
    std::vector<assignment::Candidate> entries;
    entries.reserve(a.candidates.size());
    for (size_t k = 0; k < a.candidates.size(); ++k)
      entries.push_back({a.candidates[k].source, a.candidates[k].target, s->vector[static_cast<int>(k)]});

    enum class Method { hungarian, greedy, consensus };
    const auto method = p.choice<Method>(
        "method", {{"hungarian", Method::hungarian}, {"greedy", Method::greedy}, {"consensus", Method::consensus}});
    const bool ipfp = p.choice<bool>("refine", {{"none", false}, {"ipfp", true}});
    std::vector<int> row_to_col;
    if (method == Method::consensus) {
      if (a.source_distances.size() == 0)
        throw NodeError(
            "method consensus needs geodesic distances among the features: use affinity order second or double");
      consensus::Options o;
      o.tolerance = p.real("tolerance");
      o.seeds = static_cast<int>(p.integer("seeds"));
      o.floor = p.real("floor") * std::sqrt(a.target->descriptor->geodesics->mesh->surface.area);
      Eigen::VectorXd start = s->vector;
      if (ipfp) {
        // Seeds from the refined discrete solution, strongest first.
        spectral::IpfpOptions io;
        io.max_iterations = static_cast<int>(p.integer("ipfp_iterations"));
        auto r = spectral::ipfp(a.matrix, entries, rows, cols, s->vector, io);
        for (size_t k = 0; k < entries.size(); ++k)
          if (r.row_to_col[entries[k].row] == entries[k].col) start[static_cast<int>(k)] += 1.0;
        ctx.metric("ipfp_iterations", r.iterations);
      }
      auto r = consensus::grow(a.candidates, start, a.source_distances, a.target_distances, o);
      ctx.metric("consensus_size", static_cast<int>(r.chosen.size()));
      auto c = std::make_shared<Correspondences>();
      c->source = a.source->descriptor->geodesics->mesh;
      c->target = a.target->descriptor->geodesics->mesh;
      const int groups = std::min<int>(static_cast<int>(p.integer("groups")), static_cast<int>(r.groups.size()));
      for (int g = 0; g < groups; ++g)
        for (int k : r.groups[g]) {
          const auto& cand = a.candidates[k];
          c->matches.push_back(
              {a.source->vertices[cand.source], a.target->vertices[cand.target], s->vector[static_cast<int>(k)]});
          if (groups > 1) c->group.push_back(g);
        }
      ctx.out(kHypotheses, hypotheses_of(*c));
      ctx.out(kCorrespondences, std::move(c));
      return;
    } else if (ipfp) {
      spectral::IpfpOptions o;
      o.max_iterations = static_cast<int>(p.integer("ipfp_iterations"));
      o.greedy_projection = method == Method::greedy;
      auto r = spectral::ipfp(a.matrix, entries, rows, cols, s->vector, o);
      row_to_col = std::move(r.row_to_col);
      ctx.metric("ipfp_iterations", r.iterations);
      ctx.metric("ipfp_score", r.score);
    } else {
      auto r = method == Method::greedy ? assignment::greedy(rows, cols, entries)
                                        : assignment::solve_max_sparse(rows, cols, entries);
      row_to_col = std::move(r.row_to_col);
    }
    // The eigenvector entry of each chosen candidate is its score.
    std::vector<double> entry_of(static_cast<size_t>(rows) * cols, 0.0);
    for (const auto& e : entries) entry_of[static_cast<size_t>(e.row) * cols + e.col] = e.weight;
    const double top = s->vector.size() ? s->vector.maxCoeff() : 0.0;
    auto c = std::make_shared<Correspondences>();
    c->source = a.source->descriptor->geodesics->mesh;
    c->target = a.target->descriptor->geodesics->mesh;
    for (int i = 0; i < rows; ++i) {
      const int j = row_to_col[i];
      if (j < 0) continue;
      const double score = entry_of[static_cast<size_t>(i) * cols + j];
      if (score < p.real("min_score") * top) continue;
      c->matches.push_back({a.source->vertices[i], a.target->vertices[j], score});
    }
    ctx.out(kHypotheses, hypotheses_of(*c));
    ctx.out(kCorrespondences, std::move(c));
  };
  t.persistence = persisted::map_and_hypotheses([](const std::vector<Value>& inputs) {
    const Affinity& a = *persisted::input<Scores>(inputs, 0)->affinity;
    return std::pair{a.source->descriptor->geodesics->mesh, a.target->descriptor->geodesics->mesh};
  });
  return t;
}

}  // namespace isoring::nodes
