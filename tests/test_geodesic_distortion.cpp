// The samples' graph (algorithms/geometry/sample_graph.h) and the geodesic distortion read from it
// (algorithms/matching/geodesic_distortion.h): graph distances are symmetric, never below the
// straight line, near the geodesic on a plane and a sphere, and infinite between components; the
// distortion is none for the identity, little for a mirror, a bend or another ordering of the
// vertices, more for a part sent to the wrong place, and most for a shuffle.
#include "algorithms/geometry/primitives.h"
#include "algorithms/geometry/procedural.h"
#include "algorithms/geometry/sample_graph.h"
#include "algorithms/geometry/sampling.h"
#include "algorithms/matching/geodesic_distortion.h"
#include "tests/creature_maps.h"

#include <oneapi/tbb/parallel_for.h>
#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <random>
#include <stdexcept>
#include <vector>

using namespace isoring;

TEST_CASE("sample graph: symmetric, at least the straight line and near the geodesic on a plane") {
  const Surface plane = primitives::grid(61, 61, 2.0, 2.0);
  const std::vector<int> samples = sampling::poisson_sample(plane, 0.12);
  const SampleGraph graph(plane, samples);
  REQUIRE(graph.size() == static_cast<int>(samples.size()));
  for (size_t i = 0; i < samples.size(); ++i)
    CHECK(graph.nearest()[static_cast<size_t>(samples[i])] == static_cast<int>(i));
  for (int v : graph.nearest()) CHECK(v >= 0);
  double worst = 0, ratio_sum = 0;
  int far = 0;
  for (int a = 0; a < graph.size(); a += 7) {
    const std::vector<double> from_a = graph.distances_from(a);
    for (int b = 0; b < graph.size(); ++b) {
      const double straight = (plane.positions[samples[a]] - plane.positions[samples[b]]).norm();
      CHECK(from_a[b] >= straight - 1e-12);
      CHECK(graph.distances_from(b)[a] == doctest::Approx(from_a[b]));
      if (straight > 0.5) {
        worst = std::max(worst, from_a[b] / straight);
        ratio_sum += from_a[b] / straight;
        ++far;
      }
    }
  }
  MESSAGE("plane: graph distance over the straight line, beyond 0.5: mean " << ratio_sum / far << ", most " << worst);
  CHECK(ratio_sum / far < 1.2);
  CHECK(worst < 1.35);
}

TEST_CASE("sample graph: near the great circle on a sphere, infinite between components") {
  const Surface sphere = primitives::icosphere(1.0, 4);
  const std::vector<int> samples = sampling::poisson_sample(sphere, 0.15);
  const SampleGraph graph(sphere, samples);
  const std::vector<double> from0 = graph.distances_from(0);
  double worst = 0, ratio_sum = 0;
  int far = 0;
  for (size_t b = 0; b < samples.size(); ++b) {
    const double arc = std::acos(std::clamp(sphere.positions[samples[0]].dot(sphere.positions[samples[b]]), -1.0, 1.0));
    CHECK(from0[b] >= arc * 0.99);  // the edges are chords, a hair shorter than their arcs
    if (arc > 0.5) {
      worst = std::max(worst, from0[b] / arc);
      ratio_sum += from0[b] / arc;
      ++far;
    }
  }
  MESSAGE("sphere: graph distance over the arc, beyond 0.5: mean " << ratio_sum / far << ", most " << worst);
  CHECK(ratio_sum / far < 1.2);
  CHECK(worst < 1.35);

  // Two spheres apart: no distance between them.
  const Surface two = primitives::two_copies(primitives::icosphere(1.0, 2), 3.0);
  const int n = two.n_vertices() / 2;
  const SampleGraph apart(two, {0, 5, n, n + 5});
  const std::vector<double> d = apart.distances_from(0);
  CHECK(std::isfinite(d[1]));
  CHECK(std::isinf(d[2]));
  CHECK(std::isinf(d[3]));
  CHECK_THROWS_AS(SampleGraph(two, {}), std::invalid_argument);
  CHECK_THROWS_AS(SampleGraph(two, {0, 0}), std::invalid_argument);
  CHECK_THROWS_AS(SampleGraph(two, {2 * n}), std::invalid_argument);
  CHECK_THROWS_AS(apart.distances_from(4), std::invalid_argument);
}

