// The paper graph end to end on real data: tosca5k pairs from ../shared/data (skipped when it is not
// beside the repository), against the target of docs/results.md (best_error <= 0.10, >= 25 matches).
// Pairs with a known difficulty are chosen, so that each guards the mechanism that mends it. Each run
// takes about a second (5,000-vertex meshes).
#include "engine/executor.h"
#include "engine/graph_loader.h"
#include "node_runner.h"

#include <doctest/doctest.h>
#include <nlohmann/json.hpp>

#include <string>
#include <utility>
#include <vector>

using namespace isoring;

namespace {

// Whether ../shared/data is there; says so when it is not.
bool have_data() {
  if (!testing::shared_data().empty()) return true;
  MESSAGE("skipped: ../shared/data is not beside the repository");
  return false;
}

// graphs/paper.yaml on tosca5k A -> B with the vts ground truth, no pictures; its merged metrics, or
// empty ones when the run failed (the failure is reported).
nlohmann::json run_pair(const std::string& a, const std::string& b) {
  const auto dir = testing::shared_data() / "tosca5k";
  const auto corres = dir / "corres";
  const std::vector<std::string> overrides = {
      "source=" + (dir / (a + ".off")).string(), "target=" + (dir / (b + ".off")).string(),
      "truth=vts:" + (corres / (a + ".vts")).string() + "," + (corres / (b + ".vts")).string(),
      "truth_sym=vts:" + (corres / (a + ".vts")).string() + "," + (corres / (b + ".sym.vts")).string(),
      "pictures=false"};
  auto graph = engine::load_graph_file((testing::source_dir() / "graphs" / "paper.yaml").string(), overrides);
  const auto result = engine::execute(graph);
  CHECK_MESSAGE(result.ok, a << " -> " << b << ": " << result.error);
  if (!result.ok) return nlohmann::json::object();
  MESSAGE(a << " -> " << b << ": best_error " << result.metrics["best_error"].get<double>() << ", "
            << result.metrics["n_matches"].get<int>() << " matches");
  return result.metrics;
}

}  // namespace

TEST_CASE("tosca5k: the paper graph meets the target on a pair of each of the four classes") {
  if (!have_data()) return;
  // cat1 -> cat10 is the weakest of the held-out sample (docs/results.md); michael11 -> michael17 needs
  // the orientation starts of the zoomout node. A plain pair, not a structured binding: clang 14 (the
  // sanitizer build) cannot capture bindings in the lambdas the CHECK macros expand to.
  for (const auto& pair : std::vector<std::pair<std::string, std::string>>{
           {"cat1", "cat10"}, {"centaur0", "centaur2"}, {"david0", "david1"}, {"michael11", "michael17"}}) {
    const std::string name = pair.first + " -> " + pair.second;
    const auto m = run_pair(pair.first, pair.second);
    CHECK_MESSAGE(m.value("best_error", 1.0) <= 0.10, name);
    CHECK_MESSAGE(m.value("n_matches", 0) >= 25, name);
  }
}

TEST_CASE("tosca5k david1 -> david6: a map with flipped arms and direct legs is mended into the direct map") {
  if (!have_data()) return;
  // From the input maps alone (zoomout.regions=0, no mirror twins or descriptor start) ZoomOut keeps the
  // legs and head direct and the arms flipped: best_error 0.214 (docs/results.md). Regions of the map
  // and the mirror twins give starts that are consistent throughout.
  const auto m = run_pair("david1", "david6");
  CHECK(m.value("best_error", 1.0) < 0.05);
  CHECK(m.value("dense_mean_error", 1.0) < 0.05);  // the direct map, every listed vertex
  CHECK(m.value("direction_met", 0) == 1);
  CHECK(m.value("n_matches", 0) >= 25);
}
