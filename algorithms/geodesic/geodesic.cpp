#include "algorithms/geodesic/geodesic.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace isoring::geodesic {

namespace {

constexpr unsigned char kUntouched = 0;
constexpr unsigned char kTrial = 1;
constexpr unsigned char kFinal = 2;

// Below this sin^2 of the corner angle the Gram matrix is too ill-conditioned to trust.
constexpr double kMinSin2 = 1e-8;
// Corners with cos below this are obtuse; exact right angles (grids) are left alone.
constexpr double kObtuseCos = -1e-9;

struct P2 {
  double x, y;
};
P2 operator-(P2 a, P2 b) { return {a.x - b.x, a.y - b.y}; }
double dot(P2 a, P2 b) { return a.x * b.x + a.y * b.y; }
double cross(P2 a, P2 b) { return a.x * b.y - a.y * b.x; }

// Places R in the plane from its distances to P and Q, on the side of line PQ opposite to O.
P2 unfold_vertex(P2 p, P2 q, P2 o, double pr, double qr) {
  const P2 e = q - p;
  const double len = std::sqrt(dot(e, e));
  const double ex = e.x / len, ey = e.y / len;
  const double x = (pr * pr - qr * qr + len * len) / (2.0 * len);
  const double y = std::sqrt(std::max(0.0, pr * pr - x * x));
  const double side = cross(e, o - p) > 0.0 ? -1.0 : 1.0;  // left normal is (-ey, ex)
  return {p.x + x * ex - side * y * ey, p.y + x * ey + side * y * ex};
}

// Binary min-heap on distance with decrease-key: pos[v] is v's slot, -1 when v is not in the heap.
// Lazy deletion was measured 30% slower overall on TOSCA balls: an fmm vertex is typically
// improved several times before it is accepted, and every stale entry costs a pop. Holes are moved
// instead of swapping entries.
struct Heap {
  using Entry = std::pair<double, int>;

  static void push_or_decrease(std::vector<Entry>& h, int* pos, double d, int v) {
    size_t i = pos[v] >= 0 ? static_cast<size_t>(pos[v]) : h.size();
    if (i == h.size()) h.emplace_back();
    while (i > 0) {
      const size_t parent = (i - 1) / 2;
      if (!(d < h[parent].first)) break;
      h[i] = h[parent];
      pos[h[i].second] = static_cast<int>(i);
      i = parent;
    }
    h[i] = {d, v};
    pos[v] = static_cast<int>(i);
  }

  static Entry pop(std::vector<Entry>& h, int* pos) {
    const Entry top = h.front();
    pos[top.second] = -1;
    const Entry last = h.back();
    h.pop_back();
    const size_t n = h.size();
    if (n == 0) return top;
    size_t i = 0;
    for (size_t child = 1; child < n; child = 2 * i + 1) {
      if (child + 1 < n && h[child + 1].first < h[child].first) ++child;
      if (!(h[child].first < last.first)) break;
      h[i] = h[child];
      pos[h[i].second] = static_cast<int>(i);
      i = child;
    }
    h[i] = last;
    pos[last.second] = static_cast<int>(i);
    return top;
  }
};

// Rounds to float on the same side of max_distance as d, so that callers comparing the float with
// max_distance classify final and front vertices as the propagation did.
float to_float(double d, double max_distance) {
  const float f = static_cast<float>(d);
  if (d <= max_distance) return f > max_distance ? std::nextafter(f, 0.0f) : f;
  return f <= max_distance ? std::nextafter(f, std::numeric_limits<float>::infinity()) : f;
}

}  // namespace

std::string_view method_name(Method m) {
  switch (m) {
    case Method::fmm:
      return "fmm";
    case Method::dijkstra:
      return "dijkstra";
    case Method::exact:
      return "exact";
  }
  return "unknown";
}

Propagator::Propagator(const Surface& surface, Method method) : Propagator(surface, method, Options{}) {}

Propagator::Propagator(const Surface& surface, Method method, const Options& options)
    : surface_(surface), method_(method) {
  switch (method) {
    case Method::dijkstra:
      build_edges();
      break;
    case Method::fmm:
      build_fmm(options);
      break;
    case Method::exact:
      throw std::invalid_argument("geodesic::Propagator does not handle Method::exact");
  }
}

void Propagator::build_edges() {
  const Csr& nb = surface_.vertex_neighbors;
  edge_offsets_ = nb.offsets;
  edges_.resize(nb.items.size());
  for (int v = 0; v < nb.rows(); ++v)
    for (int i = nb.begin(v); i < nb.end(v); ++i)
      edges_[i] = {nb.items[i], (surface_.positions[nb.items[i]] - surface_.positions[v]).norm()};
}

