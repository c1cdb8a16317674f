#include "algorithms/geometry/procedural.h"

#include <cmath>
#include <numbers>
#include <stdexcept>

namespace isoring::procedural {

namespace {

constexpr double kLength = 4.0;
constexpr double kRadius = 0.4;

struct Bump {
  double s;       // position along the axis, 0..1
  double theta;   // angle around the axis
  double height;  // radial growth
  double width;   // in axis units
};

// Limbs, a head, a tail and a hump: different sizes, no mirror symmetry, so every feature is
// distinguishable and left-right is well defined.
constexpr Bump kBumps[] = {
    {0.07, 0.3, 0.45, 0.10}, {0.30, 1.9, 0.30, 0.13}, {0.34, 4.1, 0.22, 0.09}, {0.62, 2.6, 0.38, 0.11},
    {0.70, 5.2, 0.18, 0.15}, {0.93, 3.6, 0.50, 0.08}, {0.50, 0.9, 0.12, 0.20},
};

double radius_at(double s, double theta, bool symmetric) {
  double r = kRadius * std::pow(std::sin(std::numbers::pi * s), 0.6);
  for (const Bump& b : kBumps)
    for (int side = 0; side < (symmetric ? 2 : 1); ++side) {
      const double bump_theta = side == 0 ? b.theta : -b.theta;
      double ds = (s - b.s) * kLength;
      double dt = std::remainder(theta - bump_theta, 2 * std::numbers::pi) * kRadius;
      r += b.height * std::pow(std::sin(std::numbers::pi * s), 0.6) *
           std::exp(-(ds * ds + dt * dt) / (2 * b.width * b.width));
    }
  return r;
}

Vec3 pose(double x, double y, double z, const CreatureOptions& o) {
  // Twist the cross section, then bend the axis along an arc that keeps its length.
  const double s = x / kLength + 0.5;
  const double a = o.twist * (s - 0.5);
  const double yt = std::cos(a) * y - std::sin(a) * z;
  const double zt = std::sin(a) * y + std::cos(a) * z;
  if (o.bend == 0.0) return {x, yt, zt};
  const double bend_radius = kLength / o.bend;
  const double phi = x / bend_radius;
  return {(bend_radius - yt) * std::sin(phi), bend_radius - (bend_radius - yt) * std::cos(phi), zt};
}

}  // namespace

Surface creature(const CreatureOptions& o) {
  const int rings = std::max(3, o.segments);
  const int around = std::max(3, o.around);
  std::vector<Vec3> positions;
  std::vector<Face> faces;
  positions.push_back(pose(-kLength / 2, 0, 0, o));  // pole at s = 0
  for (int i = 1; i <= rings; ++i) {
    // Denser rings near the poles, where the profile turns fastest.
    const double t = static_cast<double>(i) / (rings + 1);
    const double s = 0.5 - 0.5 * std::cos(std::numbers::pi * t);
    for (int j = 0; j < around; ++j) {
      const double theta = 2 * std::numbers::pi * (j + 0.5 * (i % 2)) / around;
      const double r = radius_at(s, theta, o.symmetric);
      positions.push_back(pose(kLength * (s - 0.5), r * std::cos(theta), r * std::sin(theta), o));
    }
  }
  positions.push_back(pose(kLength / 2, 0, 0, o));  // pole at s = 1
  const int last = static_cast<int>(positions.size()) - 1;
  auto at = [&](int i, int j) { return 1 + (i - 1) * around + ((j % around) + around) % around; };
  for (int j = 0; j < around; ++j) faces.push_back({0, at(1, j + 1), at(1, j)});
  for (int i = 1; i < rings; ++i)
    for (int j = 0; j < around; ++j) {
      // Odd rings are offset by half a step; split each quad along its shorter diagonal.
      const int a = at(i, j), b = at(i, j + 1), c = at(i + 1, j), d = at(i + 1, j + 1);
      if (i % 2 == 1) {
        faces.push_back({a, b, d});
        faces.push_back({a, d, c});
      } else {
        faces.push_back({a, b, c});
        faces.push_back({b, d, c});
      }
    }
  for (int j = 0; j < around; ++j) faces.push_back({last, at(rings, j), at(rings, j + 1)});
  return Surface::build(std::move(positions), std::move(faces));
}

std::vector<int> mirror_partner(const CreatureOptions& o) {
  const int rings = std::max(3, o.segments);
  const int around = std::max(3, o.around);
  std::vector<int> partner(static_cast<size_t>(rings * around + 2));
  partner[0] = 0;
  partner.back() = static_cast<int>(partner.size()) - 1;
  for (int i = 1; i <= rings; ++i)
    for (int j = 0; j < around; ++j) {
      // theta = 2 pi (j + h) / around with h = 0 or 1/2; its mirror -theta is step -j - 2h.
      const int mirrored = (((-j - (i % 2)) % around) + around) % around;
      partner[static_cast<size_t>(1 + (i - 1) * around + j)] = 1 + (i - 1) * around + mirrored;
    }
  return partner;
}

std::vector<std::string> builtin_names() {
  return {"creature",           "creature-bent",      "creature-fine",
          "creature-fine-bent", "creature-symmetric", "creature-symmetric-bent"};
}

Surface builtin(const std::string& name) {
  CreatureOptions o;
  if (name.rfind("creature-symmetric", 0) == 0) {
    o.symmetric = true;
    if (name == "creature-symmetric-bent") o.bend = 0.6;
    if (name == "creature-symmetric" || name == "creature-symmetric-bent") return creature(o);
  }
  if (name.rfind("creature-fine", 0) == 0) {
    o.segments = 160;
    o.around = 64;
  }
  if (name == "creature-bent" || name == "creature-fine-bent") {
    o.bend = 0.6;
    o.twist = 0.0;
  }
  if (name == "creature" || name == "creature-bent" || name == "creature-fine" || name == "creature-fine-bent")
    return creature(o);
  std::string list;
  for (const auto& n : builtin_names()) list += (list.empty() ? "" : ", ") + n;
  throw std::invalid_argument("unknown builtin shape \"" + name + "\"; the builtins are: " + list);
}

}  // namespace isoring::procedural
