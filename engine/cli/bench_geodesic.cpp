#include "engine/cli/bench_geodesic.h"

#include "algorithms/geodesic/distance_oracle.h"
#include "algorithms/io/mesh_io.h"

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <iostream>

namespace isoring::cli {

namespace {
using Clock = std::chrono::steady_clock;
double since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }
double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v.empty() ? 0.0 : v[v.size() / 2];
}
}  // namespace

int bench_geodesic(const std::string& path, int sources, double radius) {
  mesh_io::RawMesh raw = mesh_io::read_mesh(path);
  const Surface s = Surface::build(std::move(raw.positions), std::move(raw.faces));
  const int n = s.n_vertices();
  const double scale = std::sqrt(s.area);
  std::vector<int> picks;
  for (int k = 0; k < sources; ++k) picks.push_back(static_cast<int>((static_cast<long long>(k) * 7919 + 13) % n));

  std::vector<geodesic::Method> methods{geodesic::Method::dijkstra, geodesic::Method::fmm};
  if (geodesic::exact_available()) methods.push_back(geodesic::Method::exact);
  // Reference distances: exact when the build has CGAL.
  std::vector<std::vector<double>> reference;
  if (geodesic::exact_available()) {
    auto exact = geodesic::make_exact_oracle(s);
    for (int v : picks) {
      const int src[1] = {v};
      reference.push_back(exact->from(src));
    }
  }
  std::cout << fmt::format("{}: {} vertices, {} faces; {} sources; one thread\n\n", path, n, s.n_faces(), sources);
  std::cout << "| method | setup s | one source, all vertices (median s) | mean error vs exact | vicinities at "
            << radius << " sqrt(area), all vertices (s) |\n|---|---|---|---|---|\n";
  for (auto m : methods) {
    auto t0 = Clock::now();
    auto oracle = geodesic::make_propagation_oracle(s, m);
    const double setup = since(t0);
    std::vector<double> times, errors;
    for (size_t k = 0; k < picks.size(); ++k) {
      const int src[1] = {picks[k]};
      auto t = Clock::now();
      std::vector<double> d = oracle->from(src);
      times.push_back(since(t));
      if (!reference.empty()) {
        double sum = 0;
        int count = 0;
        for (int v = 0; v < n; ++v)
          if (std::isfinite(reference[k][v]) && reference[k][v] > 0) {
            sum += std::abs(d[v] - reference[k][v]) / reference[k][v];
            ++count;
          }
        errors.push_back(count ? sum / count : 0.0);
      }
    }
    std::string balls = "n/a (one exact propagation per vertex)";
    if (m != geodesic::Method::exact) {
      auto t = Clock::now();
      std::vector<geodesic::Reached> out;
      for (int v = 0; v < n; ++v) {
        out.clear();
        oracle->ball(v, radius * scale, out);
      }
      balls = fmt::format("{:.2f}", since(t));
    }
    std::cout << fmt::format("| {} | {:.3f} | {:.4f} | {} | {} |\n", geodesic::method_name(m), setup, median(times),
                             errors.empty() ? "n/a" : fmt::format("{:.2f}%", 100 * median(errors)), balls);
  }
  return 0;
}

}  // namespace isoring::cli
