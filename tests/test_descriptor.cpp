// The vicinity area descriptor against analytic areas, and its invariances.
#include "algorithms/geodesic/distance_oracle.h"
#include "algorithms/geometry/primitives.h"
#include "algorithms/descriptor/vicinity_area.h"

#include <doctest/doctest.h>

#include <Eigen/Geometry>

#include <cmath>
#include <numbers>
#include <random>

using namespace isoring;

namespace {

Eigen::VectorXd centre_descriptor(const Surface& s, int centre, const descriptor::Options& o,
                                  geodesic::Method m = geodesic::Method::fmm) {
  auto oracle = geodesic::make_propagation_oracle(s, m);
  std::vector<geodesic::Reached> ball;
  oracle->ball(centre, o.radii.back(), ball);
  std::vector<double> scratch(s.n_vertices(), std::numeric_limits<double>::infinity());
  return descriptor::vicinity_area_at(s, ball, o, scratch);
}

}  // namespace

TEST_CASE("ring radii: ascending, ending at the base radius, scale-free") {
  auto lin = descriptor::ring_radii(2.0, 4, descriptor::Spacing::linear);
  CHECK(lin == std::vector<double>{0.5, 1.0, 1.5, 2.0});
  auto ex = descriptor::ring_radii(2.0, 4, descriptor::Spacing::exponential);
  REQUIRE(ex.size() == 4);
  CHECK(ex.front() == doctest::Approx(0.5));  // rho_B / R, like the linear spacing
  CHECK(ex.back() == 2.0);
  // A geometric sequence: constant ratio.
  CHECK(ex[1] / ex[0] == doctest::Approx(ex[3] / ex[2]));
  // Scaling the base radius scales every ring (eq. 4.2 taken literally would not).
  auto ex10 = descriptor::ring_radii(20.0, 4, descriptor::Spacing::exponential);
  for (int i = 0; i < 4; ++i) CHECK(ex10[i] == doctest::Approx(10 * ex[i]));
  CHECK(descriptor::ring_radii(3.0, 1, descriptor::Spacing::exponential) == std::vector<double>{3.0});
}

TEST_CASE("inside_fraction: linear interpolation of distances over a triangle") {
  CHECK(descriptor::inside_fraction(0, 0, 0, 1) == 1.0);
  CHECK(descriptor::inside_fraction(2, 2, 3, 1) == 0.0);
  // One corner inside at half way along both edges: a quarter of the triangle.
  CHECK(descriptor::inside_fraction(0, 2, 2, 1) == doctest::Approx(0.25));
  // Two corners inside, the far corner cut at half way: three quarters.
  CHECK(descriptor::inside_fraction(0, 0, 2, 1) == doctest::Approx(0.75));
  // Order of the corners does not matter.
  CHECK(descriptor::inside_fraction(2, 0, 2, 1) == doctest::Approx(0.25));
}

// The exact method checks the descriptor's arithmetic; fast marching adds its own distance error
// (first order, largest next to a point source), so its tolerance is wider.
std::vector<std::pair<geodesic::Method, double>> methods_and_tolerances() {
  std::vector<std::pair<geodesic::Method, double>> m{{geodesic::Method::fmm, 0.06}};
  if (geodesic::exact_available()) m.push_back({geodesic::Method::exact, 0.01});
  return m;
}

TEST_CASE("flat disc: the interior descriptor is 1, closer with partial triangles") {
  // A flat piece has exactly the area of a flat disc, pi rho^2, so every ring scores 1.
  const Surface disc = primitives::disc(1.0, 40);
  for (auto [method, tolerance] : methods_and_tolerances()) {
    descriptor::Options o;
    o.radii = descriptor::ring_radii(0.49, 3, descriptor::Spacing::linear);  // isolines between vertex rings
    o.area = descriptor::Area::whole;
    Eigen::VectorXd whole = centre_descriptor(disc, 0, o, method);
    o.area = descriptor::Area::partial;
    Eigen::VectorXd partial = centre_descriptor(disc, 0, o, method);
    for (int r = 0; r < 3; ++r) {
      CHECK_MESSAGE(whole[r] <= 1.0 + 1e-9, "whole triangles can only lose area at the isoline");
      CHECK(whole[r] > 0.75);
      CHECK(std::abs(partial[r] - 1.0) < tolerance);
      CHECK_MESSAGE(std::abs(partial[r] - 1.0) < std::abs(whole[r] - 1.0), "partial triangles fit the isoline");
    }
  }
}

