// laplacian: Mesh -> LaplaceBasis, the first eigenfunctions of the Laplace-Beltrami operator (beyond the
// thesis: the basis the zoomout node refines maps in).
#include "nodes/builtin.h"
#include "engine/binary_io.h"
#include "algorithms/spectral/laplace.h"
#include "engine/context.h"
#include "nodes/types.h"

namespace isoring::nodes {

using namespace engine;

namespace {

// The basis on disk (--cache): its solve is the costliest step after the geodesics, and it depends on
// the mesh and two params only, so every run and sweep on the same mesh can read it back.
void save_basis(const std::vector<Value>& outputs, std::ostream& out) {
  const auto& b = *std::static_pointer_cast<const LaplaceBasis>(outputs.at(0).data);
  binary::write<std::int64_t>(out, b.vectors.rows());
  binary::write<std::int64_t>(out, b.vectors.cols());
  binary::write_vector(out, std::vector<double>(b.eigenvalues.data(), b.eigenvalues.data() + b.eigenvalues.size()));
  binary::write_vector(out, std::vector<double>(b.vectors.data(), b.vectors.data() + b.vectors.size()));
}

std::vector<Value> load_basis(std::istream& in, const std::vector<Value>& inputs, const Params& params) {
  auto mesh = std::static_pointer_cast<const Mesh>(inputs.at(0).data);
  const auto rows = binary::read<std::int64_t>(in), cols = binary::read<std::int64_t>(in);
  if (rows != mesh->surface.n_vertices() || cols != params.integer("eigenpairs"))
    throw std::runtime_error(fmt::format("it holds {} x {} vectors, this node makes {} x {}", rows, cols,
                                         mesh->surface.n_vertices(), params.integer("eigenpairs")));
  const auto values = binary::read_vector<double>(in, static_cast<std::uint64_t>(cols));
  const auto vectors = binary::read_vector<double>(in, static_cast<std::uint64_t>(rows * cols));
  if (static_cast<std::int64_t>(values.size()) != cols || static_cast<std::int64_t>(vectors.size()) != rows * cols)
    throw std::runtime_error("inconsistent basis");
  auto basis = std::make_shared<LaplaceBasis>();
  basis->mesh = mesh;
  basis->eigenvalues = Eigen::Map<const Eigen::VectorXd>(values.data(), cols);
  basis->vectors = Eigen::Map<const Eigen::MatrixXd>(vectors.data(), rows, cols);
  return {Value{std::move(basis), typeid(LaplaceBasis)}};
}

constexpr Input<Mesh> kMesh{"mesh", "the mesh"};
constexpr Output<LaplaceBasis> kBasis{"basis", "eigenvalues (unit-area shape) and mass-orthonormal eigenvectors"};

}  // namespace

NodeType laplacian_node_type() {
  NodeType t;
  t.name = "laplacian";
  // Its eigen-solve runs on one thread about as long as the paper graph's steps from the affinity to
  // ZoomOut: started with them rather than after them, it does not leave a core idle before ZoomOut.
  t.chain_weight = 6;
  t.doc =
      "The first eigenfunctions of the cotangent Laplace-Beltrami operator with lumped mass (shift-invert Lanczos, "
      "Spectra)";
  t.inputs = {kMesh};
  t.outputs = {kBasis};
  t.params = {
      int_param("eigenpairs", 60, "how many eigenfunctions, from the constant one up", 2, 1000),
      real_param("tolerance", 1e-8,
                 "the eigen solver's convergence, relative to each eigenvalue of the shift-inverted operator", 0.0, 0.1,
                 true),
      real_param("memory_budget_mib", 4096, "refuse bases larger than this", 0.0),
  };
  t.metrics = {{"eigenvalue_last", "the largest eigenvalue computed (unit-area shape)"}};
  t.run = [](NodeContext& ctx) {
    auto mesh = ctx.in(kMesh);
    const int k = static_cast<int>(ctx.params().integer("eigenpairs"));
    if (!laplace::available()) throw NodeError("this build has no Spectra, which the Laplace-Beltrami basis needs");
    const int n = mesh->surface.n_vertices();
    if (k >= n) throw NodeError(fmt::format("{} eigenpairs asked of {} ({} vertices)", k, mesh->name, n));
    // Each component adds a zero eigenvalue: with as many components as eigenpairs the basis holds only
    // the components' indicator functions, which no map can be refined in. Said before the solve, which
    // on a triangle soup of 10,000 faces then sent zoomout into 670 s of work on a useless basis.
    if (mesh->components >= k)
      throw NodeError(
          fmt::format("{} has {} components, as many as the {} eigenpairs asked for: every one would have "
                      "eigenvalue 0 and say nothing of the shape; weld the mesh's duplicate vertices (it "
                      "may be a triangle soup), or keep its largest component",
                      mesh->name, mesh->components, k));
    // The vectors and the Lanczos workspace (about 2k + 1 vectors of n).
    const double mib = 8.0 * n * (3.0 * k + 1) / (1024.0 * 1024.0);
    if (mib > ctx.params().real("memory_budget_mib"))
      throw NodeError(fmt::format("{} eigenpairs of {} ({} vertices) need {:.0f} MiB, over memory_budget_mib = {:.0f}",
                                  k, mesh->name, n, mib, ctx.params().real("memory_budget_mib")));
    ctx.check_memory(mib, fmt::format("{} eigenpairs of {} ({} vertices)", k, mesh->name, n));
    auto basis = std::make_shared<LaplaceBasis>();
    basis->mesh = mesh;
    try {
      laplace::Basis b =
          laplace::smallest_eigenpairs(mesh->surface, k, ctx.params().real("tolerance"), [&ctx] { ctx.check_stop(); });
      basis->eigenvalues = std::move(b.eigenvalues);
      basis->vectors = std::move(b.vectors);
    } catch (const std::runtime_error& e) {  // not a stop request (StopRequested passes)
      throw NodeError(fmt::format("{}: {}", mesh->name, e.what()));
    }
    ctx.info(fmt::format("{}: {} eigenpairs, eigenvalues {:.3g} to {:.4g} (unit area)", mesh->name, k,
                         basis->eigenvalues[0], basis->eigenvalues[k - 1]));
    ctx.metric("eigenvalue_last", basis->eigenvalues[k - 1]);
    ctx.out(kBasis, std::move(basis));
  };
  t.persistence = Persistence{save_basis, load_basis};
  return t;
}

}  // namespace isoring::nodes
