// Runs a graph through an installed isoring on its built-in procedural pair and prints the metrics.
// Usage: consumer [GRAPH]    (default: the installed graphs/paper.yaml)
#include <isoring/isoring.h>

#include <iostream>

int main(int argc, char** argv) {
  const std::string graph = argc > 1 ? argv[1] : DEFAULT_GRAPH;
  try {
    const auto experiment = isoring::Experiment::from_file(graph, {"pictures=false"});
    isoring::RunSettings settings;
    settings.threads = 2;
    const isoring::Result result = experiment.run(settings);
    if (!result.ok()) {
      std::cerr << "consumer: " << result.error() << "\n";
      return 1;
    }
    for (const auto& [name, value] : result.metrics().items())
      if (value.is_number()) std::cout << name << " " << value.dump() << "\n";
    std::cout << "dense_map_vertices " << result.dense_targets().size() << "\n";
    return 0;
  } catch (const std::exception& e) {
    std::cerr << e.what() << "\n";
    return 1;
  }
}
