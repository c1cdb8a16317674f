// The paper graph end to end on real data: tosca5k pairs from ../shared/data (skipped when it is not
// beside the repository), against the target of docs/results.md (best_error <= 0.10, >= 25 matches).
// Pairs with a known difficulty are chosen, so that each guards the mechanism that mends it.
#include "engine/executor.h"
#include "engine/graph_loader.h"
#include "node_runner.h"

#include <doctest/doctest.h>
#include <nlohmann/json.hpp>

#include <string>
#include <vector>

using namespace isoring;

namespace {

struct PairRun {
  bool ran = false;
  double best_error = 0;
  int n_matches = 0;
  nlohmann::json metrics;
};

// graphs/paper.yaml on tosca5k A -> B with the vts ground truth, no pictures.
PairRun run_pair(const std::string& a, const std::string& b, const std::vector<std::string>& extra = {}) {
  const auto data = testing::shared_data();
  if (data.empty())
    return {};
  const auto dir = data / "tosca5k";
  const auto corres = dir / "corres";
  std::vector<std::string> overrides = {
      "source=" + (dir / (a + ".off")).string(), "target=" + (dir / (b + ".off")).string(),
      "truth=vts:" + (corres / (a + ".vts")).string() + "," + (corres / (b + ".vts")).string(),
      "truth_sym=vts:" + (corres / (a + ".vts")).string() + "," + (corres / (b + ".sym.vts")).string(),
      "pictures=false"};
  overrides.insert(overrides.end(), extra.begin(), extra.end());
  auto graph = engine::load_graph_file((testing::source_dir() / "graphs" / "paper.yaml").string(), overrides);
  const auto result = engine::execute(graph);
  REQUIRE_MESSAGE(result.ok, result.error);
  PairRun r{true, result.metrics["best_error"].get<double>(), result.metrics["n_matches"].get<int>(), result.metrics};
  MESSAGE(a << " -> " << b << ": best_error " << r.best_error << ", " << r.n_matches << " matches");
  return r;
}

} // namespace

TEST_CASE("tosca5k: the paper graph meets the target on a pair of each class") {
  if (testing::shared_data().empty()) {
    MESSAGE("skipped: ../shared/data is not beside the repository");
    return;
  }
  // cat1 -> cat10 is the weakest of the held-out sample (docs/results.md); michael11 -> michael17 needs
  // the orientation starts of the zoomout node.
  // A plain pair, not a structured binding: clang 14 (the sanitizer build) cannot capture bindings in
  // the lambdas the CHECK macros expand to.
  for (const auto& pair : std::vector<std::pair<std::string, std::string>>{
           {"cat1", "cat10"}, {"centaur0", "centaur2"}, {"david0", "david1"}, {"michael11", "michael17"}}) {
    const std::string name = pair.first + " -> " + pair.second;
    const PairRun r = run_pair(pair.first, pair.second);
    CHECK_MESSAGE(r.best_error <= 0.10, name);
    CHECK_MESSAGE(r.n_matches >= 25, name);
  }
}

TEST_CASE("tosca5k david1 -> david6: the zoomout regions mend a map with flipped arms") {
  if (testing::shared_data().empty()) {
    MESSAGE("skipped: ../shared/data is not beside the repository");
    return;
  }
  // Without regions ZoomOut keeps the legs and head direct and the arms flipped, from every start.
  const PairRun without = run_pair("david1", "david6", {"zoomout.regions=0"});
  CHECK(without.best_error > 0.15);
  const PairRun with = run_pair("david1", "david6");
  CHECK(with.best_error < 0.05);
  CHECK(with.metrics["zoomout_region"].get<int>() == 1);
  CHECK(with.n_matches >= 25);
}
