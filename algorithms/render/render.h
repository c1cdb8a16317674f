// Headless pictures of meshes, spheres and segments: offscreen OpenGL through Mesa's OSMesa (software,
// no display, no GPU), fixed-function lighting, supersampled for antialiasing.
#pragma once

#include "algorithms/render/colormap.h"
#include "algorithms/render/image.h"
#include "algorithms/geometry/surface.h"

#include <Eigen/Core>

#include <limits>
#include <vector>

namespace isoring::render {

using colormap::Colour;

// Positions are in camera space: x to the right, y up, the viewer on the +z side.
struct MeshLayer {
  std::vector<Vec3> positions;
  std::vector<Face> faces;
  std::vector<Colour> colours;  // one per vertex; empty paints the mesh light grey
};

struct Sphere {
  Vec3 centre;
  double radius;
  Colour colour;
};

struct Segment {
  Vec3 a, b;
  Colour colour;
};

struct Scene {
  std::vector<MeshLayer> meshes;
  std::vector<Sphere> spheres;
  std::vector<Segment> segments;  // drawn over everything, so every match shows
  Colour background{1, 1, 1};
};

struct RenderOptions {
  int width = 1600;
  int height = 800;  // 0: from the scene's aspect ratio (between a quarter and twice the width)
  // With height 0: a scene fitted taller than this is drawn this tall and proportionally narrower, so
  // that standing shapes side by side do not cost three times the pixels of lying ones (0: no limit).
  int max_height = 0;
  int supersample = 2;      // rendered this many times larger, then averaged down
  double line_width = 1.5;  // pixels of the final image
};

// An axis-aligned box growing to hold points (empty until the first).
struct Box {
  Vec3 lo = Vec3::Constant(std::numeric_limits<double>::infinity());
  Vec3 hi = Vec3::Constant(-std::numeric_limits<double>::infinity());
  void add(const Vec3& p, double pad = 0) {
    lo = lo.cwiseMin(p - Vec3::Constant(pad));
    hi = hi.cwiseMax(p + Vec3::Constant(pad));
  }
  bool empty() const { return !(lo.x() <= hi.x()); }
};

// Orthographic, fitted to the scene with a small margin. Thread-safe (renders one at a time).
// Throws std::runtime_error when OSMesa cannot make a context of that size.
Image render(const Scene& scene, const RenderOptions& options);

// World -> camera rotation. The camera looks horizontally (perpendicular to the unit `up`) along the
// direction in which `points` are thinnest, so the silhouette is widest; then it turns by `turn`
// degrees about up and rises by `tilt` degrees.
Eigen::Matrix3d camera_rotation(const std::vector<Vec3>& points, const Vec3& up, double turn, double tilt);

// Camera-space translations that set shapes side by side, left to right, centred on one line, with
// gaps of `gap` times the widest shape.
std::vector<Vec3> side_by_side(const std::vector<std::vector<Vec3>>& shapes, double gap);

}  // namespace isoring::render
