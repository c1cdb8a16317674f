// Pictures: PNG round trip, the offscreen renderer against analytic cases (a sphere's disc has area
// pi r^2 in pixels), the camera, and the picture nodes through the engine (not blank, coloured as
// documented, skipped without a run folder, bad params refused).
#include "algorithms/render/image.h"
#include "algorithms/render/render.h"
#include "tests/node_runner.h"

#include <doctest/doctest.h>

#include <Eigen/LU>

#include <cmath>
#include <fstream>
#include <numbers>
#include <set>
#include <sstream>

using namespace isoring;
using isoring::testing::run_snippet;
namespace fs = std::filesystem;

namespace {

const std::string kPipeline = isoring::testing::kSmallPairGraph + R"(
  picture:  {type: picture_matches, in: {correspondences: match.correspondences, source: feat_src.features, target: feat_tgt.features}, params: {width: 400}}
  heatmap:  {type: picture_descriptor, in: {source: desc_src.descriptor, target: desc_tgt.descriptor}, params: {width: 400}}
)";

}  // namespace

#if ISORING_HAVE_PICTURES
namespace {

// Pixels that are not the white background.
int painted(const Image& im) {
  int n = 0;
  for (int y = 0; y < im.height; ++y)
    for (int x = 0; x < im.width; ++x) n += (im.pixel(x, y) >> 8) != 0xffffff;
  return n;
}

int distinct_colours(const Image& im) {
  std::set<std::uint32_t> c;
  for (int y = 0; y < im.height; ++y)
    for (int x = 0; x < im.width; ++x) c.insert(im.pixel(x, y));
  return static_cast<int>(c.size());
}

Image read_png(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return decode_png(s.str());
}

}  // namespace

TEST_CASE("PNG: encoding then decoding gives the same pixels, garbage is refused") {
  Image im;
  im.width = 7;
  im.height = 5;
  for (int i = 0; i < im.width * im.height * 4; ++i) im.rgba.push_back(static_cast<std::uint8_t>((i * 37) % 256));
  const std::string png = encode_png(im);
  CHECK(png.substr(1, 3) == "PNG");
  const Image back = decode_png(png);
  CHECK(back.width == 7);
  CHECK(back.height == 5);
  CHECK(back.rgba == im.rgba);
  CHECK_THROWS_AS(decode_png("not a png at all"), std::runtime_error);
  CHECK_THROWS_AS(decode_png(png.substr(0, png.size() / 2)), std::runtime_error);
  CHECK_THROWS_AS(encode_png(Image{}), std::runtime_error);
}

TEST_CASE("render: a sphere fills a disc of area pi r^2, lit and in its colour") {
  render::Scene scene;
  scene.spheres.push_back({Vec3(0, 0, 0), 1.0, {0.9f, 0.1f, 0.1f}});
  render::RenderOptions options;
  options.width = options.height = 200;
  const Image im = render::render(scene, options);
  REQUIRE(im.width == 200);
  REQUIRE(im.height == 200);
  // The scene's box (the sphere's) is fitted with a 4% margin: 100 / 1.04 pixels per unit.
  const double r = 100 / 1.04;
  const double disc = std::numbers::pi * r * r;
  // The icosphere (162 vertices) is inscribed in the sphere: its outline is a little inside the circle.
  CHECK(painted(im) == doctest::Approx(disc).epsilon(0.03));
  const std::uint32_t centre = im.pixel(100, 100);
  const int red = centre >> 24, green = (centre >> 16) & 255, blue = (centre >> 8) & 255;
  CHECK(red > 2 * green);
  CHECK(red > 2 * blue);
  // The key light is at the upper left: that side is brighter than the lower right.
  CHECK((im.pixel(70, 70) >> 24) > (im.pixel(130, 130) >> 24));
  CHECK((im.pixel(5, 5) >> 8) == 0xffffff);  // background in the corner
}

