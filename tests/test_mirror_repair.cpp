// The mirror repair (algorithms/matching/mirror_repair.h): a part of a map sent to its mirror twin is
// found by its orientation votes and sent back; a map direct or mirrored as a whole is left alone.
#include "algorithms/matching/mirror_repair.h"
#include "algorithms/geometry/procedural.h"
#include "algorithms/matching/orientation.h"

#include <doctest/doctest.h>

#include <cmath>
#include <stdexcept>
#include <vector>

using namespace isoring;

namespace {

// A left-right symmetric creature, an even spread of its vertices, and its mirror symmetry.
struct Symmetric {
  procedural::CreatureOptions options{64, 28, 0.0, 0.0, true};
  Surface s = procedural::creature(options);
  std::vector<int> mirror = procedural::mirror_partner(options);
  std::vector<int> samples;
  Symmetric() {
    for (int v = 0; v < s.n_vertices(); v += 4) samples.push_back(v);
  }
  // The identity, but with the samples within `radius` of vertex `centre` sent to their mirror image:
  // a limb mapped onto its twin.
  std::vector<int> swapped_near(int centre, double radius) const {
    std::vector<int> t;
    for (int v : samples) t.push_back((s.positions[v] - s.positions[centre]).norm() < radius ? mirror[v] : v);
    return t;
  }
};

double share_right(const std::vector<VertexPair>& pairs) {
  int right = 0;
  for (const VertexPair& p : pairs) right += p.source == p.target;
  return pairs.empty() ? 0.0 : static_cast<double>(right) / static_cast<double>(pairs.size());
}

}  // namespace

TEST_CASE("mirror_repair::repair sends a part mapped onto its mirror twin back, and leaves whole maps alone") {
  const Symmetric c;
  // A part off the plane of symmetry (z = 0), so that its mirror image is elsewhere.
  int centre = 0;
  for (int v : c.samples)
    if (c.s.positions[v].z() > c.s.positions[centre].z()) centre = v;
  const std::vector<int> mixed = c.swapped_near(centre, 0.25 * std::sqrt(c.s.area));
  const auto votes = orientation::votes(c.s, c.s, c.samples, mixed);
  int swapped = 0;
  for (size_t i = 0; i < mixed.size(); ++i) swapped += mixed[i] != c.samples[i];
  MESSAGE(swapped << " of " << c.samples.size() << " samples swapped");
  REQUIRE(swapped > 0.05 * c.samples.size());
  REQUIRE(swapped < 0.4 * c.samples.size());

  const auto r = mirror_repair::repair(c.s, c.samples, mixed, votes, 1.0, c.mirror, c.mirror);
  REQUIRE(r.maps.size() == 2);
  MESSAGE("share on the wrong side " << r.share << "; right after the repair " << share_right(r.maps[0])
                                     << " through the target's symmetry, " << share_right(r.maps[1])
                                     << " through the source's");
  CHECK(r.share == doctest::Approx(static_cast<double>(swapped) / c.samples.size()).epsilon(0.3));
  // Through the target's symmetry, (s, mirror(t)); through the source's, (mirror(s), t): the shape is
  // its own target here, so a right pair is (v, v) either way.
  CHECK(share_right(r.maps[0]) >= 0.95);
  CHECK(share_right(r.maps[1]) >= 0.95);
  // Without the source's symmetry, the first map only.
  CHECK(mirror_repair::repair(c.s, c.samples, mixed, votes, 1.0, c.mirror, {}).maps.size() == 1);
  // Asked for the mirrored side, the same map's larger part is the wrong one: too much to repair.
  CHECK(mirror_repair::repair(c.s, c.samples, mixed, votes, -1.0, c.mirror, c.mirror).maps.empty());

  // The identity and the mirror symmetry as wholes: nothing, or everything, votes against.
  const auto direct_votes = orientation::votes(c.s, c.s, c.samples, c.samples);
  const auto direct = mirror_repair::repair(c.s, c.samples, c.samples, direct_votes, 1.0, c.mirror, c.mirror);
  CHECK(direct.maps.empty());
  CHECK(direct.share < 0.03);
  std::vector<int> mirrored;
  for (int v : c.samples) mirrored.push_back(c.mirror[v]);
  const auto mirrored_votes = orientation::votes(c.s, c.s, c.samples, mirrored);
  const auto whole = mirror_repair::repair(c.s, c.samples, mirrored, mirrored_votes, 1.0, c.mirror, c.mirror);
  CHECK(whole.maps.empty());
  CHECK(whole.share > 0.9);
}

TEST_CASE("mirror_repair::repair refuses mismatched sizes and vertices without a mirror image") {
  const Symmetric c;
  const std::vector<double> votes(c.samples.size(), 1.0);
  CHECK_THROWS_AS(mirror_repair::repair(c.s, c.samples, {0}, votes, 1.0, c.mirror, {}), std::invalid_argument);
  CHECK_THROWS_AS(mirror_repair::repair(c.s, c.samples, c.samples, votes, 1.0, {0, 1}, {}), std::invalid_argument);
  CHECK_THROWS_AS(mirror_repair::repair(c.s, c.samples, c.samples, votes, 1.0, c.mirror, {0, 1}),
                  std::invalid_argument);
  CHECK_THROWS_AS(mirror_repair::repair(c.s, {-1}, {0}, {1.0}, 1.0, c.mirror, {}), std::invalid_argument);
  mirror_repair::Options none;
  none.neighbours = 0;
  CHECK_THROWS_AS(mirror_repair::repair(c.s, c.samples, c.samples, votes, 1.0, c.mirror, {}, none),
                  std::invalid_argument);
}
