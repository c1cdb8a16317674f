// spectral: Affinity -> Scores, the principal eigenvector of the affinity matrix (thesis 3.3, 5.3).
#include "nodes/builtin.h"
#include "algorithms/spectral/spectral.h"
#include "engine/context.h"
#include "engine/contract.h"
#include "nodes/persisted.h"
#include "nodes/types.h"

namespace isoring::nodes {

using namespace engine;

namespace {

bool is_diagonal(const Eigen::SparseMatrix<double>& m) {
  for (int k = 0; k < m.outerSize(); ++k)
    for (Eigen::SparseMatrix<double>::InnerIterator it(m, k); it; ++it)
      if (it.row() != it.col()) return false;
  return true;
}

constexpr Input<Affinity> kAffinity{"affinity", "the affinity matrix"};
constexpr Output<Scores> kScores{"scores", "one non-negative entry per candidate"};

}  // namespace

NodeType spectral_node_type() {
  NodeType t;
  t.name = "spectral";
  t.doc = "Principal eigenvector of the affinity matrix, by power iteration (thesis) or Lanczos (Spectra)";
  t.inputs = {kAffinity};
  t.outputs = {kScores};
  t.params = {
      choice_param("solver", "power", {"power", "lanczos"}, "power iteration, or Spectra's Lanczos solver"),
      int_param("max_iterations", 1000, "iteration cap", 1),
      real_param("tolerance", 1e-10, "convergence: relative change of the unit vector", 0.0, 1.0, true),
  };
  t.metrics = {{"eigen_iterations", "iterations of the eigen solver"},
               {"eigen_residual", "the leading eigenvector's residual"}};
  t.check = [](const ContractView& view) -> std::optional<ContractProblem> {
    if (view.params().string("solver") == "lanczos" && !spectral::lanczos_available())
      return ContractProblem{"solver", "solver lanczos needs Spectra, and this build has none; use solver: power"};
    return std::nullopt;
  };
  t.run = [](NodeContext& ctx) {
    auto a = ctx.in(kAffinity);
    auto s = std::make_shared<Scores>();
    s->affinity = a;
    if (is_diagonal(a->matrix)) {
      // First order alone: the relaxed problem's eigenvector is a single spike, so the linear assignment
      // of eq. 5.6 scores each candidate by its own affinity instead.
      s->vector = a->matrix.diagonal();
      if (s->vector.norm() > 0) s->vector.normalize();
      s->eigenvalue = a->matrix.diagonal().maxCoeff();
      ctx.info("diagonal affinity (first order only): candidates scored by their first-order affinity");
    } else {
      spectral::EigenOptions o;
      o.max_iterations = static_cast<int>(ctx.params().integer("max_iterations"));
      o.tolerance = ctx.params().real("tolerance");
      const bool lanczos = ctx.params().choice<bool>("solver", {{"power", false}, {"lanczos", true}});
      auto r = lanczos ? spectral::lanczos(a->matrix, o) : spectral::power_iteration(a->matrix, o);
      if (!r.converged)
        ctx.warn(fmt::format("not converged after {} iterations (residual {:.3g})", r.iterations, r.residual));
      s->vector = std::move(r.vector);
      s->eigenvalue = r.eigenvalue;
      s->iterations = r.iterations;
      s->residual = r.residual;
    }
    ctx.metric("eigen_iterations", s->iterations);
    ctx.metric("eigen_residual", s->residual);
    ctx.out(kScores, std::move(s));
  };
  t.persistence = persisted::one_output<Scores>(persisted::write_scores, [](std::istream& in, const auto& inputs) {
    return persisted::read_scores(in, persisted::input<Affinity>(inputs, 0));
  });
  return t;
}

}  // namespace isoring::nodes