TEST_CASE("render: the same scene gives the same pixels, whatever was rendered before") {
  render::Scene sphere, lines;
  sphere.spheres.push_back({Vec3(0, 0, 0), 1.0, {0.2f, 0.5f, 0.9f}});
  lines.segments.push_back({Vec3(-1, -1, 0), Vec3(1, 1, 0), {1, 0, 0}});
  lines.background = {0, 0, 0};
  render::RenderOptions options;
  options.width = options.height = 120;
  const Image first = render::render(sphere, options);
  render::render(lines, options);  // blending on, depth test and lighting off at its end
  const Image again = render::render(sphere, options);
  CHECK(again.rgba == first.rgba);
}

TEST_CASE("render: a height of 0 follows the scene's aspect ratio, an impossible size is refused") {
  render::Scene scene;
  scene.segments.push_back({Vec3(0, 0, 0), Vec3(4, 1, 0), {0, 0, 0}});
  render::RenderOptions options;
  options.width = 400;
  options.height = 0;
  const Image im = render::render(scene, options);
  CHECK(im.width == 400);
  CHECK(im.height == 100);
  CHECK(painted(im) > 300);  // the segment is drawn
  options.width = 100000;
  CHECK_THROWS_AS(render::render(scene, options), std::runtime_error);
}

TEST_CASE("render: a tall fit over max_height is drawn that tall and proportionally narrower") {
  render::Scene scene;
  scene.segments.push_back({Vec3(0, 0, 0), Vec3(1, 2, 0), {0, 0, 0}});  // twice as tall as wide
  render::RenderOptions options;
  options.width = 400;
  options.height = 0;
  CHECK(render::render(scene, options).height == 800);  // no limit by default
  options.max_height = 300;
  const Image im = render::render(scene, options);
  CHECK(im.height == 300);
  CHECK(im.width == 150);
  CHECK(painted(im) > 100);
  // A fit under the limit, or a height given, is left alone.
  options.max_height = 1000;
  CHECK(render::render(scene, options).height == 800);
  options.height = 500;
  options.max_height = 300;
  const Image given = render::render(scene, options);
  CHECK(given.width == 400);
  CHECK(given.height == 500);
  options.max_height = -1;
  CHECK_THROWS_AS(render::render(scene, options), std::runtime_error);
}

#endif  // ISORING_HAVE_PICTURES

TEST_CASE("camera: a rotation that keeps up up and looks across the thinnest horizontal direction") {
  // Long in x, tall in z, thin in y.
  std::vector<Vec3> points;
  for (int i = 0; i < 50; ++i) points.push_back(Vec3(4.0 * std::cos(i), 0.3 * std::sin(3.0 * i), 2.0 * std::sin(i)));
  const Eigen::Matrix3d r = render::camera_rotation(points, Vec3(0, 0, 1), 0, 0);
  CHECK((r * r.transpose() - Eigen::Matrix3d::Identity()).norm() < 1e-12);
  CHECK(r.determinant() == doctest::Approx(1));
  CHECK((r * Vec3(0, 0, 1) - Vec3(0, 1, 0)).norm() < 1e-12);       // up is up in the picture
  CHECK(std::abs((r * Vec3(0, 1, 0)).z()) == doctest::Approx(1));  // the viewer looks along y
  // A tilt of 30 degrees looks down: up leans towards the viewer.
  const Eigen::Matrix3d tilted = render::camera_rotation(points, Vec3(0, 0, 1), 0, 30);
  CHECK((tilted * Vec3(0, 0, 1)).z() == doctest::Approx(0.5));
  // Side by side: the second shape starts right of the first, with the gap.
  std::vector<std::vector<Vec3>> shapes = {{Vec3(0, 0, 0), Vec3(2, 1, 0)}, {Vec3(10, 5, 0), Vec3(11, 7, 0)}};
  const auto shifts = render::side_by_side(shapes, 0.5);
  CHECK((shapes[0][1] + shifts[0]).x() == doctest::Approx(2));
  CHECK((shapes[1][0] + shifts[1]).x() == doctest::Approx(3));
  CHECK((shapes[1][0] + shifts[1]).y() == doctest::Approx(-1));  // centred on one line
}

