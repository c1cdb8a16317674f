// ZoomOut's start planning (algorithms/matching/zoomout_starts.h): which maps the runs start from.
#include "algorithms/matching/zoomout_starts.h"
#include "algorithms/geometry/procedural.h"

#include <doctest/doctest.h>

#include <Eigen/Core>

using namespace isoring;

TEST_CASE("zoomout::first_basis_size counts up from k_start by 2, as refine's runs do") {
  zoomout::Options o;
  o.k_start = 5;
  CHECK(zoomout::first_basis_size(o, 0) == 5);
  CHECK(zoomout::first_basis_size(o, 2) == 9);
}

TEST_CASE("zoomout_starts::plan: orientation any, or faces that disagree, starts from the maps as given") {
  // A mesh matched to itself by the identity: every match agrees with the majority.
  const Surface s = procedural::creature({32, 14, 0.0, 0.0});
  std::vector<VertexPair> identity;
  for (int v = 0; v < s.n_vertices(); v += 7) identity.push_back({v, v});
  const Eigen::MatrixXd vectors = Eigen::MatrixXd::Zero(s.n_vertices(), 4);
  const Eigen::VectorXd eigenvalues = Eigen::VectorXd::LinSpaced(4, 0, 3);
  zoomout::Options runs;
  zoomout_starts::Options o;
  o.regions = 0;
  o.orientation = zoomout_starts::Orientation::any;
  auto r = zoomout_starts::plan({identity, identity}, s, s, vectors, eigenvalues, runs, o);
  CHECK_FALSE(r.voted);
  REQUIRE(r.starts.size() == 2);
  CHECK(r.starts[1].origin == 1);
  CHECK(r.starts[1].part == zoomout_starts::Part::whole);

  o.orientation = zoomout_starts::Orientation::both;
  o.faces_consistent = false;
  CHECK_FALSE(zoomout_starts::plan({identity}, s, s, vectors, eigenvalues, runs, o).voted);

  // Voted: the identity agrees everywhere, so its agreeing part is the map itself and not repeated.
  o.faces_consistent = true;
  r = zoomout_starts::plan({identity}, s, s, vectors, eigenvalues, runs, o);
  CHECK(r.voted);
  REQUIRE(r.agreement.size() == 1);
  CHECK(r.agreement[0].agreeing == identity.size());
  REQUIRE(r.starts.size() == 1);
  CHECK(r.starts[0].part == zoomout_starts::Part::whole);

  // Each start's runs: its own count, or the options' for all.
  r.starts.push_back({identity, 0, zoomout_starts::Part::region, 1});
  const auto counts = zoomout_starts::runs_of(r.starts, runs).counts;
  CHECK(counts == std::vector<int>{runs.starts, 1});
}

TEST_CASE("zoomout_starts::add_mirror_twins: a twin of each map as given, its sources mirrored") {
  std::vector<zoomout_starts::Start> starts = {{{{0, 5}, {1, 6}}, 0, zoomout_starts::Part::whole},
                                               {{{0, 5}}, 0, zoomout_starts::Part::agreeing}};
  zoomout_starts::add_mirror_twins(starts, {1, 0});
  REQUIRE(starts.size() == 3);
  CHECK(starts[2].part == zoomout_starts::Part::flipped);
  CHECK(starts[2].pairs[0].source == 1);
  CHECK(starts[2].pairs[0].target == 5);
  CHECK(zoomout_starts::whole_sources(starts) == std::vector<int>{0, 1});
}
