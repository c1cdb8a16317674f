// picture_matches: Correspondences x source Features x target Features -> matches.png (thesis figure
// 6.9): the two meshes side by side, features as spheres, each match in its own colour on both sides,
// joined by a line. A match's colour follows where its source feature sits in the picture, so a good
// map shows the same colour pattern on both meshes. Also writes the scene as JSON for the report's
// interactive view.
#include "nodes/builtin.h"
#include "engine/context.h"
#include "engine/json_dump.h"
#include "nodes/picture.h"
#include "nodes/types.h"

#include <algorithm>
#include <cmath>
#include <set>

namespace isoring::nodes {

using namespace engine;

namespace {

std::string hex(const colormap::Colour& c) {
  auto byte = [](float x) { return static_cast<int>(std::lround(std::clamp(x, 0.0f, 1.0f) * 255)); };
  return fmt::format("#{:02x}{:02x}{:02x}", byte(c.x()), byte(c.y()), byte(c.z()));
}

nlohmann::json xyz(const Vec3& p) { return nlohmann::json::array({p.x(), p.y(), p.z()}); }

// Up to `most` vertices of each drawn mesh, evenly strided, for the interactive view.
nlohmann::json view_json(const PicturePair& pair, const render::Scene& scene, size_t most) {
  nlohmann::json shapes = nlohmann::json::array();
  for (const auto& layer : pair.layers) {
    nlohmann::json points = nlohmann::json::array();
    const size_t step = std::max<size_t>(1, layer.positions.size() / most);
    for (size_t i = 0; i < layer.positions.size(); i += step) points.push_back(xyz(layer.positions[i]));
    shapes.push_back(points);
  }
  nlohmann::json spheres = nlohmann::json::array(), segments = nlohmann::json::array();
  for (const auto& s : scene.spheres) spheres.push_back({xyz(s.centre), s.radius, hex(s.colour)});
  for (const auto& s : scene.segments) segments.push_back({xyz(s.a), xyz(s.b), hex(s.colour)});
  return {{"shapes", shapes}, {"spheres", spheres}, {"segments", segments}};
}

constexpr Input<Correspondences> kCorrespondences{"correspondences", "the matches (the preferred map is drawn)"};
constexpr Input<Features> kSource{"source", "the source features (unmatched ones are drawn small and grey)"};
constexpr Input<Features> kTarget{"target", "the target features"};

}  // namespace

NodeType picture_matches_node_type() {
  NodeType t;
  t.name = "picture_matches";
  t.doc =
      "PNG of the matches: both meshes side by side, features as spheres, matched pairs in one colour joined "
      "by lines (skipped without a run folder, as in sweeps, or with draw off)";
  t.inputs = {kCorrespondences, kSource, kTarget};
  t.outputs = {};
  t.params = picture_params("matches.png");
  t.params.push_back(real_param("sphere", 0.012, "sphere radius over sqrt(source area)", 0.0, 1.0, true));
  t.params.push_back(bool_param("lines", true, "join matched features by lines"));
  t.params.push_back(output_file_param("view", "matches.view.json",
                                       "scene file for the report's interactive view (empty: none)", "draw"));
  t.check = picture_check;
  t.run = [](NodeContext& ctx) {
    auto c = ctx.in(kCorrespondences);
    auto fs = ctx.in(kSource);
    auto ft = ctx.in(kTarget);
    if (fs->descriptor->geodesics->mesh != c->source || ft->descriptor->geodesics->mesh != c->target)
      throw NodeError("the features are not on the correspondences' meshes (source features first)");
    if (!picture_wanted(ctx)) return;  // nothing to write to, or not wanted: do not spend the time
    const Params& p = ctx.params();
    PicturePair pair = picture_pair(c->source->surface, c->target->surface, p);
    const double radius = p.real("sphere") * std::sqrt(c->source->surface.area);

    // Colour by the source position in the picture: hue left to right, brightness bottom to top.
    const auto& src = pair.layers[0].positions;
    Vec3 lo = src.empty() ? Vec3::Zero() : src[0], hi = lo;
    for (const Vec3& q : src) {
      lo = lo.cwiseMin(q);
      hi = hi.cwiseMax(q);
    }
    const Vec3 extent = (hi - lo).cwiseMax(Vec3::Constant(1e-12));
    render::Scene scene;
    std::set<int> matched[2];
    for (size_t k = 0; k < c->matches.size(); ++k) {
      if (!c->preferred(k)) continue;
      const Match& m = c->matches[k];
      const Vec3 a = pair.at(0, c->source->surface.positions[m.source_vertex]);
      const Vec3 b = pair.at(1, c->target->surface.positions[m.target_vertex]);
      const Vec3 u = (a - lo).cwiseQuotient(extent);
      const auto colour = colormap::hsv(0.8 * u.x(), 0.85, 0.55 + 0.45 * u.y());
      scene.spheres.push_back({a, radius, colour});
      scene.spheres.push_back({b, radius, colour});
      if (p.boolean("lines")) scene.segments.push_back({a, b, colour});
      matched[0].insert(m.source_vertex);
      matched[1].insert(m.target_vertex);
    }
    const Features* features[2] = {fs.get(), ft.get()};
    for (int side = 0; side < 2; ++side) {
      const Surface& s = side == 0 ? c->source->surface : c->target->surface;
      for (int v : features[side]->vertices)
        if (!matched[side].count(v))
          scene.spheres.push_back({pair.at(side, s.positions[v]), 0.6 * radius, {0.55f, 0.55f, 0.55f}});
    }
    scene.meshes = {pair.layers[0], pair.layers[1]};
    const std::string file = write_picture(ctx, scene);
    ctx.info(fmt::format("{} matches drawn in {}", matched[0].size(), file));
    if (!p.string("view").empty()) ctx.write_file(p.string("view"), dump_json(view_json(pair, scene, 4000)) + "\n");
  };
  return t;
}

}  // namespace isoring::nodes
