#include "algorithms/geometry/sample_graph.h"

#include "algorithms/geometry/sampling.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <queue>
#include <stdexcept>
#include <tuple>
#include <utility>

namespace isoring {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
using Item = std::pair<double, int>;
using MinHeap = std::priority_queue<Item, std::vector<Item>, std::greater<>>;

}  // namespace

SampleGraph::SampleGraph(const Surface& s, const std::vector<int>& samples) {
  const int n = s.n_vertices();
  if (samples.empty()) throw std::invalid_argument("sample graph: no samples");
  std::vector<char> seen(static_cast<size_t>(n), 0);
  for (int v : samples) {
    if (v < 0 || v >= n) throw std::invalid_argument("sample graph: a sample is not a vertex of the surface");
    if (seen[v]) throw std::invalid_argument("sample graph: a sample is given twice");
    seen[v] = 1;
  }
  sampling::Nearest regions = sampling::nearest_of(s, samples);
  nearest_ = std::move(regions.source);
  const std::vector<double>& dist = regions.distance;
  auto length = [&](int u, int w) { return (s.positions[u] - s.positions[w]).norm(); };
  // The edges between regions, the shortest path across them kept per pair of samples.
  std::vector<std::tuple<int, int, double>> links;
  for (int u = 0; u < n; ++u)
    for (int e = s.vertex_neighbors.begin(u); e < s.vertex_neighbors.end(u); ++e) {
      const int w = s.vertex_neighbors.items[e];
      const int a = nearest_[u], b = nearest_[w];
      if (a < 0 || b < 0 || a == b) continue;
      links.emplace_back(a, b, dist[u] + length(u, w) + dist[w]);
    }
  // Sorted by the pair, then by length: the first of each pair's run is its shortest.
  std::sort(links.begin(), links.end());
  const int m = static_cast<int>(samples.size());
  offsets_.assign(static_cast<size_t>(m) + 1, 0);
  for (size_t i = 0; i < links.size(); ++i) {
    const auto [a, b, l] = links[i];
    if (i > 0 && std::get<0>(links[i - 1]) == a && std::get<1>(links[i - 1]) == b) continue;
    ++offsets_[static_cast<size_t>(a) + 1];
    neighbours_.push_back(b);
    lengths_.push_back(l);
  }
  for (int a = 0; a < m; ++a) offsets_[static_cast<size_t>(a) + 1] += offsets_[static_cast<size_t>(a)];
}

std::vector<double> SampleGraph::distances_from(int from) const {
  if (from < 0 || from >= size()) throw std::invalid_argument("sample graph: no such sample");
  std::vector<double> dist(static_cast<size_t>(size()), kInf);
  dist[from] = 0;
  MinHeap heap;
  heap.push({0.0, from});
  while (!heap.empty()) {
    const auto [d, a] = heap.top();
    heap.pop();
    if (d > dist[a]) continue;
    for (int e = offsets_[a]; e < offsets_[a + 1]; ++e) {
      const double nd = d + lengths_[e];
      if (nd < dist[neighbours_[e]]) {
        dist[neighbours_[e]] = nd;
        heap.push({nd, neighbours_[e]});
      }
    }
  }
  return dist;
}

}  // namespace isoring
