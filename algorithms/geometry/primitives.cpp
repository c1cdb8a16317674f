#include "algorithms/geometry/primitives.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <numbers>
#include <random>
#include <stdexcept>
#include <utility>

namespace isoring::primitives {

Surface grid(int nx, int ny, double width, double height) {
  if (nx < 2 || ny < 2) throw std::invalid_argument("primitives::grid needs at least 2 x 2 vertices");
  std::vector<Vec3> positions;
  positions.reserve(static_cast<size_t>(nx) * ny);
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i)
      positions.emplace_back(width * (static_cast<double>(i) / (nx - 1) - 0.5),
                             height * (static_cast<double>(j) / (ny - 1) - 0.5), 0.0);
  std::vector<Face> faces;
  faces.reserve(2 * static_cast<size_t>(nx - 1) * (ny - 1));
  for (int j = 0; j + 1 < ny; ++j) {
    for (int i = 0; i + 1 < nx; ++i) {
      const int v00 = j * nx + i, v10 = v00 + 1, v01 = v00 + nx, v11 = v01 + 1;
      if ((i + j) % 2 == 0) {
        faces.push_back({v00, v10, v11});
        faces.push_back({v00, v11, v01});
      } else {
        faces.push_back({v00, v10, v01});
        faces.push_back({v10, v11, v01});
      }
    }
  }
  return Surface::build(std::move(positions), std::move(faces));
}

namespace {

// Ring k of the disc starts at index 1 + 3k(k-1) and holds 6k vertices.
int ring_start(int k) { return k == 0 ? 0 : 1 + 3 * k * (k - 1); }

std::pair<std::vector<Vec3>, std::vector<Face>> disc_arrays(double radius, int rings) {
  if (rings < 1) throw std::invalid_argument("primitives::disc needs at least one ring");
  std::vector<Vec3> positions{Vec3::Zero()};
  for (int k = 1; k <= rings; ++k) {
    const int n = 6 * k;
    const double r = radius * k / rings;
    for (int j = 0; j < n; ++j) {
      const double angle = 2.0 * std::numbers::pi * j / n;
      positions.emplace_back(r * std::cos(angle), r * std::sin(angle), 0.0);
    }
  }
  std::vector<Face> faces;
  for (int j = 0; j < 6; ++j) faces.push_back({0, 1 + j, 1 + (j + 1) % 6});
  // Zip ring k-1 (m vertices) to ring k (n vertices), always advancing the ring whose next vertex
  // comes first in angle.
  for (int k = 2; k <= rings; ++k) {
    const int m = 6 * (k - 1), n = 6 * k;
    const int in = ring_start(k - 1), out = ring_start(k);
    int i = 0, j = 0;
    while (i < m || j < n) {
      const bool advance_outer = j < n && (i == m || static_cast<double>(j + 1) / n <= static_cast<double>(i + 1) / m);
      if (advance_outer) {
        faces.push_back({in + i % m, out + j, out + (j + 1) % n});
        ++j;
      } else {
        faces.push_back({in + i, out + j % n, in + (i + 1) % m});
        ++i;
      }
    }
  }
  return {std::move(positions), std::move(faces)};
}

double signed_area_z(const Vec3& a, const Vec3& b, const Vec3& c) {
  return 0.5 * ((b.x() - a.x()) * (c.y() - a.y()) - (b.y() - a.y()) * (c.x() - a.x()));
}

}  // namespace

Surface disc(double radius, int rings) {
  auto [positions, faces] = disc_arrays(radius, rings);
  return Surface::build(std::move(positions), std::move(faces));
}

Surface two_copies(const Surface& surface, double shift) {
  std::vector<Vec3> positions = surface.positions;
  std::vector<Face> faces = surface.faces;
  const int n = surface.n_vertices();
  for (const Vec3& p : surface.positions) positions.push_back(p + Vec3(shift, 0.0, 0.0));
  for (const Face& f : surface.faces) faces.push_back({f[0] + n, f[1] + n, f[2] + n});
  return Surface::build(std::move(positions), std::move(faces));
}

