#include "algorithms/render/render.h"

#include "algorithms/render/osmesa_api.h"

#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <mutex>
#include <numbers>
#include <stdexcept>
#include <string>

namespace isoring::render {

namespace {

// Area-weighted vertex normals (unnormalized face normals summed).
std::vector<Eigen::Vector3f> vertex_normals(const MeshLayer& m) {
  std::vector<Vec3> n(m.positions.size(), Vec3::Zero());
  for (const Face& f : m.faces) {
    const Vec3 fn = (m.positions[f[1]] - m.positions[f[0]]).cross(m.positions[f[2]] - m.positions[f[0]]);
    for (int v : f) n[v] += fn;
  }
  std::vector<Eigen::Vector3f> out(n.size());
  for (size_t i = 0; i < n.size(); ++i) {
    const double len = n[i].norm();
    out[i] = (len > 0 ? Vec3(n[i] / len) : Vec3(0, 0, 1)).cast<float>();
  }
  return out;
}

// A unit icosphere, subdivided twice (162 vertices).
struct UnitSphere {
  std::vector<Eigen::Vector3f> points;
  std::vector<unsigned> indices;
};

const UnitSphere& unit_sphere() {
  static const UnitSphere sphere = [] {
    const float t = static_cast<float>((1 + std::sqrt(5.0)) / 2);
    UnitSphere s;
    s.points = {{-1, t, 0},  {1, t, 0},  {-1, -t, 0}, {1, -t, 0}, {0, -1, t},  {0, 1, t},
                {0, -1, -t}, {0, 1, -t}, {t, 0, -1},  {t, 0, 1},  {-t, 0, -1}, {-t, 0, 1}};
    s.indices = {0, 11, 5, 0, 5, 1, 0, 1, 7, 0, 7, 10, 0, 10, 11, 1, 5, 9, 5, 11, 4,  11, 10, 2,  10, 7, 6, 7, 1, 8,
                 3, 9,  4, 3, 4, 2, 3, 2, 6, 3, 6, 8,  3, 8,  9,  4, 9, 5, 2, 4,  11, 6,  2,  10, 8,  6, 7, 9, 8, 1};
    for (auto& p : s.points) p.normalize();
    for (int level = 0; level < 2; ++level) {
      std::vector<unsigned> next;
      std::map<std::pair<unsigned, unsigned>, unsigned> middle;
      auto mid = [&](unsigned a, unsigned b) {
        auto key = std::minmax(a, b);
        auto it = middle.find(key);
        if (it != middle.end()) return it->second;
        s.points.push_back((s.points[a] + s.points[b]).normalized());
        return middle[key] = static_cast<unsigned>(s.points.size() - 1);
      };
      for (size_t k = 0; k < s.indices.size(); k += 3) {
        const unsigned a = s.indices[k], b = s.indices[k + 1], c = s.indices[k + 2];
        const unsigned ab = mid(a, b), bc = mid(b, c), ca = mid(c, a);
        next.insert(next.end(), {a, ab, ca, b, bc, ab, c, ca, bc, ab, bc, ca});
      }
      s.indices = std::move(next);
    }
    return s;
  }();
  return sphere;
}

void set_lights(const OsMesaApi& gl) {
  gl.glEnable(GL_LIGHTING);
  gl.glLightModeli(GL_LIGHT_MODEL_TWO_SIDE, GL_TRUE);  // faces of either orientation are lit
  const GLfloat ambient[] = {0.25f, 0.25f, 0.25f, 1};
  gl.glLightModelfv(GL_LIGHT_MODEL_AMBIENT, ambient);
  // A key light from the upper left in front, and a weaker fill from the right.
  const GLfloat key_position[] = {-0.4f, 0.6f, 1.0f, 0}, key_colour[] = {0.75f, 0.75f, 0.75f, 1};
  const GLfloat fill_position[] = {0.7f, -0.2f, 0.6f, 0}, fill_colour[] = {0.3f, 0.3f, 0.3f, 1};
  gl.glEnable(GL_LIGHT0);
  gl.glLightfv(GL_LIGHT0, GL_POSITION, key_position);
  gl.glLightfv(GL_LIGHT0, GL_DIFFUSE, key_colour);
  gl.glEnable(GL_LIGHT1);
  gl.glLightfv(GL_LIGHT1, GL_POSITION, fill_position);
  gl.glLightfv(GL_LIGHT1, GL_DIFFUSE, fill_colour);
  gl.glEnable(GL_COLOR_MATERIAL);
  gl.glColorMaterial(GL_FRONT_AND_BACK, GL_AMBIENT_AND_DIFFUSE);
  gl.glEnable(GL_NORMALIZE);
}

void draw_mesh(const OsMesaApi& gl, const MeshLayer& m) {
  if (m.faces.empty()) return;
  std::vector<Eigen::Vector3f> positions(m.positions.size());
  for (size_t i = 0; i < positions.size(); ++i) positions[i] = m.positions[i].cast<float>();
  const std::vector<Eigen::Vector3f> normals = vertex_normals(m);
  std::vector<Colour> colours = m.colours;
  if (colours.size() != positions.size()) colours.assign(positions.size(), Colour(0.78f, 0.78f, 0.76f));
  std::vector<unsigned> indices;
  indices.reserve(3 * m.faces.size());
  for (const Face& f : m.faces) indices.insert(indices.end(), {unsigned(f[0]), unsigned(f[1]), unsigned(f[2])});
  gl.glEnableClientState(GL_VERTEX_ARRAY);
  gl.glEnableClientState(GL_NORMAL_ARRAY);
  gl.glEnableClientState(GL_COLOR_ARRAY);
  gl.glVertexPointer(3, GL_FLOAT, sizeof(Eigen::Vector3f), positions.data());
  gl.glNormalPointer(GL_FLOAT, sizeof(Eigen::Vector3f), normals.data());
  gl.glColorPointer(3, GL_FLOAT, sizeof(Colour), colours.data());
  gl.glDrawElements(GL_TRIANGLES, static_cast<GLsizei>(indices.size()), GL_UNSIGNED_INT, indices.data());
  gl.glDisableClientState(GL_COLOR_ARRAY);
  gl.glDisableClientState(GL_NORMAL_ARRAY);
  gl.glDisableClientState(GL_VERTEX_ARRAY);
}

void draw_spheres(const OsMesaApi& gl, const std::vector<Sphere>& spheres) {
  const UnitSphere& u = unit_sphere();
  gl.glEnableClientState(GL_VERTEX_ARRAY);
  gl.glEnableClientState(GL_NORMAL_ARRAY);
  gl.glVertexPointer(3, GL_FLOAT, sizeof(Eigen::Vector3f), u.points.data());
  gl.glNormalPointer(GL_FLOAT, sizeof(Eigen::Vector3f), u.points.data());
  for (const Sphere& s : spheres) {
    gl.glPushMatrix();
    gl.glTranslated(s.centre.x(), s.centre.y(), s.centre.z());
    gl.glScaled(s.radius, s.radius, s.radius);
    gl.glColor3f(s.colour.x(), s.colour.y(), s.colour.z());
    gl.glDrawElements(GL_TRIANGLES, static_cast<GLsizei>(u.indices.size()), GL_UNSIGNED_INT, u.indices.data());
    gl.glPopMatrix();
  }
  gl.glDisableClientState(GL_NORMAL_ARRAY);
  gl.glDisableClientState(GL_VERTEX_ARRAY);
}

void draw_segments(const OsMesaApi& gl, const std::vector<Segment>& segments, double width) {
  if (segments.empty()) return;
  gl.glDisable(GL_LIGHTING);
  gl.glDisable(GL_DEPTH_TEST);
  gl.glEnable(GL_BLEND);
  gl.glBlendFunc(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA);
  gl.glLineWidth(static_cast<GLfloat>(width));
  gl.glBegin(GL_LINES);
  for (const Segment& s : segments) {
    gl.glColor4f(s.colour.x(), s.colour.y(), s.colour.z(), 0.85f);
    gl.glVertex3d(s.a.x(), s.a.y(), s.a.z());
    gl.glVertex3d(s.b.x(), s.b.y(), s.b.z());
  }
  gl.glEnd();
}

}  // namespace

Image render(const Scene& scene, const RenderOptions& options) {
  if (options.width < 1 || options.height < 0 || options.max_height < 0 || options.supersample < 1)
    throw std::runtime_error("picture size must be positive");
  Box box;
  for (const auto& m : scene.meshes)
    for (const Vec3& p : m.positions) box.add(p);
  for (const auto& s : scene.spheres) box.add(s.centre, s.radius);
  for (const auto& s : scene.segments) {
    box.add(s.a);
    box.add(s.b);
  }
  if (box.empty()) box.add(Vec3::Zero(), 1);
  // Fit the box into the picture's aspect ratio, with a 4% margin.
  Vec3 centre = (box.lo + box.hi) / 2, half = (box.hi - box.lo) / 2 * 1.04;
  half = half.cwiseMax(Vec3::Constant(1e-9 + 1e-6 * half.maxCoeff()));
  int width = options.width;
  int height = options.height;
  if (height == 0) {
    const double tall = std::clamp(half.y() / half.x(), 0.25, 2.0);
    height = static_cast<int>(std::lround(tall * width));
    if (options.max_height > 0 && height > options.max_height) {
      height = options.max_height;
      width = std::max(1, static_cast<int>(std::lround(height / tall)));
    }
  }
  const int w = width * options.supersample, h = height * options.supersample;
  // llvmpipe's largest framebuffer; checked before the buffer is allocated.
  constexpr int kMaxSide = 16384;
  if (w > kMaxSide || h > kMaxSide)
    throw std::runtime_error(fmt::format("a {}x{} picture ({}x supersampled) is larger than the renderer's {}x{}",
                                         width, height, options.supersample, kMaxSide, kMaxSide));
  const double aspect = static_cast<double>(w) / h;
  if (half.x() / half.y() < aspect)
    half.x() = half.y() * aspect;
  else
    half.y() = half.x() / aspect;

  // One context for the process, made current by one render at a time: creating a context (and
  // compiling its shaders) took about a third of a picture's time. It is never destroyed.
  static std::mutex mutex;
  std::lock_guard lock(mutex);
  const OsMesaApi& gl = osmesa();
  static OSMesaContext context = gl.OSMesaCreateContextExt(OSMESA_RGBA, 24, 0, 0, nullptr);
  if (!context) throw std::runtime_error("OSMesa could not create a rendering context");
  Image big;
  big.width = w;
  big.height = h;
  big.rgba.assign(4 * static_cast<size_t>(w) * h, 0);
  if (!gl.OSMesaMakeCurrent(context, big.rgba.data(), GL_UNSIGNED_BYTE, w, h))
    throw std::runtime_error("OSMesa could not render a " + std::to_string(w) + "x" + std::to_string(h) + " picture");
  gl.OSMesaPixelStore(OSMESA_Y_UP, 0);  // rows from the top, as PNG stores them
  GLint max_size[2] = {0, 0};
  gl.glGetIntegerv(GL_MAX_VIEWPORT_DIMS, max_size);
  if (w > max_size[0] || h > max_size[1])
    throw std::runtime_error("a " + std::to_string(w) + "x" + std::to_string(h) + " picture is larger than OSMesa's " +
                             std::to_string(max_size[0]) + "x" + std::to_string(max_size[1]));

  gl.glViewport(0, 0, w, h);
  gl.glDisable(GL_BLEND);  // the context is reused: the last render's segments left blending on
  gl.glClearColor(scene.background.x(), scene.background.y(), scene.background.z(), 1);
  gl.glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
  gl.glMatrixMode(GL_PROJECTION);
  gl.glLoadIdentity();
  // The viewer looks down -z: visible depths are [-far, -near].
  gl.glOrtho(centre.x() - half.x(), centre.x() + half.x(), centre.y() - half.y(), centre.y() + half.y(),
             -(centre.z() + half.z()) - 1e-3 * half.z(), -(centre.z() - half.z()) + 1e-3 * half.z());
  gl.glMatrixMode(GL_MODELVIEW);
  gl.glLoadIdentity();
  gl.glEnable(GL_DEPTH_TEST);
  set_lights(gl);
  for (const auto& m : scene.meshes) draw_mesh(gl, m);
  draw_spheres(gl, scene.spheres);
  draw_segments(gl, scene.segments, options.line_width * options.supersample);
  gl.glFinish();
  gl.OSMesaMakeCurrent(nullptr, nullptr, GL_UNSIGNED_BYTE, 0, 0);
  for (size_t i = 3; i < big.rgba.size(); i += 4) big.rgba[i] = 255;  // opaque, whatever alpha blending left
  return downsample(big, options.supersample);
}

}  // namespace isoring::render
