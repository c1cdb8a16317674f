#include "engine/cli/bench_descriptor.h"

#include "algorithms/geodesic/distance_oracle.h"
#include "algorithms/evaluation/ground_truth.h"
#include "algorithms/io/mesh_io.h"
#include "algorithms/descriptor/vicinity_area.h"

#include <fmt/format.h>

#include <chrono>
#include <cmath>
#include <iostream>

namespace isoring::cli {

namespace {

Surface read(const std::string& path) {
  mesh_io::RawMesh raw = mesh_io::read_mesh(path);
  return Surface::build(std::move(raw.positions), std::move(raw.faces));
}

double correlation(const std::vector<double>& a, const std::vector<double>& b) {
  const double n = static_cast<double>(a.size());
  double ma = 0, mb = 0;
  for (size_t i = 0; i < a.size(); ++i) {
    ma += a[i];
    mb += b[i];
  }
  ma /= n;
  mb /= n;
  double sab = 0, saa = 0, sbb = 0;
  for (size_t i = 0; i < a.size(); ++i) {
    sab += (a[i] - ma) * (b[i] - mb);
    saa += (a[i] - ma) * (a[i] - ma);
    sbb += (b[i] - mb) * (b[i] - mb);
  }
  return sab / std::sqrt(saa * sbb);
}

}  // namespace

int bench_descriptor(const std::string& source, const std::string& target, const std::string& truth, double radius,
                     int rings) {
  const Surface s = read(source), t = read(target);
  const ground_truth::Map map = ground_truth::parse(truth, s, t.n_vertices());
  auto os = geodesic::make_propagation_oracle(s, geodesic::Method::fmm);
  auto ot = geodesic::make_propagation_oracle(t, geodesic::Method::fmm);
  const double rs = radius * std::sqrt(s.area), rt = radius * std::sqrt(t.area);
  const auto bs = geodesic::compute_balls(*os, s.n_vertices(), rs);
  const auto bt = geodesic::compute_balls(*ot, t.n_vertices(), rt);
  std::cout << fmt::format("{} -> {} ({}), radius {} sqrt(area), {} rings, fast marching, every vertex\n\n", source,
                           target, truth, radius, rings);
  std::cout << "| area | ring | correlation of corresponding vertices | mean abs difference |\n|---|---|---|---|\n";
  for (auto area : {descriptor::Area::whole, descriptor::Area::partial}) {
    descriptor::Options o;
    o.area = area;
    o.radii = descriptor::ring_radii(rs, rings, descriptor::Spacing::exponential);
    const Eigen::MatrixXd ds = descriptor::vicinity_areas(s, bs, o);
    o.radii = descriptor::ring_radii(rt, rings, descriptor::Spacing::exponential);
    const Eigen::MatrixXd dt = descriptor::vicinity_areas(t, bt, o);
    for (int r = 0; r < rings; ++r) {
      std::vector<double> a, b;
      double diff = 0;
      for (int v = 0; v < s.n_vertices(); ++v) {
        const int w = v < static_cast<int>(map.target_of.size()) ? map.target_of[v] : -1;
        if (w < 0) continue;
        a.push_back(ds(v, r));
        b.push_back(dt(w, r));
        diff += std::abs(ds(v, r) - dt(w, r));
      }
      std::cout << fmt::format("| {} | {} ({:.3g} sqrt(area)) | {:.3f} | {:.4f} |\n",
                               area == descriptor::Area::whole ? "whole" : "partial", r + 1,
                               radius * descriptor::ring_radii(1.0, rings, descriptor::Spacing::exponential)[r],
                               correlation(a, b), diff / a.size());
    }
  }
  return 0;
}

}  // namespace isoring::cli