// With Q the inverse Gram matrix of (C->x, C->y), a planar front T(p) = T_C + g.p, |g| = 1, through
// x at tx and y at tx + du has (t, t - du) Q (t, t - du)^T = 1 for t = T_C - tx, a quadratic whose
// larger root is t = k1 du + sqrt(k2 du^2 + k3). The direction -g back from C is Q (t, t - du), so
// the upwind test is (q00 + q01) t >= q01 du and (q01 + q11) t >= q11 du.
Propagator::Update Propagator::make_update(int c, int y, double xx, double xy, double yy) {
  const double inv = 1.0 / (xx * yy - xy * xy);
  const double q00 = yy * inv, q01 = -xy * inv, q11 = xx * inv;
  const double inv_a = 1.0 / (q00 + 2.0 * q01 + q11);
  Update u;
  u.to = c;
  u.other = y;
  u.length = std::sqrt(xx);
  u.s1 = q01 + q11;
  const double k1 = u.s1 * inv_a;
  u.k2 = k1 * k1 - q11 * inv_a;
  u.k3 = inv_a;
  u.s0 = q00 + q01;
  u.q01 = q01;
  u.q11 = q11;
  return u;
}

Propagator::Update Propagator::make_edge(int c, double length) {
  Update u;
  u.to = c;
  u.length = length;
  return u;
}

// The face other than `face` on edge (p, q): -1 on the boundary, the first found if non-manifold.
int Propagator::across(int face, int p, int q) const {
  const Csr& vf = surface_.vertex_faces;
  for (int i = vf.begin(p); i < vf.end(p); ++i) {
    const int g = vf.items[i];
    if (g == face) continue;
    const Face& t = surface_.faces[g];
    if (t[0] == q || t[1] == q || t[2] == q) return g;
  }
  return -1;
}

// Walks the strip of triangles crossed by the bisector of the obtuse corner C of `face`, unfolded
// into the plane of (A, B, C) with C at the origin and A on the x axis. Returns the first vertex D
// in the acute section (angles ACD and DCB both <= 90 degrees, Kimmel-Sethian's choice), else the
// first one met inside the sector ACB, else none (vertex -1).
Propagator::Split Propagator::unfold(int face, int c, int a, int b, int max_steps) const {
  const auto& pos = surface_.positions;
  const Vec3 ca = pos[a] - pos[c];
  const Vec3 cb = pos[b] - pos[c];
  const double la = ca.norm();
  const double lb = cb.norm();
  const double cos_c = ca.dot(cb) / (la * lb);
  const P2 a2{la, 0.0};
  const P2 b2{lb * cos_c, lb * std::sqrt(std::max(0.0, 1.0 - cos_c * cos_c))};
  const P2 bisector{a2.x / la + b2.x / lb, a2.y / la + b2.y / lb};

  Split fallback;
  int p = a, q = b;
  P2 p2 = a2, q2 = b2, o2{0.0, 0.0};
  for (int step = 0; step < max_steps; ++step) {
    const int g = across(face, p, q);
    if (g < 0) break;  // boundary: nothing to unfold into
    const Face& t = surface_.faces[g];
    const int r = t[0] != p && t[0] != q ? t[0] : (t[1] != p && t[1] != q ? t[1] : t[2]);
    if (r == c) break;  // walked around a vertex back to C
    const P2 r2 = unfold_vertex(p2, q2, o2, (pos[r] - pos[p]).norm(), (pos[r] - pos[q]).norm());
    if (r != a && r != b && cross(a2, r2) > 0.0 && cross(r2, b2) > 0.0) {
      // Right virtual angles count as acute: lattices put vertices exactly on the section's edges.
      const double slack = -1e-9 * std::sqrt(dot(r2, r2));
      if (dot(r2, a2) >= slack * la && dot(r2, b2) >= slack * lb) return {r, r2.x, r2.y, true};
      if (fallback.vertex < 0) fallback = {r, r2.x, r2.y, false};
    }
    // Continue through the edge of (p, q, r) that the bisector leaves by; p lies on A's side.
    if (cross(bisector, r2) < 0.0) {
      o2 = p2;
      p = r, p2 = r2;
    } else {
      o2 = q2;
      q = r, q2 = r2;
    }
    face = g;
  }
  return fallback;
}

