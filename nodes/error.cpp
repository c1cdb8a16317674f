// error: Correspondences x target Geodesics -> Metrics, the geodesic error against ground truth
// (thesis 5.4; the field's protocol of ../shared/BENCHMARK.md: errors over sqrt(target area), best of direct and
// left-right flipped ground truth per map).
#include "nodes/builtin.h"
#include "algorithms/evaluation/ground_truth.h"
#include "algorithms/evaluation/map_error.h"
#include "engine/context.h"
#include "nodes/persisted.h"
#include "nodes/types.h"

#include <cmath>
#include <filesystem>
#include <string>
#include <vector>

namespace isoring::nodes {

using namespace engine;

namespace {

// The form of a ground-truth spec and that its files exist, checked before any node runs (the files'
// contents are read, and checked against the meshes, when the node runs).
std::string truth_spec_problem(const std::string& spec) {
  if (spec.empty() || spec == "identity") return "";
  std::vector<std::string> files;
  if (spec.rfind("sym:", 0) == 0) {
    files.push_back(spec.substr(4));
  } else if (spec.rfind("vts:", 0) == 0) {
    const std::string rest = spec.substr(4);
    const size_t comma = rest.find(',');
    if (comma == std::string::npos || rest.find(',', comma + 1) != std::string::npos)
      return "vts ground truth is vts:A.vts,B.vts, got \"" + spec + "\"";
    files = {rest.substr(0, comma), rest.substr(comma + 1)};
  } else {
    return "expected ground truth identity, sym:FILE, vts:A.vts,B.vts or empty, got \"" + spec + "\"";
  }
  for (const auto& f : files) {
    std::error_code ec;
    if (f.empty()) return "an empty file name in the ground truth \"" + spec + "\"";
    if (!std::filesystem::exists(std::filesystem::symlink_status(f, ec)))
      return "no such file \"" + f + "\" (in the ground truth \"" + spec + "\")";
  }
  return "";
}

ParamSpec truth_param(std::string name, std::string doc) {
  ParamSpec p = string_param(std::move(name), "", std::move(doc));
  p.check_input = truth_spec_problem;
  return p;
}

constexpr Input<Correspondences> kCorrespondences{"correspondences", "the matches"};
constexpr Input<Geodesics> kGeodesics{"geodesics", "the target's geodesics, for the error distances"};
constexpr Output<Metrics> kMetrics{"metrics", "the metrics and the per-correspondence errors"};

}  // namespace

NodeType error_node_type() {
  NodeType t;
  t.name = "error";
  t.doc =
      "Geodesic error of the correspondences on the target, against ground truth (identity, sym:FILE, "
      "vts:A.vts,B.vts); direct, left-right flipped and the best of both, over sqrt(target area)";
  t.inputs = {kCorrespondences, kGeodesics};
  t.outputs = {kMetrics};
  t.params = {
      truth_param("truth", "direct ground truth: identity, sym:FILE, vts:A.vts,B.vts, or empty"),
      truth_param("truth_sym", "left-right flipped ground truth, same forms (empty: none)"),
      string_param("prefix", "", "put before every metric name (dense_ for a dense map's error node)"),
      bool_param("listed_only", false,
                 "score only the source vertices a .vts file names, not those filled from the nearest named one (the "
                 "dense protocol)"),
      real_param("exact_within", 0.0,
                 "errors up to this many sqrt(target area) are measured; larger ones come from landmark bounds (the "
                 "middle of them), so a dense map's far errors cost no propagation each (0: every error measured)",
                 0.0),
      choice_param(
          "worse_side", "bounded", {"bounded", "measured"},
          "with truth_sym: bounded, when " + std::to_string(map_error::kLandmarks) +
              " landmark fields show which truth the map is nearer, the other side's errors are the middle of their "
              "bounds (best_error, its side and the hit rates as measured; "
              "the farther side's mean an estimate, counted in errors_estimated); measured: both sides measured"),
  };
  // Each name gets the `prefix` param in front.
  for (const auto* list : {&map_error::benchmark_columns(), &map_error::other_metrics()})
    for (const auto& m : *list) t.metrics.push_back({m.name, m.doc});
  for (const auto& m : map_error::benchmark_columns()) t.benchmark_columns.push_back(m.name);
  t.run = [](NodeContext& ctx) {
    auto c = ctx.in(kCorrespondences);
    auto g = ctx.in(kGeodesics);
    if (g->mesh != c->target && g->mesh->surface.n_vertices() != c->target->surface.n_vertices())
      throw NodeError("the geodesics are not those of the correspondences' target mesh");
    const Mesh& source = *c->source;
    const Mesh& target = *c->target;
    const Surface& source_file = source.original_surface ? *source.original_surface : source.surface;
    const int n_target_file =
        target.original_surface ? target.original_surface->n_vertices() : target.surface.n_vertices();
    ground_truth::Map direct, flipped;
    try {
      direct = ground_truth::parse(ctx.params().string("truth"), source_file, n_target_file);
      flipped = ground_truth::parse(ctx.params().string("truth_sym"), source_file, n_target_file);
    } catch (const ground_truth::TruthError& e) {
      throw NodeError(e.what());
    }
    // Only the preferred hypothesis is a map.
    std::vector<VertexPair> matches;
    std::vector<size_t> slot;
    for (size_t k = 0; k < c->matches.size(); ++k)
      if (c->preferred(k)) {
        matches.push_back({c->matches[k].source_vertex, c->matches[k].target_vertex});
        slot.push_back(k);
      }
    auto metrics = std::make_shared<Metrics>();
    auto& m = metrics->values;
    m["n_matches"] = static_cast<int>(matches.size());
    m["e_max"] = g->diameter();
    if (direct.empty()) {
      ctx.info("no ground truth: only the matches are reported");
    } else {
      map_error::Target on;
      on.surface = &g->mesh->surface;
      on.area = target.surface.area;
      on.oracle = g->oracle.get();
      on.distance = [&](int a, int b) { return g->between(a, b); };
      // Shared by the error nodes on these geodesics (a sparse and a dense map's): made once.
      on.landmarks = [&]() -> const pair_distances::Landmarks& { return g->landmarks(); };
      on.vertex_of_file =
          map_error::vertex_of_file(target.surface.n_vertices(), target.original_index, target.original_surface.get());
      map_error::Options o;
      o.listed_only = ctx.params().boolean("listed_only");
      o.exact_within = ctx.params().real("exact_within");
      o.bound_worse_side = ctx.params().string("worse_side") == "bounded";
      const auto r =
          map_error::evaluate(matches, source.original_index, direct, flipped, on, o, [&] { ctx.check_stop(); });
      const double best_mean = (r.best_is_flipped ? r.flipped : r.direct).mean / r.scale;
      if (r.bounded) m["errors_estimated"] = r.direct.estimated + r.flipped.estimated;
      m["mean_error"] = r.direct.mean / r.scale;
      m["mean_error_units"] = r.direct.mean;
      if (std::isfinite(r.flipped.mean)) m["mean_error_sym"] = r.flipped.mean / r.scale;
      m["best_error"] = best_mean;
      m["best_is_sym"] = r.best_is_flipped;
      m["hit_0.05"] = r.share_within(0.05);
      m["hit_0.10"] = r.share_within(0.10);
      m["hit_0.25"] = r.share_within(0.25);
      nlohmann::json curve = nlohmann::json::array();
      for (double t : map_error::curve_thresholds())
        curve.push_back({{"threshold", t}, {"fraction", r.share_within(t)}});
      m["curve"] = curve;
      m["n_with_truth"] = r.with_truth;
      m["n_unreachable"] = r.unreachable;
      if (r.unreachable > 0)
        ctx.warn(
            fmt::format("{} of {} matches lie where no path on {} reaches their true image (another component): "
                        "left out of the mean errors, misses in the hit rates",
                        r.unreachable, r.with_truth, target.name));
      metrics->errors.assign(c->matches.size(), NAN);
      for (size_t k = 0; k < slot.size(); ++k) metrics->errors[slot[k]] = r.best[k];
      ctx.info(fmt::format("{} matches: mean_error {:.4f}, best_error {:.4f}{}, hit@0.10 {:.2f}", c->matches.size(),
                           r.direct.mean / r.scale, best_mean, r.best_is_flipped ? " (flipped)" : "",
                           r.share_within(0.10)));
    }
    const std::string& prefix = ctx.params().string("prefix");
    if (!prefix.empty()) {
      nlohmann::json named = nlohmann::json::object();
      for (const auto& [k, v] : m.items()) named[prefix + k] = v;
      m = std::move(named);
    }
    for (const auto& [k, v] : m.items())
      if (!v.is_array()) ctx.metric(k, v);
    ctx.metric(prefix + "curve", m.contains(prefix + "curve") ? m[prefix + "curve"] : nlohmann::json::array());
    ctx.out(kMetrics, std::move(metrics));
  };
  t.persistence = persisted::one_output<Metrics>(
      persisted::write_metrics, [](std::istream& in, const auto&) { return persisted::read_metrics(in); });
  return t;
}

}  // namespace isoring::nodes