TEST_CASE("geodesic_distortion: none for the identity, little for a mirror or a bend, more for a misplaced part") {
  procedural::CreatureOptions options{64, 28, 0.0, 0.0, true};
  const Surface rest = procedural::creature(options);
  options.bend = 1.2;
  const Surface bent = procedural::creature(options);
  const std::vector<int> mirror = procedural::mirror_partner(options);
  const double spacing = 0.04 * std::sqrt(rest.area);
  const std::vector<int> samples = sampling::poisson_sample(rest, spacing);
  std::vector<int> candidates = sampling::poisson_sample(rest, 0.75 * spacing);
  // The maps land on the candidates (the images of the samples among them).
  for (int v : samples) candidates.push_back(v);
  for (int v : samples) candidates.push_back(mirror[static_cast<size_t>(v)]);
  std::sort(candidates.begin(), candidates.end());
  candidates.erase(std::unique(candidates.begin(), candidates.end()), candidates.end());

  const geodesic_distortion::Distortion onto_self(rest, samples, rest, candidates, 40);
  const geodesic_distortion::Distortion onto_bent(rest, samples, bent, candidates, 40);
  // Over the samples themselves, the identity reads no distortion; over other candidates, the two
  // graphs' detours differ, which sets a floor that every map of those candidates shares.
  CHECK(geodesic_distortion::Distortion(rest, samples, rest, samples, 40)(samples) == 0.0);
  const double floor = onto_self(samples);
  const auto [mirrored, part_swapped, shuffled] = testing::creature_maps(options, samples);
  const double mirror_d = onto_self(mirrored), bent_d = onto_bent(samples), part_d = onto_self(part_swapped),
               shuffled_d = onto_self(shuffled);
  MESSAGE("geodesic distortion: identity " << floor << ", mirror " << mirror_d << ", bent copy " << bent_d
                                           << ", an end sent to the other end " << part_d << ", shuffled "
                                           << shuffled_d);
  CHECK(floor < 0.2);
  CHECK(std::abs(mirror_d - floor) < 0.02);
  CHECK(bent_d < floor + 0.03);
  CHECK(part_d > floor + 0.05);
  CHECK(part_d > 1.3 * std::max(bent_d, mirror_d));
  CHECK(shuffled_d > 1.5 * part_d);

  // Read from several threads at once (the target's fields are made on demand), the same figures.
  std::vector<double> parallel(64);
  const std::vector<std::vector<int>> maps{samples, mirrored, part_swapped, shuffled};
  tbb::parallel_for(size_t{0}, parallel.size(), [&](size_t i) { parallel[i] = onto_self(maps[i % 4]); });
  for (size_t i = 0; i < parallel.size(); ++i) CHECK(parallel[i] == onto_self(maps[i % 4]));

  std::vector<int> wrong_size(samples.begin(), samples.end() - 1), out_of_range = samples;
  out_of_range[0] = rest.n_vertices();
  CHECK_THROWS_AS(onto_self(wrong_size), std::invalid_argument);
  CHECK_THROWS_AS(onto_self(out_of_range), std::invalid_argument);
  CHECK_THROWS_AS(geodesic_distortion::Distortion(rest, {samples[0]}, rest, candidates, 40), std::invalid_argument);
  CHECK_THROWS_AS(geodesic_distortion::Distortion(rest, samples, rest, candidates, 0), std::invalid_argument);
}

TEST_CASE("geodesic_distortion: the same map of a reordered target reads the same") {
  procedural::CreatureOptions options{48, 24, 0.8, 0.0, false};
  const Surface rest = procedural::creature({48, 24, 0.0, 0.0, false});
  const Surface bent = procedural::creature(options);
  // The bent copy with its vertices in reverse order.
  const int n = bent.n_vertices();
  std::vector<Vec3> positions(static_cast<size_t>(n));
  for (int v = 0; v < n; ++v) positions[static_cast<size_t>(n - 1 - v)] = bent.positions[static_cast<size_t>(v)];
  std::vector<Face> faces;
  for (const Face& f : bent.faces) faces.push_back({n - 1 - f[0], n - 1 - f[1], n - 1 - f[2]});
  const Surface reversed = Surface::build(positions, faces);
  const double spacing = 0.05 * std::sqrt(rest.area);
  const std::vector<int> samples = sampling::poisson_sample(rest, spacing);
  std::vector<int> candidates = samples, reversed_candidates;
  for (int v : candidates) reversed_candidates.push_back(n - 1 - v);
  std::vector<int> reversed_images;
  for (int v : samples) reversed_images.push_back(n - 1 - v);
  const double d = geodesic_distortion::Distortion(rest, samples, bent, candidates, 30)(samples);
  const double r = geodesic_distortion::Distortion(rest, samples, reversed, reversed_candidates, 30)(reversed_images);
  CHECK(r == doctest::Approx(d).epsilon(1e-9));
}
