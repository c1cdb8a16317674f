// geodesic: Mesh -> Geodesics, a distance oracle with every vertex's vicinity (local mode) or the
// thesis's all-pairs distance map.
#include "nodes/builtin.h"
#include "algorithms/geodesic/all_pairs.h"
#include "algorithms/geodesic/field_cache.h"
#include "algorithms/geometry/sampling.h"
#include "engine/binary_io.h"
#include "engine/context.h"
#include "nodes/scale.h"
#include "nodes/types.h"

#include <cmath>
#include <numbers>
#include <stdexcept>

namespace isoring::nodes {

using namespace engine;

namespace {

geodesic::Method parse_method(const std::string& m) {
  if (m == "fmm") return geodesic::Method::fmm;
  if (m == "dijkstra") return geodesic::Method::dijkstra;
  if (m == "exact") return geodesic::Method::exact;
  throw std::logic_error("param method = \"" + m + "\" is a choice the node's code has no case for");
}

// Fields from single vertices are remembered up to this much per mesh: the features' fields (60 a side)
// fit for meshes of up to about 100,000 vertices, and a sweep holding many meshes stays bounded.
constexpr std::size_t kFieldCacheBytes = std::size_t{64} << 20;

std::shared_ptr<const geodesic::DistanceOracle> make_oracle(const Surface& s, const std::string& method) {
  try {
    return geodesic::make_field_cache(geodesic::make_propagation_oracle(s, parse_method(method)), kFieldCacheBytes);
  } catch (const std::runtime_error& e) {
    throw NodeError(e.what());
  }
}

// The on-disk cache keeps the vicinities and the map; the oracle is rebuilt from the mesh (cheap).
void save_geodesics(const std::vector<Value>& outputs, std::ostream& out) {
  const auto& g = *std::static_pointer_cast<const Geodesics>(outputs.at(0).data);
  binary::write(out, g.balls.radius);
  binary::write(out, g.balls.n_vertices);
  binary::write_vector(out, g.balls.centres);
  binary::write_vector(out, g.balls.offsets);
  binary::write_vector(out, g.balls.items);
  binary::write_vector(out, g.all_pairs);
}

std::vector<Value> load_geodesics(std::istream& in, const std::vector<Value>& inputs, const Params& params) {
  auto mesh = std::static_pointer_cast<const Mesh>(inputs.at(0).data);
  const auto n = static_cast<std::uint64_t>(mesh->surface.n_vertices());
  auto g = std::make_shared<Geodesics>();
  g->mesh = mesh;
  g->balls.radius = binary::read<double>(in);
  g->balls.n_vertices = binary::read<int>(in);
  // An entry for another mesh (a body copied in whole, checksum and all) is the cache's fault, not the
  // graph's: said so here, where it becomes a recomputation, rather than by a later node.
  if (static_cast<std::uint64_t>(g->balls.n_vertices) != n)
    throw std::runtime_error(fmt::format("it holds {} vertices, the mesh has {}", g->balls.n_vertices, n));
  const double radius = to_absolute(params, "radius", mesh->surface);
  if (radius > 0 && !(std::abs(g->balls.radius - radius) <= 1e-9 * radius))
    throw std::runtime_error(
        fmt::format("it holds vicinities of radius {:.6g}, this node's is {:.6g}", g->balls.radius, radius));
  g->balls.centres = binary::read_vector<int>(in, n);
  g->balls.offsets = binary::read_vector<std::int64_t>(in, n + 1);
  g->balls.items = binary::read_vector<geodesic::Reached>(in, n * n);
  g->all_pairs = binary::read_vector<float>(in, n * n);
  if (g->balls.offsets.empty() || g->balls.offsets.back() != static_cast<std::int64_t>(g->balls.items.size()))
    throw std::runtime_error("inconsistent vicinities");
  for (size_t k = 1; k < g->balls.offsets.size(); ++k)
    if (g->balls.offsets[k] < g->balls.offsets[k - 1]) throw std::runtime_error("inconsistent vicinities");
  if (g->balls.offsets.front() != 0 ||
      (!g->balls.centres.empty() && g->balls.centres.size() + 1 != g->balls.offsets.size()))
    throw std::runtime_error("inconsistent vicinities");
  for (int c : g->balls.centres)
    if (c < 0 || static_cast<std::uint64_t>(c) >= n) throw std::runtime_error("a centre out of range");
  for (const auto& r : g->balls.items)
    if (r.vertex < 0 || static_cast<std::uint64_t>(r.vertex) >= n) throw std::runtime_error("a vertex out of range");
  g->oracle = make_oracle(mesh->surface, params.string("method"));
  return {Value{std::move(g), typeid(Geodesics)}};
}

constexpr Input<Mesh> kMesh{"mesh", "the mesh"};
constexpr Output<Geodesics> kGeodesics{"geodesics", "distance oracle, with vicinities in local mode"};

}  // namespace

NodeType geodesic_node_type() {
  NodeType t;
  t.name = "geodesic";
  t.doc =
      "Geodesic distance oracle: fast marching (Kimmel-Sethian with obtuse unfolding), exact (CGAL) or Dijkstra; "
      "local vicinities up to a radius, or the all-pairs map. Exact computes each vicinity with a full exact "
      "propagation (about 3 s per centre on 28k vertices): use it on small meshes";
  t.inputs = {kMesh};
  t.outputs = {kGeodesics};
  t.params = {
      choice_param("method", "fmm", {"fmm", "exact", "dijkstra"}, "how distances are computed"),
      choice_param("mode", "local", {"local", "all_pairs"},
                   "local: each vertex's vicinity up to radius; all_pairs: the n x n map of the thesis"),
      real_param("radius", 0.075, "vicinity radius for the descriptor and NMS (0: none), in `units`", 0.0),
      choice_param("centres", "all", {"all", "sample"},
                   "local mode: a vicinity around every vertex, or around an even sample (faster on big meshes)"),
      real_param("spacing", 0.01, "centres sample: distance between centres along edges, in `units`", 0.0, std::nullopt,
                 true),
      units_param(),
      real_param("memory_budget_mib", 4096,
                 "the n x n map (all_pairs) or the estimated vicinities (local) over this are refused before "
                 "they are allocated (per node: a graph with two geodesic nodes may use twice as much)",
                 1.0),
  };
  t.metrics = {{"map_mib", "mode: all_pairs: the distance map's size in MiB"},
               {"mean_vicinity", "mean vertices per vicinity"}};
  t.run = [](NodeContext& ctx) {
    auto mesh = ctx.in(kMesh);
    const Surface& s = mesh->surface;
    const std::string method = ctx.params().string("method");
    auto result = std::make_shared<Geodesics>();
    result->mesh = mesh;
    result->oracle = make_oracle(s, method);
    const double radius = to_absolute(ctx.params(), "radius", s);
    const int n = s.n_vertices();
    if (ctx.params().choice<bool>("mode", {{"local", false}, {"all_pairs", true}})) {
      const double mib = static_cast<double>(n) * n * sizeof(float) / (1024.0 * 1024.0);
      const double budget = ctx.params().real("memory_budget_mib");
      if (mib > budget)
        throw NodeError(
            fmt::format("all_pairs on {} ({} vertices) needs {:.0f} MiB, over memory_budget_mib = {:.0f}; "
                        "use mode: local, or decimate the mesh first",
                        mesh->name, n, mib, budget));
      ctx.check_memory(mib, fmt::format("the all_pairs map of {} ({} vertices)", mesh->name, n));
      auto r = all_pairs::compute(*result->oracle, s, {radius}, [&] { ctx.check_stop(); });
      result->all_pairs = std::move(r.map);
      result->balls = std::move(r.balls);
      ctx.metric("map_mib", mib);
    } else if (radius > 0) {
      std::vector<int> centres;
      if (ctx.params().choice<bool>("centres", {{"all", false}, {"sample", true}}))
        centres = sampling::poisson_sample(s, to_absolute(ctx.params(), "spacing", s));
      // A flat disc's share of the vertices, per vicinity: refuse before allocating, not after.
      const double share = std::min(1.0, std::numbers::pi * radius * radius / s.area);
      const double rows = centres.empty() ? n : static_cast<double>(centres.size());
      const double mib = rows * share * n * sizeof(geodesic::Reached) / (1024.0 * 1024.0);
      const double budget = ctx.params().real("memory_budget_mib");
      if (mib > budget)
        throw NodeError(
            fmt::format("vicinities of radius {:.4g} around {:.0f} centres of {} ({} vertices) need about "
                        "{:.0f} MiB, over memory_budget_mib = {:.0f}; lower the radius, use centres: sample "
                        "with a larger spacing, or decimate the mesh first",
                        radius, rows, mesh->name, n, mib, budget));
      ctx.check_memory(
          mib, fmt::format("vicinities of radius {:.4g} around {:.0f} centres of {}", radius, rows, mesh->name));
      result->balls =
          geodesic::compute_balls(*result->oracle, n, std::move(centres), radius, [&] { ctx.check_stop(); });
    }
    if (!result->balls.empty()) {
      const double mean = static_cast<double>(result->balls.items.size()) / result->balls.rows();
      ctx.info(fmt::format("{} {}: radius {:.4g}, {} vicinities of {:.0f} vertices on average, {:.1f} MiB", mesh->name,
                           method, radius, result->balls.rows(), mean, result->balls.bytes() / (1024.0 * 1024.0)));
      ctx.metric("mean_vicinity", mean);
    }
    ctx.out(kGeodesics, std::move(result));
  };
  t.persistence = Persistence{save_geodesics, load_geodesics};
  return t;
}

}  // namespace isoring::nodes