void Propagator::build_fmm(const Options& options) {
  const auto& pos = surface_.positions;
  const int nf = surface_.n_faces();
  const int nv = surface_.n_vertices();

  // How each corner updates its vertex; the unfolding walk runs once per obtuse corner.
  enum Use : unsigned char { kTriangle, kEdges, kSplit };
  std::vector<unsigned char> use(3 * static_cast<size_t>(nf), kTriangle);
  std::vector<Split> splits(options.unfold_obtuse ? 3 * static_cast<size_t>(nf) : 0);
  if (options.unfold_obtuse) {
    for (int f = 0; f < nf; ++f) {
      const Face& t = surface_.faces[f];
      for (int k = 0; k < 3; ++k) {
        const int c = t[k], a = t[(k + 1) % 3], b = t[(k + 2) % 3];
        const Vec3 ca = pos[a] - pos[c], cb = pos[b] - pos[c];
        const double aa = ca.squaredNorm(), ab = ca.dot(cb), bb = cb.squaredNorm();
        const bool degenerate = !(aa * bb - ab * ab > kMinSin2 * aa * bb);
        if (degenerate || ab >= kObtuseCos * std::sqrt(aa * bb)) continue;
        ++unfold_stats_.obtuse_corners;
        const Split split = unfold(f, c, a, b, options.max_unfold_steps);
        const size_t corner = 3 * static_cast<size_t>(f) + k;
        if (split.vertex < 0) {
          ++unfold_stats_.unsplit;
          use[corner] = kEdges;
          continue;
        }
        ++(split.in_section ? unfold_stats_.split : unfold_stats_.sector);
        use[corner] = kSplit;
        splits[corner] = split;
      }
    }
  }

  // Emits every update record as add(from, update); run once to count the rows, once to fill them.
  auto emit = [&](auto&& add) {
    for (int f = 0; f < nf; ++f) {
      const Face& t = surface_.faces[f];
      for (int k = 0; k < 3; ++k) {
        const int c = t[k], a = t[(k + 1) % 3], b = t[(k + 2) % 3];
        const Vec3 ca = pos[a] - pos[c], cb = pos[b] - pos[c];
        const double aa = ca.squaredNorm(), ab = ca.dot(cb), bb = cb.squaredNorm();
        // Triangle (C, x, y) given by the Gram matrix of C->x, C->y; edges only if nearly flat.
        auto triangle = [&](int x, int y, double xx, double xy, double yy) {
          if (!(xx * yy - xy * xy > kMinSin2 * xx * yy)) {
            add(x, make_edge(c, std::sqrt(xx)));
            add(y, make_edge(c, std::sqrt(yy)));
            return;
          }
          add(x, make_update(c, y, xx, xy, yy));
          add(y, make_update(c, x, yy, xy, xx));
        };
        const size_t corner = 3 * static_cast<size_t>(f) + k;
        if (use[corner] == kTriangle) {
          triangle(a, b, aa, ab, bb);
        } else if (use[corner] == kEdges) {
          add(a, make_edge(c, std::sqrt(aa)));
          add(b, make_edge(c, std::sqrt(bb)));
        } else {
          // Virtual triangles (C, A, D) and (C, B, D) in unfold()'s frame: C at the origin, A on x.
          const Split& d = splits[corner];
          const double la = std::sqrt(aa);
          const double bx = ab / la, by = std::sqrt(std::max(0.0, bb - bx * bx));
          const double dd = d.x * d.x + d.y * d.y;
          triangle(a, d.vertex, aa, la * d.x, dd);
          triangle(b, d.vertex, bb, bx * d.x + by * d.y, dd);
        }
      }
    }
  };

  // Rows grouped by the vertex whose acceptance triggers the update, then sorted by target.
  update_offsets_.assign(nv + 1, 0);
  emit([&](int from, const Update&) { ++update_offsets_[from + 1]; });
  for (int i = 0; i < nv; ++i) update_offsets_[i + 1] += update_offsets_[i];
  updates_.resize(update_offsets_[nv]);
  std::vector<int> cursor(update_offsets_.begin(), update_offsets_.end() - 1);
  emit([&](int from, const Update& u) { updates_[cursor[from]++] = u; });
  for (int v = 0; v < nv; ++v)
    std::stable_sort(updates_.begin() + update_offsets_[v], updates_.begin() + update_offsets_[v + 1],
                     [](const Update& l, const Update& r) { return l.to < r.to; });
}

Propagator::Scratch Propagator::make_scratch() const {
  Scratch s;
  const size_t n = surface_.positions.size();
  s.distance.assign(n, kInf);
  s.state.assign(n, kUntouched);
  s.heap_pos.assign(n, -1);
  s.goal.assign(n, 0);
  s.touched.reserve(std::min<size_t>(n, 4096));
  s.heap.reserve(std::min<size_t>(n, 4096));
  return s;
}

void Propagator::reset(Scratch& s) const {
  for (int v : s.touched) {
    s.distance[v] = kInf;
    s.state[v] = kUntouched;
    s.heap_pos[v] = -1;
  }
  s.touched.clear();
  s.heap.clear();
}

