#include "nodes/picture.h"

#include "algorithms/render/image.h"

namespace isoring::nodes {

using namespace engine;

std::vector<ParamSpec> picture_params(const std::string& default_file) {
  return {
      bool_param("draw", true, "render the picture (false: the node does nothing, for runs that want numbers only)"),
      output_file_param("file", default_file, "PNG file name in the run folder", "draw"),
      int_param("width", 1600, "picture width in pixels", 64, 4096),
      int_param("height", 0, "picture height in pixels (0: fitted to the shapes)", 0, 4096),
      int_param("max_height", 1000,
                "with height 0, a taller fit is drawn this tall and proportionally narrower (0: no limit)", 0, 4096),
      choice_param("up", "z", {"x", "y", "z", "-x", "-y", "-z"}, "the world axis that points up in the picture"),
      real_param("turn", 0.0, "degrees to turn the camera about up, from the side where the shape is widest", -360,
                 360),
      real_param("tilt", 10.0, "degrees the camera looks down from the horizontal", -90, 90),
  };
}

namespace {
Vec3 axis(const std::string& name) {
  const double sign = name[0] == '-' ? -1 : 1;
  const char c = name.back();
  return sign * Vec3(c == 'x', c == 'y', c == 'z');
}
}  // namespace

PicturePair picture_pair(const Surface& first, const Surface& second, const Params& params) {
  PicturePair p;
  p.rotation =
      render::camera_rotation(first.positions, axis(params.string("up")), params.real("turn"), params.real("tilt"));
  const Surface* surfaces[2] = {&first, &second};
  std::vector<std::vector<Vec3>> rotated(2);
  for (int s = 0; s < 2; ++s) {
    rotated[s].reserve(surfaces[s]->positions.size());
    for (const Vec3& v : surfaces[s]->positions) rotated[s].push_back(p.rotation * v);
  }
  const std::vector<Vec3> shifts = render::side_by_side(rotated, 0.15);
  for (int s = 0; s < 2; ++s) {
    p.shift[s] = shifts[s];
    for (Vec3& v : rotated[s]) v += shifts[s];
    p.layers[s].positions = std::move(rotated[s]);
    p.layers[s].faces = surfaces[s]->faces;
  }
  return p;
}

std::optional<ContractProblem> picture_check(const ContractView& view) {
  const std::string& file = view.params().string("file");
  if (file.size() < 5 || file.substr(file.size() - 4) != ".png")
    return ContractProblem{"file", "picture file name \"" + file + "\" must end in .png"};
  return std::nullopt;
}

bool picture_wanted(NodeContext& ctx) {
  if (!ctx.has_run_folder() || !ctx.params().boolean("draw")) return false;
#if ISORING_HAVE_PICTURES
  return true;
#else
  ctx.warn("isoring was built without pictures (ISORING_WITH_PICTURES off, or OSMesa or libpng missing): no " +
           ctx.params().string("file"));
  return false;
#endif
}

std::string write_picture(NodeContext& ctx, const render::Scene& scene) {
  render::RenderOptions options;
  options.width = static_cast<int>(ctx.params().integer("width"));
  options.height = static_cast<int>(ctx.params().integer("height"));
  options.max_height = static_cast<int>(ctx.params().integer("max_height"));
  const std::string& file = ctx.params().string("file");
  try {
#if ISORING_HAVE_PICTURES
    ctx.write_file(file, encode_png(render::render(scene, options)));
#else
    (void)scene;
    throw NodeError("isoring was built without pictures (ISORING_WITH_PICTURES off, or OSMesa or libpng missing)");
#endif
  } catch (const std::runtime_error& e) {
    if (dynamic_cast<const NodeError*>(&e)) throw;
    throw NodeError(std::string("cannot make the picture: ") + e.what());
  }
  return file;
}

}  // namespace isoring::nodes
