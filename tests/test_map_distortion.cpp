// The diffusion distortion of a map of samples (algorithms/matching/map_distortion.h): none for the
// identity, none for a left-right symmetry (it cannot tell a map from its mirror), little for a bent
// copy, more for a part sent to the wrong place, and most for a shuffle.
#include "algorithms/matching/map_distortion.h"
#include "algorithms/geometry/procedural.h"
#include "tests/creature_maps.h"
#include "tests/spectra_skip.h"

#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <stdexcept>
#include <vector>

using namespace isoring;

TEST_CASE("map_distortion: none for the identity and the mirror, little for a bend, more for a misplaced part") {
  if (testing::skipped_without_spectra()) return;
  procedural::CreatureOptions options{64, 28, 0.0, 0.0, true};
  const Surface rest = procedural::creature(options);
  options.bend = 1.2;
  const Surface bent = procedural::creature(options);
  const int k = 30;
  const auto basis = laplace::smallest_eigenpairs(rest, k);
  const auto bent_basis = laplace::smallest_eigenpairs(bent, k);
  std::vector<int> samples;
  for (int v = 0; v < rest.n_vertices(); v += 5) samples.push_back(v);

  const map_distortion::Distortion onto_self(basis.vectors, basis.eigenvalues, basis.vectors, basis.eigenvalues,
                                             samples, k, 4000);
  const map_distortion::Distortion onto_bent(basis.vectors, basis.eigenvalues, bent_basis.vectors,
                                             bent_basis.eigenvalues, samples, k, 4000);
  CHECK(onto_self(samples) == 0.0);
  const auto [mirrored, part_swapped, shuffled] = testing::creature_maps(options, samples);
  const double mirror_d = onto_self(mirrored), bent_d = onto_bent(samples), part_d = onto_self(part_swapped),
               shuffled_d = onto_self(shuffled);
  MESSAGE("distortion: mirror " << mirror_d << ", bent copy " << bent_d << ", an end sent to the other end " << part_d
                                << ", shuffled " << shuffled_d);
  CHECK(mirror_d < 1e-3);
  CHECK(bent_d < 0.05);
  CHECK(part_d > 3 * bent_d);
  CHECK(part_d > 0.05);
  CHECK(shuffled_d > 1.5 * part_d);
  // Other draws of pairs read about the same.
  const map_distortion::Distortion other_draw(basis.vectors, basis.eigenvalues, basis.vectors, basis.eigenvalues,
                                              samples, k, 4000, 7);
  CHECK(other_draw(part_swapped) == doctest::Approx(part_d).epsilon(0.15));
}

TEST_CASE("map_distortion: bad sizes and vertex ids are refused") {
  if (testing::skipped_without_spectra()) return;
  const Surface s = procedural::creature({32, 16, 0.0, 0.0, false});
  const auto basis = laplace::smallest_eigenpairs(s, 8);
  const std::vector<int> samples{0, 10, 20, 30};
  auto make = [&](const std::vector<int>& on, int k) {
    return map_distortion::Distortion(basis.vectors, basis.eigenvalues, basis.vectors, basis.eigenvalues, on, k, 50);
  };
  CHECK_THROWS_AS(make({0}, 8), std::invalid_argument);
  CHECK_THROWS_AS(make(samples, 1), std::invalid_argument);
  CHECK_THROWS_AS(make(samples, 9), std::invalid_argument);
  CHECK_THROWS_AS(make({0, s.n_vertices()}, 8), std::invalid_argument);
  const auto d = make(samples, 8);
  CHECK_THROWS_AS(d({0, 10, 20}), std::invalid_argument);
  CHECK_THROWS_AS(d({0, 10, 20, -1}), std::invalid_argument);
  CHECK_THROWS_AS(d({0, 10, 20, s.n_vertices()}), std::invalid_argument);
}
