#include "algorithms/matching/orientation.h"

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <utility>

namespace isoring::orientation {

std::vector<Vec3> vertex_normals(const Surface& surface) {
  std::vector<Vec3> normals(surface.positions.size(), Vec3::Zero());
  for (const Face& f : surface.faces) {
    const Vec3 twice_area_normal =
        (surface.positions[f[1]] - surface.positions[f[0]]).cross(surface.positions[f[2]] - surface.positions[f[0]]);
    for (int v : f) normals[v] += twice_area_normal;
  }
  for (Vec3& n : normals) {
    const double length = n.norm();
    n = length > 0 ? Vec3(n / length) : Vec3::Zero();
  }
  return normals;
}

Voter::Voter(const Surface& source, const Surface& target, std::vector<int> source_vertices, const Options& options)
    : source_(&source),
      target_(&target),
      source_vertices_(std::move(source_vertices)),
      options_(options),
      source_normals_(vertex_normals(source)),
      target_normals_(vertex_normals(target)) {
  for (int v : source_vertices_)
    if (v < 0 || v >= source.n_vertices()) throw std::invalid_argument("orientation: source vertex out of range");
  if (options.neighbours < 2) throw std::invalid_argument("orientation: at least 2 neighbours span a triangle");
  // Each match's nearest other matches, by source position: the same for every map of these vertices.
  const size_t n = source_vertices_.size();
  const size_t k = n == 0 ? 0 : std::min(n - 1, static_cast<size_t>(options.neighbours));
  neighbours_.resize(n);
  std::vector<std::pair<double, size_t>> by_distance;
  for (size_t i = 0; i < n; ++i) {
    const Vec3& p = source.positions[source_vertices_[i]];
    by_distance.clear();
    for (size_t j = 0; j < n; ++j)
      if (j != i) by_distance.push_back({(source.positions[source_vertices_[j]] - p).squaredNorm(), j});
    std::partial_sort(by_distance.begin(), by_distance.begin() + static_cast<std::ptrdiff_t>(k), by_distance.end());
    for (size_t x = 0; x < k; ++x) neighbours_[i].push_back(by_distance[x].second);
  }
}

std::vector<double> Voter::votes(const std::vector<int>& target_vertices) const {
  if (source_vertices_.size() != target_vertices.size())
    throw std::invalid_argument("orientation: as many target vertices as source vertices are needed");
  for (int v : target_vertices)
    if (v < 0 || v >= target_->n_vertices()) throw std::invalid_argument("orientation: target vertex out of range");
  const Surface& source = *source_;
  const Surface& target = *target_;
  // Proper triangles only: |a x b| >= min_sine |a| |b|. One standing on edge to the surface (its plane
  // holding the normal, as on a symmetric mesh) has no turning sense to compare; its sign is rounding.
  auto turn = [&](const Vec3& a, const Vec3& b, const Vec3& normal) {
    const Vec3 c = a.cross(b);
    const double d = c.dot(normal), scale = a.norm() * b.norm();
    if (!(c.norm() >= options_.min_sine * scale) || !(std::abs(d) > 1e-3 * scale)) return 0;
    return d > 0 ? 1 : -1;
  };
  std::vector<double> out(source_vertices_.size(), 0.0);
  for (size_t i = 0; i < out.size(); ++i) {
    const Vec3& p = source.positions[source_vertices_[i]];
    const Vec3& q = target.positions[target_vertices[i]];
    const std::vector<size_t>& near = neighbours_[i];
    double sum = 0;
    int count = 0;
    for (size_t x = 0; x < near.size(); ++x)
      for (size_t y = x + 1; y < near.size(); ++y) {
        const size_t a = near[x], b = near[y];
        const int s = turn(source.positions[source_vertices_[a]] - p, source.positions[source_vertices_[b]] - p,
                           source_normals_[source_vertices_[i]]);
        const int t = turn(target.positions[target_vertices[a]] - q, target.positions[target_vertices[b]] - q,
                           target_normals_[target_vertices[i]]);
        if (s == 0 || t == 0) continue;
        sum += s * t;
        ++count;
      }
    out[i] = count > 0 ? sum / count : 0.0;
  }
  return out;
}

double Voter::mean_vote(const std::vector<int>& target_vertices) const {
  const std::vector<double> v = votes(target_vertices);
  double sum = 0;
  for (double x : v) sum += x;
  return v.empty() ? 0.0 : sum / static_cast<double>(v.size());
}

std::vector<double> votes(const Surface& source, const Surface& target, const std::vector<int>& source_vertices,
                          const std::vector<int>& target_vertices, const Options& options) {
  if (source_vertices.size() != target_vertices.size())
    throw std::invalid_argument("orientation: as many target vertices as source vertices are needed");
  return Voter(source, target, source_vertices, options).votes(target_vertices);
}

double mean_vote(const Surface& source, const Surface& target, const std::vector<int>& source_vertices,
                 const std::vector<int>& target_vertices, const Options& options) {
  if (source_vertices.size() != target_vertices.size())
    throw std::invalid_argument("orientation: as many target vertices as source vertices are needed");
  return Voter(source, target, source_vertices, options).mean_vote(target_vertices);
}

std::vector<int> agreeing(const std::vector<double>& votes) {
  double sum = 0;
  for (double v : votes) sum += v;
  std::vector<int> keep;
  for (size_t i = 0; i < votes.size(); ++i)
    if (!(votes[i] * sum < 0)) keep.push_back(static_cast<int>(i));
  return keep;
}

}  // namespace isoring::orientation
