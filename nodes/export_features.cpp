// export_features: Features -> files: features.csv (vertex, x, y, z, ring scores) and the mesh as PLY
// coloured by the base-ring score.
#include "nodes/builtin.h"
#include "algorithms/geometry/sampling.h"
#include "engine/context.h"
#include "nodes/types.h"

#include <fmt/format.h>

#include <algorithm>

namespace isoring::nodes {

using namespace engine;

namespace {

// Blue (low) to red (high), through white.
std::array<int, 3> heat_colour(double t) {
  t = std::clamp(t, 0.0, 1.0);
  if (t < 0.5) {
    double a = t / 0.5;
    return {static_cast<int>(255 * a), static_cast<int>(255 * a), 255};
  }
  double a = (t - 0.5) / 0.5;
  return {255, static_cast<int>(255 * (1 - a)), static_cast<int>(255 * (1 - a))};
}

std::string features_csv(const Features& f) {
  const Surface& s = f.descriptor->geodesics->mesh->surface;
  std::string out = "vertex,x,y,z";
  for (size_t r = 0; r < f.descriptor->radii.size(); ++r) out += fmt::format(",ring{}", r + 1);
  out += "\n";
  for (size_t i = 0; i < f.vertices.size(); ++i) {
    const Vec3& p = s.positions[f.vertices[i]];
    out += fmt::format("{},{:.9g},{:.9g},{:.9g}", f.vertices[i], p.x(), p.y(), p.z());
    for (int r = 0; r < f.scores.cols(); ++r) out += fmt::format(",{:.9g}", f.scores(static_cast<int>(i), r));
    out += "\n";
  }
  return out;
}

std::string coloured_ply(const Descriptor& d) {
  const Surface& s = d.geodesics->mesh->surface;
  const geodesic::Balls& balls = d.geodesics->balls;
  // Every vertex gets the score of its vicinity, or of the nearest centre when only some have one.
  Eigen::VectorXd base(s.n_vertices());
  if (balls.centres.empty()) {
    base = d.scores.col(d.scores.cols() - 1);
  } else {
    std::vector<char> is_centre(s.n_vertices(), 0);
    std::vector<int> row_of(s.n_vertices(), -1);
    for (int r = 0; r < balls.rows(); ++r) {
      is_centre[balls.centre(r)] = 1;
      row_of[balls.centre(r)] = r;
    }
    std::vector<int> nearest = sampling::nearest_labelled(s, is_centre);
    for (int v = 0; v < s.n_vertices(); ++v)
      base[v] = nearest[v] >= 0 ? d.scores(row_of[nearest[v]], d.scores.cols() - 1) : 0.0;
  }
  const double lo = base.minCoeff(), hi = base.maxCoeff();
  std::string out = fmt::format(
      "ply\nformat ascii 1.0\ncomment base-ring vicinity area score as colour, from {:.6g} (blue) to {:.6g} (red)\n"
      "element vertex {}\nproperty float x\nproperty float y\nproperty float z\nproperty float score\n"
      "property uchar red\nproperty uchar green\nproperty uchar blue\nelement face {}\n"
      "property list uchar int vertex_indices\nend_header\n",
      lo, hi, s.n_vertices(), s.n_faces());
  for (int v = 0; v < s.n_vertices(); ++v) {
    auto c = heat_colour(hi > lo ? (base[v] - lo) / (hi - lo) : 0.5);
    const Vec3& p = s.positions[v];
    out += fmt::format("{:.9g} {:.9g} {:.9g} {:.6g} {} {} {}\n", p.x(), p.y(), p.z(), base[v], c[0], c[1], c[2]);
  }
  for (const Face& f : s.faces) out += fmt::format("3 {} {} {}\n", f[0], f[1], f[2]);
  return out;
}

constexpr Input<Features> kFeaturesIn{"features", "the features to write"};
constexpr Output<Features> kFeaturesOut{"features", "the same features, passed on"};

}  // namespace

NodeType export_features_node_type() {
  NodeType t;
  t.name = "export_features";
  t.doc = "Writes the features as CSV and the mesh as PLY coloured by the base-ring score, into the run folder";
  t.inputs = {kFeaturesIn};
  t.outputs = {kFeaturesOut};
  t.params = {
      output_file_param("csv", "features.csv", "CSV file name in the run folder (empty: none)"),
      output_file_param("ply", "", "coloured PLY file name in the run folder (empty: none)"),
  };
  t.run = [](NodeContext& ctx) {
    auto f = ctx.in(kFeaturesIn);
    if (!ctx.params().string("csv").empty()) ctx.write_file(ctx.params().string("csv"), features_csv(*f));
    if (!ctx.params().string("ply").empty()) ctx.write_file(ctx.params().string("ply"), coloured_ply(*f->descriptor));
    ctx.out(kFeaturesOut, std::move(f));
  };
  return t;
}

}  // namespace isoring::nodes