TEST_CASE("sphere: the cap area 2 pi r^2 (1 - cos(rho / r)) is matched") {
  const double r = 1.0;
  const Surface sphere = primitives::icosphere(r, 5);
  for (const auto& method_and_tolerance : methods_and_tolerances()) {
    const auto [method_, tolerance] = method_and_tolerance;
    const auto method = method_;  // a plain variable: CHECK_MESSAGE takes it in a lambda (clang 14)
    descriptor::Options o;
    o.radii = {0.4, 0.8, 1.2};
    o.area = descriptor::Area::partial;
    Eigen::VectorXd d = centre_descriptor(sphere, 0, o, method);
    for (int k = 0; k < 3; ++k) {
      const double rho = o.radii[k];
      const double expected = 2 * std::numbers::pi * r * r * (1 - std::cos(rho / r)) / (std::numbers::pi * rho * rho);
      CHECK_MESSAGE(std::abs(d[k] - expected) < tolerance * expected, "ring " << k << " method " << int(method));
      CHECK(d[k] < 1.0);  // positive curvature: less area than a flat disc
    }
  }
}

TEST_CASE("descriptor is invariant under rigid motion, uniform scaling (relative radius) and reordering") {
  const Surface base = primitives::irregular_disc(1.0, 16, 7);
  const double rel = 0.3;
  descriptor::Options o;
  o.radii = descriptor::ring_radii(rel * std::sqrt(base.area), 4, descriptor::Spacing::exponential);
  o.area = descriptor::Area::partial;
  auto balls = geodesic::compute_balls(*geodesic::make_propagation_oracle(base, geodesic::Method::fmm),
                                       base.n_vertices(), o.radii.back());
  Eigen::MatrixXd d0 = descriptor::vicinity_areas(base, balls, o);

  SUBCASE("rotation and translation") {
    Eigen::Matrix3d rot = Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix();
    std::vector<Vec3> moved = base.positions;
    for (Vec3& p : moved) p = rot * p + Vec3(5, -2, 1);
    Surface s = Surface::build(moved, base.faces);
    auto b = geodesic::compute_balls(*geodesic::make_propagation_oracle(s, geodesic::Method::fmm), s.n_vertices(),
                                     o.radii.back());
    CHECK((descriptor::vicinity_areas(s, b, o) - d0).cwiseAbs().maxCoeff() < 1e-6);
  }
  SUBCASE("uniform scaling with a relative radius") {
    std::vector<Vec3> scaled = base.positions;
    for (Vec3& p : scaled) p *= 3.5;
    Surface s = Surface::build(scaled, base.faces);
    descriptor::Options os = o;
    os.radii = descriptor::ring_radii(rel * std::sqrt(s.area), 4, descriptor::Spacing::exponential);
    auto b = geodesic::compute_balls(*geodesic::make_propagation_oracle(s, geodesic::Method::fmm), s.n_vertices(),
                                     os.radii.back());
    CHECK((descriptor::vicinity_areas(s, b, os) - d0).cwiseAbs().maxCoeff() < 1e-6);
  }
  SUBCASE("vertex reordering permutes the rows") {
    const int n = base.n_vertices();
    std::vector<int> perm(n);
    for (int i = 0; i < n; ++i) perm[i] = i;
    std::shuffle(perm.begin(), perm.end(), std::mt19937(3));  // perm[old] = new
    std::vector<Vec3> pos(n);
    for (int i = 0; i < n; ++i) pos[perm[i]] = base.positions[i];
    std::vector<Face> faces = base.faces;
    for (Face& f : faces)
      for (int& v : f) v = perm[v];
    Surface s = Surface::build(pos, faces);
    auto b = geodesic::compute_balls(*geodesic::make_propagation_oracle(s, geodesic::Method::fmm), n, o.radii.back());
    Eigen::MatrixXd d1 = descriptor::vicinity_areas(s, b, o);
    double worst = 0;
    for (int i = 0; i < n; ++i) worst = std::max(worst, (d1.row(perm[i]) - d0.row(i)).cwiseAbs().maxCoeff());
    CHECK(worst < 1e-6);
  }
}
