// error: Correspondences x target Geodesics -> Metrics, the geodesic error against ground truth
// (thesis 5.4; the field's protocol of ../shared/BENCHMARK.md: errors over sqrt(target area), best of direct and
// left-right flipped ground truth per map).
#include "nodes/builtin.h"
#include "algorithms/evaluation/ground_truth.h"
#include "algorithms/geodesic/pair_distances.h"
#include "algorithms/geometry/sampling.h"
#include "engine/context.h"
#include "nodes/persisted.h"
#include "nodes/types.h"

#include <oneapi/tbb/parallel_for.h>

#include <algorithm>
#include <filesystem>
#include <string>
#include <vector>
#include <tuple>
#include <cmath>

namespace isoring::nodes {

using namespace engine;

namespace {

// File index -> vertex of `mesh`; file vertices that decimation removed go to the nearest kept one.
std::vector<int> file_to_vertex(const Mesh& mesh) {
  const int n = mesh.surface.n_vertices();
  if (mesh.original_index.empty()) {
    std::vector<int> id(n);
    for (int v = 0; v < n; ++v) id[v] = v;
    return id;
  }
  const Surface& original = *mesh.original_surface;
  std::vector<int> vertex_of(original.n_vertices(), -1);
  std::vector<char> kept(original.n_vertices(), 0);
  for (int v = 0; v < n; ++v) {
    vertex_of[mesh.original_index[v]] = v;
    kept[mesh.original_index[v]] = 1;
  }
  std::vector<int> nearest = sampling::nearest_labelled(original, kept);
  for (int f = 0; f < original.n_vertices(); ++f)
    if (vertex_of[f] < 0 && nearest[f] >= 0) vertex_of[f] = vertex_of[nearest[f]];
  return vertex_of;
}

struct MapErrors {
  std::vector<double> errors;  // mesh units; NaN where the source vertex has no ground truth
  double mean = NAN;
  int estimated = 0;  // errors beyond exact_within, from landmark bounds (pair_distances.h)
};

struct Scoring {
  bool listed_only = false;  // only source vertices a .vts file names (the dense protocol)
  double exact_within = 0;   // mesh units; 0: every error measured
};

// The (image, true image) pairs of a map, and the match each belongs to.
struct TruthPairs {
  std::vector<pair_distances::Pair> pairs;
  std::vector<size_t> slot;
};

TruthPairs truth_pairs(const Correspondences& c, const ground_truth::Map& map, const std::vector<int>& target_vertex_of_file,
                       bool listed_only) {
  TruthPairs out;
  for (size_t k = 0; k < c.matches.size(); ++k) {
    if (!c.preferred(k)) continue;  // only the preferred hypothesis is a map
    const Match& m = c.matches[k];
    const int file_source = c.source->file_index(m.source_vertex);
    if (file_source >= static_cast<int>(map.target_of.size())) continue;
    if (listed_only && !map.is_listed(file_source)) continue;
    const int file_target = map.target_of[file_source];
    if (file_target < 0 || file_target >= static_cast<int>(target_vertex_of_file.size())) continue;
    const int truth = target_vertex_of_file[file_target];
    if (truth < 0) continue;
    out.pairs.push_back({m.target_vertex, truth});
    out.slot.push_back(k);
  }
  return out;
}

MapErrors assemble(size_t n_matches, const TruthPairs& t, const std::vector<double>& distances, int estimated) {
  MapErrors out;
  out.errors.assign(n_matches, NAN);
  for (size_t i = 0; i < t.pairs.size(); ++i) out.errors[t.slot[i]] = distances[i];
  out.estimated = estimated;
  double sum = 0;
  int n = 0;
  for (double e : out.errors)
    if (std::isfinite(e)) {
      sum += e;
      ++n;
    }
  if (n > 0) out.mean = sum / n;
  return out;
}

// Through the geodesics themselves: their all-pairs table or memo where they have one.
MapErrors measured_errors(const Correspondences& c, const Geodesics& g, const TruthPairs& t) {
  std::vector<double> d(t.pairs.size());
  tbb::parallel_for(size_t{0}, t.pairs.size(), [&](size_t i) { d[i] = g.between(t.pairs[i].a, t.pairs[i].b); });
  return assemble(c.matches.size(), t, d, 0);
}

// A dense map's errors (Scoring::exact_within > 0): both sides bounded by landmarks first; the side that
// cannot be the better one keeps its estimates, the other is measured up to exact_within.
std::pair<MapErrors, MapErrors> bounded_errors(const Correspondences& c, const Geodesics& g, const TruthPairs& direct,
                                               const TruthPairs* flipped, double exact_within,
                                               const std::function<void()>& poll) {
  const auto landmarks = pair_distances::make_landmarks(*g.oracle, g.mesh->surface.positions, 24);
  pair_distances::Options bounds_only{exact_within, false}, measured{exact_within, true};
  auto mean = [](double sum, const TruthPairs& t) { return t.pairs.empty() ? 0.0 : sum / static_cast<double>(t.pairs.size()); };
  bool measure_direct = true, measure_flipped = flipped != nullptr;
  pair_distances::Result bd, bf;
  if (flipped) {
    bd = pair_distances::measure(*g.oracle, landmarks, direct.pairs, bounds_only, poll);
    bf = pair_distances::measure(*g.oracle, landmarks, flipped->pairs, bounds_only, poll);
    if (mean(bd.upper_sum, direct) < mean(bf.lower_sum, *flipped)) measure_flipped = false;
    else if (mean(bf.upper_sum, *flipped) < mean(bd.lower_sum, direct)) measure_direct = false;
  }
  if (measure_direct) bd = pair_distances::measure(*g.oracle, landmarks, direct.pairs, measured, poll);
  if (measure_flipped) bf = pair_distances::measure(*g.oracle, landmarks, flipped->pairs, measured, poll);
  MapErrors d = assemble(c.matches.size(), direct, bd.distances, bd.n_estimated);
  MapErrors s = flipped ? assemble(c.matches.size(), *flipped, bf.distances, bf.n_estimated) : MapErrors{};
  return {std::move(d), std::move(s)};
}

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

}  // namespace

NodeType error_node_type() {
  NodeType t;
  t.name = "error";
  t.doc = "Geodesic error of the correspondences on the target, against ground truth (identity, sym:FILE, "
          "vts:A.vts,B.vts); direct, left-right flipped and the best of both, over sqrt(target area)";
  t.inputs = {port<Correspondences>("correspondences", "the matches"),
              port<Geodesics>("geodesics", "the target's geodesics, for the error distances")};
  t.outputs = {port<Metrics>("metrics", "the metrics and the per-correspondence errors")};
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
  };
  // Each name gets the `prefix` param in front.
  t.metrics = {{"n_matches", "matches scored (a dense map: one per source vertex)"},
               {"e_max", "the target's geodesic diameter, in mesh units"},
               {"mean_error", "mean geodesic error against the direct ground truth, over sqrt(target area)"},
               {"mean_error_units", "mean_error in mesh units"},
               {"mean_error_sym", "mean error against the left-right flipped ground truth"},
               {"best_error", "the lower of mean_error and mean_error_sym"},
               {"best_is_sym", "true when best_error is the flipped one"},
               {"hit_0.05", "share of matches with error at or under 0.05 (of best_error's truth)"},
               {"hit_0.10", "share at or under 0.10"},
               {"hit_0.25", "share at or under 0.25"},
               {"curve", "the cumulative error curve: share at or under each threshold 0, 0.01, ..., 0.25"},
               {"n_with_truth", "matches whose source vertex has ground truth"},
               {"errors_estimated", "exact_within > 0: errors taken from landmark bounds rather than measured"}};
  t.run = [](NodeContext& ctx) {
    auto c = ctx.in<Correspondences>("correspondences");
    auto g = ctx.in<Geodesics>("geodesics");
    if (g->mesh != c->target && g->mesh->surface.n_vertices() != c->target->surface.n_vertices())
      throw NodeError("the geodesics are not those of the correspondences' target mesh");
    const Surface& source_file = c->source->original_surface ? *c->source->original_surface : c->source->surface;
    const int n_target_file = c->target->original_surface ? c->target->original_surface->n_vertices() : c->target->surface.n_vertices();
    ground_truth::Map direct, flipped;
    try {
      direct = ground_truth::parse(ctx.params().string("truth"), source_file, n_target_file);
      flipped = ground_truth::parse(ctx.params().string("truth_sym"), source_file, n_target_file);
    } catch (const ground_truth::TruthError& e) {
      throw NodeError(e.what());
    }
    auto metrics = std::make_shared<Metrics>();
    auto& m = metrics->values;
    const double scale = std::sqrt(c->target->surface.area);
    int preferred = 0;
    for (size_t k = 0; k < c->matches.size(); ++k) preferred += c->preferred(k);
    m["n_matches"] = preferred;
    const double e_max = g->diameter();
    m["e_max"] = e_max;
    if (direct.empty()) {
      ctx.info("no ground truth: only the matches are reported");
    } else {
      const std::vector<int> vertex_of = file_to_vertex(*c->target);
      const Scoring scoring{ctx.params().boolean("listed_only"), ctx.params().real("exact_within") * scale};
      const auto poll = [&] { ctx.check_stop(); };
      const TruthPairs direct_pairs = truth_pairs(*c, direct, vertex_of, scoring.listed_only);
      const TruthPairs flipped_pairs =
          flipped.empty() ? TruthPairs{} : truth_pairs(*c, flipped, vertex_of, scoring.listed_only);
      MapErrors d, s;
      if (scoring.exact_within > 0) {
        std::tie(d, s) = bounded_errors(*c, *g, direct_pairs, flipped.empty() ? nullptr : &flipped_pairs,
                                        scoring.exact_within, poll);
      } else {
        d = measured_errors(*c, *g, direct_pairs);
        if (!flipped.empty()) s = measured_errors(*c, *g, flipped_pairs);
      }
      if (scoring.exact_within > 0) m["errors_estimated"] = d.estimated + s.estimated;
      const bool use_sym = std::isfinite(s.mean) && s.mean < d.mean;
      const MapErrors& best = use_sym ? s : d;
      m["mean_error"] = d.mean / scale;
      m["mean_error_units"] = d.mean;
      if (std::isfinite(s.mean)) m["mean_error_sym"] = s.mean / scale;
      m["best_error"] = best.mean / scale;
      m["best_is_sym"] = use_sym;
      std::vector<double> e;
      for (double x : best.errors)
        if (std::isfinite(x)) e.push_back(x / scale);
      auto fraction_within = [&](double thr) {
        return e.empty() ? 0.0 : static_cast<double>(std::count_if(e.begin(), e.end(), [&](double x) { return x <= thr; })) / e.size();
      };
      m["hit_0.05"] = fraction_within(0.05);
      m["hit_0.10"] = fraction_within(0.10);
      m["hit_0.25"] = fraction_within(0.25);
      nlohmann::json curve = nlohmann::json::array();
      for (int k = 0; k <= 25; ++k) curve.push_back({{"threshold", k * 0.01}, {"fraction", fraction_within(k * 0.01)}});
      m["curve"] = curve;
      m["n_with_truth"] = static_cast<int>(e.size());
      metrics->errors.assign(best.errors.size(), NAN);
      for (size_t k = 0; k < best.errors.size(); ++k) metrics->errors[k] = best.errors[k] / scale;
      ctx.info(fmt::format("{} matches: mean_error {:.4f}, best_error {:.4f}{}, hit@0.10 {:.2f}", c->matches.size(),
                           d.mean / scale, best.mean / scale, use_sym ? " (flipped)" : "", fraction_within(0.10)));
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
    ctx.out<Metrics>("metrics", std::move(metrics));
  };
  t.persistence = persisted::one_output<Metrics>(persisted::write_metrics,
                                                 [](std::istream& in, const auto&) { return persisted::read_metrics(in); });
  return t;
}

}  // namespace isoring::nodes
