// picture_descriptor: source Descriptor x target Descriptor -> descriptor.png (thesis figure 6.2): one
// ring's vicinity area score as a heat map on both meshes, side by side, on one colour scale so the
// two can be compared. Scores known only at sampled centres are spread to the nearest centre.
#include "nodes/builtin.h"
#include "algorithms/geometry/sampling.h"
#include "engine/context.h"
#include "nodes/picture.h"
#include "nodes/types.h"

#include <algorithm>
#include <cmath>

namespace isoring::nodes {

using namespace engine;

namespace {

// The score of every vertex: its own row, or the row of the nearest centre along edges.
std::vector<double> vertex_scores(const Descriptor& d, int column) {
  const Surface& s = d.geodesics->mesh->surface;
  const auto& balls = d.geodesics->balls;
  std::vector<double> at(s.n_vertices(), NAN);
  std::vector<char> known(s.n_vertices(), 0);
  for (int r = 0; r < d.scores.rows(); ++r) {
    const int v = balls.centres.empty() ? r : balls.centre(r);
    at[v] = d.scores(r, column);
    known[v] = 1;
  }
  if (d.scores.rows() < s.n_vertices()) {
    const std::vector<int> nearest = sampling::nearest_labelled(s, known);
    for (int v = 0; v < s.n_vertices(); ++v)
      if (!known[v] && nearest[v] >= 0) at[v] = at[nearest[v]];
  }
  return at;
}

// The 2nd and 98th percentiles of the finite values, so a few outliers do not flatten the map.
std::pair<double, double> robust_range(std::vector<double> values) {
  std::erase_if(values, [](double x) { return !std::isfinite(x); });
  if (values.empty()) return {0, 1};
  std::sort(values.begin(), values.end());
  const double lo = values[static_cast<size_t>(0.02 * (values.size() - 1))];
  const double hi = values[static_cast<size_t>(0.98 * (values.size() - 1))];
  return {lo, hi > lo ? hi : lo + 1e-12};
}

constexpr Input<Descriptor> kSource{"source", "the source descriptor"};
constexpr Input<Descriptor> kTarget{"target", "the target descriptor"};

}  // namespace

NodeType picture_descriptor_node_type() {
  NodeType t;
  t.name = "picture_descriptor";
  t.doc =
      "PNG of one ring's vicinity area score as a heat map (viridis) on both meshes, on one scale "
      "(skipped without a run folder, as in sweeps, or with draw off)";
  t.inputs = {kSource, kTarget};
  t.outputs = {};
  t.params = picture_params("descriptor.png");
  t.params.push_back(int_param("ring", 0, "the ring to show, 1 = innermost (0: the base ring, the last)", 0));
  t.metrics = {{"descriptor_range", "[low, high] of the base-ring scores the colours span"}};
  t.check = picture_check;
  t.run = [](NodeContext& ctx) {
    auto ds = ctx.in(kSource);
    auto dt = ctx.in(kTarget);
    const int rings = static_cast<int>(ds->scores.cols());
    const int ring = static_cast<int>(ctx.params().integer("ring"));
    if (ring > rings || dt->scores.cols() != rings)
      throw NodeError(fmt::format("ring {} asked of descriptors with {} and {} rings", ring, rings, dt->scores.cols()));
    if (!picture_wanted(ctx)) return;
    const int column = (ring == 0 ? rings : ring) - 1;
    std::vector<double> scores[2] = {vertex_scores(*ds, column), vertex_scores(*dt, column)};
    std::vector<double> both = scores[0];
    both.insert(both.end(), scores[1].begin(), scores[1].end());
    const auto [lo, hi] = robust_range(std::move(both));
    PicturePair pair = picture_pair(ds->geodesics->mesh->surface, dt->geodesics->mesh->surface, ctx.params());
    render::Scene scene;
    for (int side = 0; side < 2; ++side) {
      auto& layer = pair.layers[side];
      layer.colours.resize(layer.positions.size());
      for (size_t v = 0; v < layer.positions.size(); ++v)
        layer.colours[v] = std::isfinite(scores[side][v]) ? colormap::viridis((scores[side][v] - lo) / (hi - lo))
                                                          : colormap::Colour(0.6f, 0.6f, 0.6f);
      scene.meshes.push_back(layer);
    }
    const std::string file = write_picture(ctx, scene);
    ctx.metric("descriptor_range", nlohmann::json::array({lo, hi}));
    ctx.info(
        fmt::format("ring {} of {}, scores {:.4g} (dark) to {:.4g} (yellow), in {}", column + 1, rings, lo, hi, file));
  };
  return t;
}

}  // namespace isoring::nodes
