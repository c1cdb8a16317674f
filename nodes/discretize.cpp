// discretize: Scores -> Correspondences, one-to-one assignments from the eigenvector (thesis 5.3),
// optionally refined by integer projected fixed point (IPFP).
#include "algorithms/assignment.h"
#include "algorithms/spectral.h"
#include "engine/context.h"
#include "nodes/types.h"

namespace isoring::nodes {

using namespace engine;

namespace {

NodeType discretize_node_type() {
  NodeType t;
  t.name = "discretize";
  t.doc = "One-to-one correspondences from the eigenvector: Hungarian (max sum of entries) or greedy "
          "(Leordeanu-Hebert); optional IPFP refinement of x^T M x";
  t.inputs = {port<Scores>("scores", "the eigenvector over the candidates")};
  t.outputs = {port<Correspondences>("correspondences", "matched source and target vertices")};
  t.params = {
      choice_param("method", "hungarian", {"hungarian", "greedy"}, "how the eigenvector is made one-to-one"),
      choice_param("refine", "none", {"none", "ipfp"}, "ipfp: integer projected fixed point from the eigenvector"),
      int_param("ipfp_iterations", 50, "IPFP iteration cap", 1),
      real_param("min_score", 0.0, "drop matches whose eigenvector entry is below this fraction of the largest", 0.0,
                 1.0),
  };
  t.run = [](NodeContext& ctx) {
    auto s = ctx.in<Scores>("scores");
    const Affinity& a = *s->affinity;
    const auto& p = ctx.params();
    const int rows = static_cast<int>(a.source->vertices.size()), cols = static_cast<int>(a.target->vertices.size());
    std::vector<assignment::Candidate> entries;
    entries.reserve(a.candidates.size());
    for (size_t k = 0; k < a.candidates.size(); ++k)
      entries.push_back({a.candidates[k].source, a.candidates[k].target, s->vector[static_cast<int>(k)]});

    std::vector<int> row_to_col;
    if (p.string("refine") == "ipfp") {
      spectral::IpfpOptions o;
      o.max_iterations = static_cast<int>(p.integer("ipfp_iterations"));
      auto r = spectral::ipfp(a.matrix, entries, rows, cols, s->vector, o);
      row_to_col = std::move(r.row_to_col);
      ctx.metric("ipfp_iterations", r.iterations);
      ctx.metric("ipfp_score", r.score);
    } else {
      auto r = p.string("method") == "greedy" ? assignment::greedy(rows, cols, entries)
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
    ctx.out<Correspondences>("correspondences", std::move(c));
  };
  return t;
}

}  // namespace

ISORING_REGISTER_NODE(discretize_node_type)

}  // namespace isoring::nodes
