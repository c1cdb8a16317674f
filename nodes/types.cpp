#include "nodes/types.h"

#include "algorithms/evaluation/map_error.h"

#include <oneapi/tbb/parallel_for.h>

#include <cmath>

namespace isoring {

std::vector<double> Geodesics::distances_from(std::span<const int> sources) const {
  if (!has_all_pairs()) return oracle->from(sources);
  const size_t nv = static_cast<size_t>(n());
  std::vector<double> d(nv, geodesic::kInf);
  for (int s : sources)
    for (size_t j = 0; j < nv; ++j) d[j] = std::min(d[j], static_cast<double>(all_pairs[s * nv + j]));
  return d;
}

Eigen::MatrixXd Geodesics::among(const std::vector<int>& vertices) const {
  {
    std::lock_guard lock(memo->mutex);
    if (auto it = memo->among.find(vertices); it != memo->among.end()) return it->second;
  }
  const int k = static_cast<int>(vertices.size());
  Eigen::MatrixXd d(k, k);
  // One propagation per vertex, independent rows: parallel and still deterministic.
  tbb::parallel_for(0, k, [&](int i) {
    const int src[1] = {vertices[i]};
    std::vector<double> row = distances_from(src);
    for (int j = 0; j < k; ++j) d(i, j) = row[vertices[j]];
  });
  Eigen::MatrixXd symmetric = 0.5 * (d + d.transpose());
  std::lock_guard lock(memo->mutex);
  if (memo->among.size() >= GeodesicsMemo::kAmongEntries) memo->among.clear();
  memo->among.emplace(vertices, symmetric);
  return symmetric;
}

double Geodesics::between(int a, int b) const {
  const std::uint64_t key =
      (static_cast<std::uint64_t>(static_cast<std::uint32_t>(a)) << 32) | static_cast<std::uint32_t>(b);
  {
    std::lock_guard lock(memo->mutex);
    if (auto it = memo->between.find(key); it != memo->between.end()) return it->second;
  }
  const double d = oracle->between(a, b);
  std::lock_guard lock(memo->mutex);
  if (memo->between.size() >= GeodesicsMemo::kBetweenEntries) memo->between.clear();
  memo->between.emplace(key, d);
  return d;
}

const pair_distances::Landmarks& Geodesics::landmarks() const {
  tbb::collaborative_call_once(memo->landmarks_once, [this] {
    memo->landmarks = pair_distances::make_landmarks(*oracle, mesh->surface.positions, map_error::kLandmarks);
  });
  return memo->landmarks;
}

double Geodesics::diameter() const {
  std::call_once(memo->diameter_once, [this] {
    int start[1] = {0};
    for (int sweep = 0; sweep < 2; ++sweep) {
      std::vector<double> d = distances_from(start);
      int far = 0;
      for (int v = 0; v < static_cast<int>(d.size()); ++v)
        if (std::isfinite(d[v]) && d[v] > d[far]) far = v;
      if (sweep == 1) memo->diameter = d[far];
      start[0] = far;
    }
  });
  return memo->diameter;
}

std::shared_ptr<const Hypotheses> hypotheses_of(const Correspondences& c) {
  auto h = std::make_shared<Hypotheses>();
  h->source = c.source;
  h->target = c.target;
  for (size_t k = 0; k < c.matches.size(); ++k) {
    const size_t g = c.group.empty() ? 0 : static_cast<size_t>(c.group[k]);
    if (g >= h->maps.size()) h->maps.resize(g + 1);
    h->maps[g].push_back(c.matches[k]);
  }
  return h;
}

}  // namespace isoring