Surface irregular_disc(double radius, int rings, unsigned seed) {
  auto arrays = disc_arrays(radius, rings);
  std::vector<Vec3>& positions = arrays.first;  // not a structured binding: clang < 16 cannot capture one
  const std::vector<Face>& faces = arrays.second;
  const int nv = static_cast<int>(positions.size());
  std::vector<std::vector<int>> vertex_faces(nv);
  for (int f = 0; f < static_cast<int>(faces.size()); ++f)
    for (int v : faces[f]) vertex_faces[v].push_back(f);
  std::vector<double> original(faces.size());
  for (size_t f = 0; f < faces.size(); ++f)
    original[f] = signed_area_z(positions[faces[f][0]], positions[faces[f][1]], positions[faces[f][2]]);

  // mt19937's output sequence is fixed by the standard (distributions are not), so map it by hand.
  std::mt19937 rng(seed);
  auto uniform = [&rng] { return static_cast<double>(rng()) / 4294967296.0; };
  const double spacing = radius / rings;
  const int interior_end = ring_start(rings);  // the outer ring stays on the circle
  for (int v = 1; v < interior_end; ++v) {
    const double angle = 2.0 * std::numbers::pi * uniform();
    const double length = 0.4 * spacing * std::sqrt(uniform());
    const Vec3 home = positions[v];
    // Halve the jitter until no incident triangle flips or collapses below 2% of its area.
    for (double scale = 1.0; scale > 1e-3; scale *= 0.5) {
      positions[v] = home + scale * length * Vec3(std::cos(angle), std::sin(angle), 0.0);
      const bool ok = std::all_of(vertex_faces[v].begin(), vertex_faces[v].end(), [&](int f) {
        const double a = signed_area_z(positions[faces[f][0]], positions[faces[f][1]], positions[faces[f][2]]);
        return a * original[f] > 0.0 && std::abs(a) > 0.02 * std::abs(original[f]);
      });
      if (ok) break;
      positions[v] = home;
    }
  }
  return Surface::build(std::move(arrays.first), std::move(arrays.second));
}

Surface icosphere(double radius, int subdivisions) {
  if (subdivisions < 0) throw std::invalid_argument("primitives::icosphere needs subdivisions >= 0");
  const double phi = (1.0 + std::sqrt(5.0)) / 2.0;
  std::vector<Vec3> positions = {{-1, phi, 0},  {1, phi, 0},  {-1, -phi, 0}, {1, -phi, 0}, {0, -1, phi},  {0, 1, phi},
                                 {0, -1, -phi}, {0, 1, -phi}, {phi, 0, -1},  {phi, 0, 1},  {-phi, 0, -1}, {-phi, 0, 1}};
  std::vector<Face> faces = {{0, 11, 5},  {0, 5, 1},  {0, 1, 7},  {0, 7, 10}, {0, 10, 11}, {1, 5, 9}, {5, 11, 4},
                             {11, 10, 2}, {10, 7, 6}, {7, 1, 8},  {3, 9, 4},  {3, 4, 2},   {3, 2, 6}, {3, 6, 8},
                             {3, 8, 9},   {4, 9, 5},  {2, 4, 11}, {6, 2, 10}, {8, 6, 7},   {9, 8, 1}};
  for (Vec3& p : positions) p.normalize();
  for (int s = 0; s < subdivisions; ++s) {
    std::map<std::pair<int, int>, int> midpoints;
    auto midpoint = [&](int a, int b) {
      const auto key = std::minmax(a, b);
      const auto [it, inserted] = midpoints.try_emplace(key, static_cast<int>(positions.size()));
      if (inserted) positions.push_back((positions[a] + positions[b]).normalized());
      return it->second;
    };
    std::vector<Face> finer;
    finer.reserve(4 * faces.size());
    for (const Face& f : faces) {
      const int ab = midpoint(f[0], f[1]), bc = midpoint(f[1], f[2]), ca = midpoint(f[2], f[0]);
      finer.push_back({f[0], ab, ca});
      finer.push_back({f[1], bc, ab});
      finer.push_back({f[2], ca, bc});
      finer.push_back({ab, bc, ca});
    }
    faces = std::move(finer);
  }
  for (Vec3& p : positions) p *= radius;
  return Surface::build(std::move(positions), std::move(faces));
}

}  // namespace isoring::primitives
