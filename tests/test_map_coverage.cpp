// map_coverage::area_share on a flat grid, where the share each map reaches is known.
#include "algorithms/geometry/primitives.h"
#include "algorithms/matching/map_coverage.h"

#include <doctest/doctest.h>

#include <numeric>
#include <stdexcept>

using namespace isoring;

TEST_CASE("map_coverage::area_share: the identity reaches all, a fold half, one vertex its third of its faces") {
  const int nx = 21, ny = 11;  // vertex (i, j) is j * nx + i, on [0, 2] x [0, 1]
  const Surface grid = primitives::grid(nx, ny, 2.0, 1.0);
  std::vector<int> identity(static_cast<size_t>(grid.n_vertices()));
  std::iota(identity.begin(), identity.end(), 0);
  CHECK(map_coverage::area_share(identity, grid) == doctest::Approx(1.0));

  // Folding x > 1 onto x < 1 leaves the right half bare but for the fold line's vertices.
  std::vector<int> fold = identity;
  for (int j = 0; j < ny; ++j)
    for (int i = nx / 2 + 1; i < nx; ++i) fold[static_cast<size_t>(j * nx + i)] = j * nx + (nx - 1 - i);
  const double half = map_coverage::area_share(fold, grid);
  // The faces of the column next to the fold line keep one or two reached vertices of three.
  const double column = 1.0 / (nx - 1);
  CHECK(half > 0.5 - 1e-12);
  CHECK(half < 0.5 + column);

  // Every vertex onto an inner vertex: a third of each of its faces (of area 0.1 x 0.1 / 2) out of 2.
  const int centre = 5 * nx + 10;
  const std::vector<int> one(identity.size(), centre);
  int incident = 0;
  for (const Face& f : grid.faces) incident += f[0] == centre || f[1] == centre || f[2] == centre;
  CHECK(incident >= 4);
  CHECK(map_coverage::area_share(one, grid) == doctest::Approx(incident * (0.005 / 3) / 2.0));

  CHECK_THROWS_AS(map_coverage::area_share({grid.n_vertices()}, grid), std::invalid_argument);
  CHECK_THROWS_AS(map_coverage::area_share({-1}, grid), std::invalid_argument);
}
