// A sweep driven from code: the plan (graph text plus axes, as on the command line), the run into a
// sweep folder, and the rows read back. Two descriptor radii x two affinity widths of the built-in
// procedural pair, whose ground truth is the identity.
// Usage: example_sweep_from_code FOLDER      (exit 0 when every point finished)
#include "engine/sweep.h"
#include "engine/sweep_plan.h"

#include <fstream>
#include <iostream>

namespace {

const char* kGraph = R"(graph: small_pair
vars:
  radius: 0.05
nodes:
  src:      {type: load, params: {path: builtin:creature}}
  tgt:      {type: load, params: {path: builtin:creature-bent}}
  geo_src:  {type: geodesic, in: {mesh: src.mesh}, params: {radius: 0.08, centres: sample, spacing: 0.03}}
  geo_tgt:  {type: geodesic, in: {mesh: tgt.mesh}, params: {radius: 0.08, centres: sample, spacing: 0.03}}
  desc_src: {type: descriptor, in: {geodesics: geo_src.geodesics}, params: {radius: "${radius}", rings: 3}}
  desc_tgt: {type: descriptor, in: {geodesics: geo_tgt.geodesics}, params: {radius: "${radius}", rings: 3}}
  feat_src: {type: nms, in: {descriptor: desc_src.descriptor}, params: {max_features: 15}}
  feat_tgt: {type: nms, in: {descriptor: desc_tgt.descriptor}, params: {max_features: 15}}
  affinity: {type: affinity, in: {source: feat_src.features, target: feat_tgt.features}}
  spectral: {type: spectral, in: {affinity: affinity.affinity}}
  match:    {type: discretize, in: {scores: spectral.scores}}
  error:    {type: error, in: {correspondences: match.correspondences, geodesics: geo_tgt.geodesics}, params: {truth: identity}}
)";

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::cerr << "usage: example_sweep_from_code FOLDER\n";
    return 2;
  }
  using namespace isoring::engine;
  try {
    // The arguments are those of `isoring sweep`: a list value makes an axis.
    const SweepPlan plan =
        plan_sweep_text(kGraph, "small_pair.yaml", {"radius=[0.045, 0.055]", "affinity.sd1=[0.2, 0.4]"});
    std::cout << plan.points.size() << " points\n";
    SweepOptions options;
    options.out_dir = argv[1];
    options.force = true;  // a folder from an earlier run of the example is started again
    const SweepSummary summary = run_sweep(plan, options);
    std::cout << summary.ok << " ok, " << summary.failed << " failed; " << summary.computed << " node computations, "
              << summary.reused << " shared\n";
    // results.csv: one row per point, the swept values then the metrics.
    std::ifstream csv(options.out_dir / "results.csv");
    for (std::string line; std::getline(csv, line);) std::cout << line.substr(0, 80) << "\n";
    return summary.ok == static_cast<int>(plan.points.size()) ? 0 : 1;
  } catch (const std::exception& e) {
    std::cerr << e.what() << "\n";
    return 1;
  }
}
