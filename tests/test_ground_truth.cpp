// Ground-truth specs parsed directly: identity, sym: (1-based lines), vts: pairs (rows matched, the
// vertices a .vts file leaves out filled from the nearest listed one), and every malformed form refused
// with the file, the line and the problem. Also consensus on a planted case.
#include "algorithms/evaluation/ground_truth.h"
#include "algorithms/geometry/primitives.h"
#include "algorithms/matching/consensus.h"
#include "tests/node_runner.h"

#include <doctest/doctest.h>

#include <algorithm>
#include <fstream>

using namespace isoring;
namespace fs = std::filesystem;

namespace {

std::string write(const fs::path& dir, const std::string& name, const std::string& text) {
  const fs::path p = dir / name;
  std::ofstream(p) << text;
  return p.string();
}

}  // namespace

TEST_CASE("ground truth: identity, sym:, vts: and none") {
  const fs::path dir = testing::fresh_dir("ground-truth");
  // A 3 x 2 grid: vertex (i, j) at j * 3 + i, unit spacing.
  const Surface grid = primitives::grid(3, 2, 2.0, 1.0);
  REQUIRE(grid.n_vertices() == 6);

  CHECK(ground_truth::parse("", grid, 6).empty());
  const auto identity = ground_truth::parse("identity", grid, 6);
  CHECK(identity.target_of == std::vector<int>{0, 1, 2, 3, 4, 5});
  CHECK(identity.is_listed(3));

  // sym: line i (1-based) is the partner of vertex i - 1: a left-right flip of the grid.
  const auto sym = ground_truth::parse("sym:" + write(dir, "grid.sym", "3\n2\n1\n6\n5\n4\n"), grid, 6);
  CHECK(sym.target_of == std::vector<int>{2, 1, 0, 5, 4, 3});

  // vts: row k of A matches row k of B (1-based). Vertices 1 and 4 are not listed: each takes the
  // partner of the nearest listed vertex (0 and 3 lie at the same distance as 2 and 5; either is right).
  const auto vts = ground_truth::parse(
      "vts:" + write(dir, "a.vts", "1\n3\n4\n6\n") + "," + write(dir, "b.vts", "10\n30\n40\n60\n"), grid, 100);
  CHECK(vts.target_of[0] == 9);
  CHECK(vts.target_of[2] == 29);
  CHECK(vts.target_of[3] == 39);
  CHECK(vts.target_of[5] == 59);
  CHECK((vts.target_of[1] == 9 || vts.target_of[1] == 29));
  CHECK((vts.target_of[4] == 39 || vts.target_of[4] == 59));
  // The dense protocol scores only the listed vertices.
  CHECK(vts.is_listed(0));
  CHECK_FALSE(vts.is_listed(1));
  CHECK_FALSE(vts.is_listed(4));
}

TEST_CASE("ground truth: malformed specs and files are refused naming the file, the line and the problem") {
  const fs::path dir = testing::fresh_dir("ground-truth-bad");
  const Surface grid = primitives::grid(3, 2, 2.0, 1.0);
  using doctest::Contains;
  CHECK_THROWS_WITH(ground_truth::parse("identity", grid, 7), Contains("same vertex count, got 6 and 7"));
  CHECK_THROWS_WITH(ground_truth::parse("garbage", grid, 6), Contains("unknown ground truth \"garbage\""));
  CHECK_THROWS_WITH(ground_truth::parse("vts:only-one.vts", grid, 6), Contains("vts:A.vts,B.vts"));
  const std::string word = write(dir, "word.sym", "1\n2\nthree\n4\n5\n6\n");
  CHECK_THROWS_WITH(ground_truth::parse("sym:" + word, grid, 6),
                    Contains((word + ":3: expected one vertex index").c_str()));
  const std::string zero = write(dir, "zero.sym", "1\n0\n3\n4\n5\n6\n");
  CHECK_THROWS_WITH(ground_truth::parse("sym:" + zero, grid, 6),
                    Contains((zero + ":2: vertex index 0 is out of range 1..6").c_str()));
  const std::string high = write(dir, "high.sym", "1\n2\n3\n4\n5\n7\n");
  CHECK_THROWS_WITH(ground_truth::parse("sym:" + high, grid, 6), Contains(":6: vertex index 7 is out of range"));
  const std::string short_sym = write(dir, "short.sym", "1\n2\n3\n");
  CHECK_THROWS_WITH(ground_truth::parse("sym:" + short_sym, grid, 6),
                    Contains("has 3 lines, but the source mesh has 6"));
  const std::string empty = write(dir, "empty.sym", "");
  CHECK_THROWS_WITH(ground_truth::parse("sym:" + empty, grid, 6), Contains("is empty"));
  CHECK_THROWS_WITH(ground_truth::parse("sym:" + (dir / "missing.sym").string(), grid, 6), Contains("missing.sym"));
  CHECK_THROWS_WITH(ground_truth::parse("sym:" + dir.string(), grid, 6), Contains("not a regular file"));
  const std::string a = write(dir, "a.vts", "1\n2\n"), b = write(dir, "b.vts", "1\n2\n3\n");
  CHECK_THROWS_WITH(ground_truth::parse("vts:" + a + "," + b, grid, 6), Contains("has 2 rows but"));
}

TEST_CASE("consensus: the geodesically consistent candidates win over stronger but inconsistent ones") {
  // Four features on a line (0, 1, 2, 3) on both sides, the same distances. Candidates: the right four
  // (i, i), and two wrong ones (0, 3) and (3, 0) with the strongest scores; one wrong candidate may seed
  // a group, but it agrees with nothing, so the right group is the largest.
  Eigen::MatrixXd d(4, 4);
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 4; ++j) d(i, j) = std::abs(i - j);
  std::vector<affinity::Candidate> candidates = {{0, 0, 1}, {0, 3, 1}, {1, 1, 1}, {2, 2, 1}, {3, 0, 1}, {3, 3, 1}};
  Eigen::VectorXd scores(6);
  scores << 0.3, 0.6, 0.3, 0.3, 0.55, 0.3;
  consensus::Options o;
  o.tolerance = 0.1;
  o.seeds = 6;
  const auto r = consensus::grow(candidates, scores, d, d, o);
  std::vector<int> chosen = r.chosen;
  std::sort(chosen.begin(), chosen.end());
  CHECK(chosen == std::vector<int>{0, 2, 3, 5});
  REQUIRE_FALSE(r.groups.empty());
  CHECK(r.groups.front() == r.chosen);
  // One-to-one.
  std::vector<int> sources, targets;
  for (int c : r.chosen) {
    sources.push_back(candidates[c].source);
    targets.push_back(candidates[c].target);
  }
  std::sort(sources.begin(), sources.end());
  std::sort(targets.begin(), targets.end());
  CHECK(std::adjacent_find(sources.begin(), sources.end()) == sources.end());
  CHECK(std::adjacent_find(targets.begin(), targets.end()) == targets.end());
}
