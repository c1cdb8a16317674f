// The perturb step: what it keeps (faces, vertex order), how far it moves the vertices and in which
// direction, its seed, and the node through the engine.
#include "algorithms/geometry/perturb.h"
#include "algorithms/geometry/primitives.h"
#include "nodes/types.h"
#include "node_runner.h"

#include <doctest/doctest.h>

#include <Eigen/Geometry>

#include <cmath>
#include <limits>
#include <stdexcept>

using namespace isoring;

namespace {

perturb::Options noise(double sigma, perturb::Direction direction = perturb::Direction::any, std::uint64_t seed = 1) {
  perturb::Options o;
  o.sigma = sigma;
  o.direction = direction;
  o.seed = seed;
  return o;
}

double rms_step(const Surface& before, const Surface& after) {
  double sum = 0;
  for (int v = 0; v < before.n_vertices(); ++v) sum += (after.positions[v] - before.positions[v]).squaredNorm();
  return std::sqrt(sum / before.n_vertices());
}

}  // namespace

TEST_CASE("perturb: the faces and the vertex order stay, sigma 0 keeps the positions, a seed is one mesh") {
  const Surface sphere = primitives::icosphere(1.0, 3);
  const perturb::Result still = perturb::perturb(sphere, noise(0.0));
  CHECK(still.surface.positions == sphere.positions);
  CHECK(still.rms_displacement == 0.0);
  CHECK(still.faces_turned == 0);

  const perturb::Result a = perturb::perturb(sphere, noise(0.2, perturb::Direction::any, 7));
  const perturb::Result again = perturb::perturb(sphere, noise(0.2, perturb::Direction::any, 7));
  const perturb::Result other = perturb::perturb(sphere, noise(0.2, perturb::Direction::any, 8));
  CHECK(a.surface.faces == sphere.faces);
  CHECK(a.surface.n_vertices() == sphere.n_vertices());
  CHECK(a.surface.positions == again.surface.positions);
  CHECK(a.surface.positions != other.surface.positions);
  // The measures are those of the moved positions, not copied from the input.
  CHECK(a.surface.area != sphere.area);
  CHECK(a.surface.area == doctest::Approx(Surface::build(a.surface.positions, a.surface.faces).area));
}

TEST_CASE("perturb: the steps' root mean square is sigma mean edge lengths, in every direction or along the normal") {
  const Surface sphere = primitives::icosphere(1.0, 4);  // 2,562 vertices: the sample rms is within 2% of sigma
  const double sigma = 0.25;
  SUBCASE("any direction") {
    const perturb::Result r = perturb::perturb(sphere, noise(sigma));
    const double rms = rms_step(sphere, r.surface) / sphere.mean_edge_length;
    CHECK(rms == doctest::Approx(sigma).epsilon(0.05));
    CHECK(r.rms_displacement == doctest::Approx(rms).epsilon(1e-12));
    // Isotropic: no preferred direction, so the steps' mean is near zero, and each axis takes a third.
    Vec3 mean = Vec3::Zero();
    Eigen::Vector3d per_axis = Eigen::Vector3d::Zero();
    for (int v = 0; v < sphere.n_vertices(); ++v) {
      const Vec3 step = r.surface.positions[v] - sphere.positions[v];
      mean += step;
      per_axis += step.cwiseAbs2();
    }
    mean /= sphere.n_vertices();
    CHECK(mean.norm() < 0.1 * sigma * sphere.mean_edge_length);
    for (int k = 0; k < 3; ++k) CHECK(per_axis[k] / per_axis.sum() == doctest::Approx(1.0 / 3).epsilon(0.1));
  }
  SUBCASE("along the normal: on a sphere the step is radial") {
    const perturb::Result r = perturb::perturb(sphere, noise(sigma, perturb::Direction::normal));
    CHECK(rms_step(sphere, r.surface) / sphere.mean_edge_length == doctest::Approx(sigma).epsilon(0.05));
    double worst = 0;
    for (int v = 0; v < sphere.n_vertices(); ++v) {
      const Vec3 step = r.surface.positions[v] - sphere.positions[v];
      if (step.norm() > 0) worst = std::max(worst, step.normalized().cross(sphere.positions[v].normalized()).norm());
    }
    CHECK(worst < 0.02);  // the sine of the angle to the radius: an icosphere's vertex normals are near radial
  }
}

TEST_CASE("perturb: folds are counted, and a bad sigma is refused") {
  const Surface sphere = primitives::icosphere(1.0, 3);
  CHECK(perturb::perturb(sphere, noise(0.01)).faces_turned == 0);
  const perturb::Result wild = perturb::perturb(sphere, noise(2.0));
  CHECK(wild.faces_turned > sphere.n_faces() / 10);
  CHECK(wild.faces_turned < sphere.n_faces());
  CHECK_THROWS_AS(perturb::perturb(sphere, noise(-0.1)), std::invalid_argument);
  CHECK_THROWS_AS(perturb::perturb(sphere, noise(std::numeric_limits<double>::quiet_NaN())), std::invalid_argument);
  CHECK_THROWS_AS(perturb::perturb(sphere, noise(std::numeric_limits<double>::infinity())), std::invalid_argument);
}

TEST_CASE("perturb node: through the engine, the mesh keeps its name and vertices, and sigma 0 passes the input on") {
  auto run = isoring::testing::run_snippet(R"(
  src:   {type: load, params: {path: "builtin:creature"}}
  noisy: {type: perturb, in: {mesh: src.mesh}, params: {sigma: 0.1, direction: normal, seed: 3}}
  same:  {type: perturb, in: {mesh: src.mesh}, params: {sigma: 0}}
  geo:   {type: geodesic, in: {mesh: noisy.mesh}, params: {method: fmm, radius: 0.05, centres: sample, spacing: 0.1}}
)");
  REQUIRE_MESSAGE(run.result.ok, run.result.error);
  auto src = run.output<Mesh>("src", "mesh");
  auto noisy = run.output<Mesh>("noisy", "mesh");
  CHECK(noisy->name == src->name);
  CHECK(noisy->surface.faces == src->surface.faces);
  CHECK(noisy->surface.positions != src->surface.positions);
  CHECK(noisy->original_index == src->original_index);
  CHECK(noisy->inconsistent_edges == src->inconsistent_edges);
  CHECK(run.metrics_of("noisy").at("rms_displacement").get<double>() == doctest::Approx(0.1).epsilon(0.1));
  CHECK(run.metrics_of("noisy").at("faces_turned").get<int>() == 0);
  CHECK(run.output<Mesh>("same", "mesh") == src);

  CHECK_THROWS_WITH(isoring::testing::run_snippet(R"(
  src: {type: load, params: {path: "builtin:creature"}}
  bad: {type: perturb, in: {mesh: src.mesh}, params: {sigma: -1}}
)"),
                    doctest::Contains("nodes.bad.params.sigma"));
}