#if ISORING_HAVE_PICTURES
TEST_CASE("picture nodes: PNGs that are not blank, in the run folder, none without one") {
  const fs::path dir = isoring::testing::fresh_dir("pictures");
  auto run = run_snippet(kPipeline, {}, 0, dir);
  REQUIRE_MESSAGE(run.result.ok, run.result.error);
  const Image matches = read_png(dir / "matches.png");
  CHECK(matches.width == 400);
  CHECK(matches.height >= 100);
  CHECK(painted(matches) > matches.width * matches.height / 20);
  CHECK(distinct_colours(matches) > 100);
  // Matched features are spheres in saturated colours, unlike the grey meshes.
  int saturated = 0;
  for (int y = 0; y < matches.height; ++y)
    for (int x = 0; x < matches.width; ++x) {
      const std::uint32_t p = matches.pixel(x, y);
      const int r = p >> 24, g = (p >> 16) & 255, b = (p >> 8) & 255;
      saturated += std::max({r, g, b}) - std::min({r, g, b}) > 80;
    }
  CHECK(saturated > 50);
  const Image heat = read_png(dir / "descriptor.png");
  CHECK(painted(heat) > heat.width * heat.height / 20);
  CHECK(distinct_colours(heat) > 100);
  CHECK(fs::exists(dir / "matches.view.json"));
  CHECK(fs::exists(dir / "report.html"));

  // With draw off (graphs/paper.yaml's pictures=false) they render nothing; the report is still made.
  const fs::path off = isoring::testing::fresh_dir("pictures-off");
  auto undrawn = run_snippet(kPipeline, {"picture.draw=false", "heatmap.draw=false"}, 0, off);
  REQUIRE_MESSAGE(undrawn.result.ok, undrawn.result.error);
  CHECK_FALSE(fs::exists(off / "matches.png"));
  CHECK_FALSE(fs::exists(off / "descriptor.png"));
  CHECK(fs::exists(off / "report.html"));

  // Without a run folder (as in sweeps) the nodes succeed and render nothing.
  auto bare = run_snippet(kPipeline);
  REQUIRE_MESSAGE(bare.result.ok, bare.result.error);
  for (const auto& r : bare.result.nodes) CHECK(r.files.empty());
}

#else
TEST_CASE("picture nodes: a build without pictures runs them, warns and writes no PNG") {
  const fs::path dir = isoring::testing::fresh_dir("pictures-none");
  auto run = run_snippet(kPipeline, {}, 0, dir);
  REQUIRE_MESSAGE(run.result.ok, run.result.error);
  CHECK_FALSE(fs::exists(dir / "matches.png"));
  CHECK_FALSE(fs::exists(dir / "descriptor.png"));
  CHECK(fs::exists(dir / "report.html"));
}
#endif

TEST_CASE("picture nodes: a bad file name or ring is refused naming the node") {
  const fs::path dir = isoring::testing::fresh_dir("pictures-bad");
  CHECK_THROWS_WITH(run_snippet(kPipeline, {"picture.file=matches.jpg"}, 0, dir),
                    doctest::Contains("nodes.picture.params.file: picture file name \"matches.jpg\" must end in .png"));
  auto bad_ring = run_snippet(kPipeline, {"heatmap.ring=4"}, 0, dir);
  CHECK_FALSE(bad_ring.result.ok);
  CHECK(bad_ring.result.error.find(
            "node 'heatmap' (picture_descriptor): ring 4 asked of descriptors with 3 and 3 rings") == 0);
  CHECK_THROWS_WITH(run_snippet(kPipeline, {"picture.width=10"}), doctest::Contains("width"));
  // Also where nothing would be drawn (no run folder), so a sweep reports it too: at load.
  CHECK_THROWS_WITH(run_snippet(kPipeline, {"heatmap.file=heat"}),
                    doctest::Contains("nodes.heatmap.params.file: picture file name \"heat\" must end in .png"));
}