void Propagator::run(std::span<const int> sources, double max_distance, std::span<const int> stop_after, Scratch& s,
                     std::vector<Reached>* out) const {
  const int nv = surface_.n_vertices();
  const auto n = static_cast<size_t>(nv);
  if (s.distance.size() != n || s.state.size() != n || s.heap_pos.size() != n || s.goal.size() != n)
    throw std::invalid_argument("geodesic::Propagator: scratch was made for another surface");
  // Checked before anything is touched so that a throw leaves the scratch clean.
  for (int v : sources)
    if (v < 0 || v >= nv) throw std::out_of_range("geodesic::Propagator: source vertex " + std::to_string(v));
  for (int v : stop_after)
    if (v < 0 || v >= nv) throw std::out_of_range("geodesic::Propagator: target vertex " + std::to_string(v));
  // The goals are marked for the run and cleared after it, however it ends.
  unsigned char* goal = s.goal.data();
  int pending = 0;
  for (int v : stop_after)
    if (!goal[v]) {
      goal[v] = 1;
      ++pending;
    }
  struct Unmark {
    unsigned char* goal;
    std::span<const int> vertices;
    ~Unmark() {
      for (int v : vertices) goal[v] = 0;
    }
  } unmark{goal, stop_after};
  double* dist = s.distance.data();
  unsigned char* state = s.state.data();
  auto& heap = s.heap;
  int* pos = s.heap_pos.data();
  auto offer = [&](int v, double d) {
    if (!(d < dist[v])) return;
    if (state[v] == kUntouched) {
      state[v] = kTrial;
      s.touched.push_back(v);
    }
    dist[v] = d;
    Heap::push_or_decrease(heap, pos, d, v);
  };
  for (int v : sources) offer(v, 0.0);

  const bool fmm = method_ == Method::fmm;
  while (!heap.empty()) {
    const auto [tx, x] = Heap::pop(heap, pos);
    if (tx > max_distance) break;
    state[x] = kFinal;
    if (out) out->push_back({x, to_float(tx, max_distance)});
    if (goal[x] && --pending == 0) break;

    if (!fmm) {
      for (int i = edge_offsets_[x], e = edge_offsets_[x + 1]; i < e; ++i) {
        const Edge& edge = edges_[i];
        if (state[edge.to] != kFinal) offer(edge.to, tx + edge.length);
      }
      continue;
    }
    // The heap top is usually the next vertex accepted: fetch its row while this one is processed.
    if (!heap.empty()) __builtin_prefetch(updates_.data() + update_offsets_[heap.front().second]);
    // Rows are sorted by target, so each target is offered (and pushed) once per acceptance.
    double best = kInf;
    for (int i = update_offsets_[x], e = update_offsets_[x + 1]; i < e; ++i) {
      const Update& u = updates_[i];
      if (state[u.to] == kFinal) continue;
      best = std::min(best, tx + u.length);
      if (u.other >= 0 && state[u.other] == kFinal) {
        // Planar front through x at tx and other at dist[other] (see Update): t = T_C - tx is the larger
        // root; du <= 0 because other became final first. Branch-free: these tests are unpredictable.
        const double du = dist[u.other] - tx;
        const double disc = u.k2 * du * du + u.k3;
        const double t = (u.s1 * u.k3) * du + std::sqrt(std::max(disc, 0.0));
        // t >= 0 keeps the accepted order monotone; upwind: the characteristic reaching C comes from
        // inside the triangle, i.e. non-negative coefficients on C->x and C->other.
        const bool ok = (disc >= 0.0) & (t >= 0.0) & (u.s0 * t >= u.q01 * du) & (u.s1 * t >= u.q11 * du);
        best = ok ? std::min(best, tx + t) : best;
      }
      if (i + 1 == e || updates_[i + 1].to != u.to) {
        offer(u.to, best);
        best = kInf;
      }
    }
  }
}

void Propagator::propagate(std::span<const int> sources, double max_distance, Scratch& scratch,
                           std::vector<Reached>& out) const {
  run(sources, max_distance, {}, scratch, &out);
  for (int v : scratch.touched)
    if (scratch.state[v] != kFinal) out.push_back({v, to_float(scratch.distance[v], max_distance)});
  reset(scratch);
}

std::vector<double> Propagator::distances_from(std::span<const int> sources, Scratch& scratch) const {
  run(sources, kInf, {}, scratch, nullptr);
  std::vector<double> result(scratch.distance);
  reset(scratch);
  return result;
}

double Propagator::distance(int a, int b, Scratch& scratch, double within) const {
  const int targets[] = {b};
  return distances_to(a, targets, scratch, within).front();
}

std::vector<double> Propagator::distances_to(int a, std::span<const int> targets, Scratch& scratch,
                                             double within) const {
  const int sources[] = {a};
  run(sources, within, targets, scratch, nullptr);
  std::vector<double> d;
  d.reserve(targets.size());
  for (int b : targets) d.push_back(scratch.state[b] == kFinal ? scratch.distance[b] : kInf);
  reset(scratch);
  return d;
}

}  // namespace isoring::geodesic
