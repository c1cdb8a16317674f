// map_margin::margin on a flat grid: runs that agree with the winner do not compete, the best of the
// others sets the gap, and only admissible runs compete when any is.
#include "algorithms/geometry/primitives.h"
#include "algorithms/matching/map_margin.h"

#include <doctest/doctest.h>

#include <stdexcept>

using namespace isoring;

TEST_CASE("map_margin::margin: the gap to the best run that ended elsewhere") {
  const int nx = 11, ny = 11;  // vertex (i, j) is j * nx + i, on [0, 1] x [0, 1], spacing 0.1
  const Surface grid = primitives::grid(nx, ny, 1.0, 1.0);
  auto at = [&](int i, int j) { return j * nx + i; };
  const std::vector<int> winner{at(1, 1), at(2, 2), at(3, 3)};
  const std::vector<int> beside{at(2, 1), at(2, 2), at(3, 3)};  // 0.1 / 3 from the winner on average
  const std::vector<int> far{at(9, 9), at(8, 8), at(7, 7)};     // well beyond 0.2 from it
  std::vector<std::vector<int>> maps{winner, beside, far, far};
  std::vector<double> scores{1.0, 1.01, 1.3, 1.2};
  std::vector<char> admissible{1, 1, 1, 0};
  const map_margin::Runs runs{&scores, &admissible, &maps};

  // The run beside the winner is in its basin; of the far ones, the inadmissible one does not compete.
  auto m = map_margin::margin(runs, 1.0, winner, grid, 0.2);
  REQUIRE(m);
  CHECK(m->competitors == 1);
  CHECK(m->gap == doctest::Approx(0.3));

  // With none admissible, every run competes.
  std::fill(admissible.begin(), admissible.end(), 0);
  m = map_margin::margin(runs, 1.0, winner, grid, 0.2);
  REQUIRE(m);
  CHECK(m->competitors == 2);
  CHECK(m->gap == doctest::Approx(0.2));

  // Wide enough, everything is one basin: no margin to report.
  CHECK_FALSE(map_margin::margin(runs, 1.0, winner, grid, 2.0));

  // A threshold below the beside run's distance makes it a competitor.
  m = map_margin::margin(runs, 1.0, winner, grid, 0.01);
  REQUIRE(m);
  CHECK(m->competitors == 3);
  CHECK(m->gap == doctest::Approx(0.01));

  std::vector<char> short_list{1};
  CHECK_THROWS_AS(map_margin::margin({&scores, &short_list, &maps}, 1.0, winner, grid, 0.2), std::invalid_argument);
  std::vector<std::vector<int>> out_of_range{winner, beside, far, {grid.n_vertices(), 0, 0}};
  CHECK_THROWS_AS(map_margin::margin({&scores, &admissible, &out_of_range}, 1.0, winner, grid, 0.2),
                  std::invalid_argument);
  std::vector<std::vector<int>> fewer{winner, beside, far, {0}};
  CHECK_THROWS_AS(map_margin::margin({&scores, &admissible, &fewer}, 1.0, winner, grid, 0.2), std::invalid_argument);
}
