#include "algorithms/geometry/sampling.h"

#include "algorithms/geometry/kd_tree.h"

#include <algorithm>
#include <limits>
#include <queue>
#include <tuple>

namespace isoring::sampling {

std::vector<int> by_position(const Surface& s) {
  std::vector<int> out;
  for (int v = 0; v < s.n_vertices(); ++v)
    if (s.vertex_faces.size(v) > 0) out.push_back(v);
  std::sort(out.begin(), out.end(), [&](int a, int b) {
    const Vec3 &p = s.positions[a], &q = s.positions[b];
    return std::tie(p.x(), p.y(), p.z()) < std::tie(q.x(), q.y(), q.z());
  });
  return out;
}

std::vector<int> front_order(const Surface& s) {
  const int n = s.n_vertices();
  std::vector<int> in_faces;
  Vec3 centroid = Vec3::Zero();
  for (int v = 0; v < n; ++v)
    if (s.vertex_neighbors.size(v) > 0) {
      in_faces.push_back(v);
      centroid += s.positions[v];
    }
  if (in_faces.empty()) return {};
  centroid /= static_cast<double>(in_faces.size());
  // Ties (equal distances, common on regular meshes) go by position, not by index: rank[v] is v's place
  // in the lexicographic order of the positions.
  const std::vector<int> positioned = by_position(s);
  std::vector<int> rank(n, -1);
  for (size_t i = 0; i < positioned.size(); ++i) rank[positioned[i]] = static_cast<int>(i);
  // Seeds: the farthest vertex from the centroid first, then, for each component not reached yet, its
  // farthest one.
  std::vector<double> reach(n, 0.0);
  for (int v : in_faces) reach[v] = (s.positions[v] - centroid).squaredNorm();
  std::vector<int> seeds = in_faces;
  std::sort(seeds.begin(), seeds.end(),
            [&](int a, int b) { return reach[a] != reach[b] ? reach[a] > reach[b] : rank[a] < rank[b]; });
  std::vector<double> dist(n, std::numeric_limits<double>::infinity());
  std::vector<char> done(n, 0);
  std::vector<int> order;
  order.reserve(in_faces.size());
  using Item = std::pair<double, int>;  // (distance, rank)
  std::priority_queue<Item, std::vector<Item>, std::greater<>> heap;
  for (int seed : seeds) {
    if (done[seed]) continue;
    dist[seed] = 0;
    heap.push({0.0, rank[seed]});
    while (!heap.empty()) {
      const auto [d, r] = heap.top();
      heap.pop();
      const int u = positioned[static_cast<size_t>(r)];
      if (done[u] || d > dist[u]) continue;
      done[u] = 1;
      order.push_back(u);
      for (int e = s.vertex_neighbors.begin(u); e < s.vertex_neighbors.end(u); ++e) {
        const int w = s.vertex_neighbors.items[e];
        const double nd = d + (s.positions[u] - s.positions[w]).norm();
        if (nd < dist[w]) {
          dist[w] = nd;
          heap.push({nd, rank[w]});
        }
      }
    }
  }
  return order;
}

std::vector<int> poisson_sample(const Surface& s, double spacing) {
  const int n = s.n_vertices();
  std::vector<double> dist(n, std::numeric_limits<double>::infinity());
  std::vector<int> touched;
  std::vector<char> covered(n, 0);
  std::vector<int> samples;
  using Item = std::pair<double, int>;
  // One heap for every sample's search (each ends empty): its storage is allocated once.
  std::priority_queue<Item, std::vector<Item>, std::greater<>> heap;
  for (int v : front_order(s)) {
    if (covered[v]) continue;
    samples.push_back(v);
    // Cover everything within `spacing` of the new sample (bounded Dijkstra).
    dist[v] = 0;
    touched.assign(1, v);
    heap.push({0.0, v});
    while (!heap.empty()) {
      auto [d, u] = heap.top();
      heap.pop();
      if (d > dist[u] || d > spacing) continue;
      covered[u] = 1;
      for (int e = s.vertex_neighbors.begin(u); e < s.vertex_neighbors.end(u); ++e) {
        const int w = s.vertex_neighbors.items[e];
        const double nd = d + (s.positions[u] - s.positions[w]).norm();
        if (nd < dist[w] && nd <= spacing) {
          if (!std::isfinite(dist[w])) touched.push_back(w);
          dist[w] = nd;
          heap.push({nd, w});
        }
      }
    }
    for (int u : touched) dist[u] = std::numeric_limits<double>::infinity();
  }
  return samples;
}

Nearest nearest_of(const Surface& s, const std::vector<int>& sources) {
  const int n = s.n_vertices();
  Nearest out;
  out.distance.assign(static_cast<size_t>(n), std::numeric_limits<double>::infinity());
  out.source.assign(static_cast<size_t>(n), -1);
  std::vector<double>& dist = out.distance;
  std::vector<int>& label = out.source;
  using Item = std::pair<double, int>;
  std::priority_queue<Item, std::vector<Item>, std::greater<>> heap;
  for (size_t i = 0; i < sources.size(); ++i) {
    const int v = sources[i];
    dist[v] = 0;
    label[v] = static_cast<int>(i);
    heap.push({0.0, v});
  }
  while (!heap.empty()) {
    auto [d, u] = heap.top();
    heap.pop();
    if (d > dist[u]) continue;
    for (int e = s.vertex_neighbors.begin(u); e < s.vertex_neighbors.end(u); ++e) {
      const int w = s.vertex_neighbors.items[e];
      const double nd = d + (s.positions[u] - s.positions[w]).norm();
      if (nd < dist[w]) {
        dist[w] = nd;
        label[w] = label[u];
        heap.push({nd, w});
      }
    }
  }
  return out;
}

std::vector<int> nearest_labelled(const Surface& s, const std::vector<char>& labelled) {
  std::vector<int> sources;
  for (int v = 0; v < s.n_vertices(); ++v)
    if (labelled[v]) sources.push_back(v);
  std::vector<int> nearest = nearest_of(s, sources).source;
  for (int& v : nearest)
    if (v >= 0) v = sources[static_cast<size_t>(v)];
  return nearest;
}

std::vector<int> nearest_in_faces(const Surface& s) {
  const int n = s.n_vertices();
  std::vector<int> in_faces, out(n, -1);
  for (int v = 0; v < n; ++v)
    if (s.vertex_faces.size(v) > 0) {
      in_faces.push_back(v);
      out[v] = v;
    }
  if (in_faces.empty() || static_cast<int>(in_faces.size()) == n) return out;
  Eigen::MatrixXd sites(in_faces.size(), 3), strays(n - in_faces.size(), 3);
  for (size_t i = 0; i < in_faces.size(); ++i) sites.row(static_cast<Eigen::Index>(i)) = s.positions[in_faces[i]];
  std::vector<int> stray;
  for (int v = 0; v < n; ++v)
    if (out[v] < 0) {
      strays.row(static_cast<Eigen::Index>(stray.size())) = s.positions[v];
      stray.push_back(v);
    }
  const std::vector<int> nearest = kd_tree::Index(sites).nearest(strays);
  for (size_t i = 0; i < stray.size(); ++i) out[stray[i]] = in_faces[nearest[i]];
  return out;
}

}  // namespace isoring::sampling
