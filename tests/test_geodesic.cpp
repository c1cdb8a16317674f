// Geodesic propagation (fmm, dijkstra) against closed-form distances on procedural meshes, plus the
// contract of Propagator::propagate that the descriptors rely on.
#include "algorithms/geodesic/geodesic.h"
#include "algorithms/geometry/primitives.h"

#include <doctest/doctest.h>

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <random>
#include <stdexcept>
#include <thread>
#include <vector>

using isoring::Face;
using isoring::Surface;
using isoring::Vec3;
using isoring::geodesic::kInf;
using isoring::geodesic::Method;
using isoring::geodesic::Propagator;
using isoring::geodesic::Reached;
namespace primitives = isoring::primitives;

namespace {

Surface with_positions(const Surface& s, std::vector<Vec3> positions) {
  return Surface::build(std::move(positions), s.faces);
}

// x += k y: still flat (so geodesics are straight segments of the convex parallelogram) but for
// k >= 2 every triangle of the grid has a corner between 135 and 180 degrees.
Surface sheared_grid(int n, double k) {
  const Surface g = primitives::grid(n, n, 2.0, 2.0);
  std::vector<Vec3> p = g.positions;
  for (Vec3& v : p) v.x() += k * v.y();
  return with_positions(g, std::move(p));
}

Surface bumpy_grid(int n) {
  const Surface g = primitives::grid(n, n, 2.0, 2.0);
  std::vector<Vec3> p = g.positions;
  for (Vec3& v : p) v.z() = 0.15 * std::sin(3.0 * v.x()) * std::cos(2.0 * v.y());
  return with_positions(g, std::move(p));
}

int centre_vertex(int n) { return (n / 2) * n + n / 2; }

double obtuse_fraction(const Surface& s) {
  int obtuse = 0;
  for (const Face& f : s.faces)
    for (int k = 0; k < 3; ++k) {
      const Vec3 a = s.positions[f[(k + 1) % 3]] - s.positions[f[k]];
      const Vec3 b = s.positions[f[(k + 2) % 3]] - s.positions[f[k]];
      if (a.dot(b) < 0.0) ++obtuse;
    }
  return static_cast<double>(obtuse) / s.n_faces();
}

std::vector<double> field(const Surface& s, Method m, int source, const Propagator::Options& options = {}) {
  const Propagator p(s, m, options);
  auto scratch = p.make_scratch();
  const int sources[] = {source};
  return p.distances_from(sources, scratch);
}

struct Errors {
  double max_abs = 0.0;
  double mean_abs = 0.0;
  double max_rel_far = 0.0;  // relative error where the true distance is >= far
};

template <class Exact>
Errors errors(const Surface& s, const std::vector<double>& d, Exact exact, double far) {
  Errors e;
  for (int v = 0; v < s.n_vertices(); ++v) {
    const double t = exact(s.positions[v]);
    const double err = std::abs(d[v] - t);
    e.max_abs = std::max(e.max_abs, err);
    e.mean_abs += err / s.n_vertices();
    if (t >= far) e.max_rel_far = std::max(e.max_rel_far, err / t);
  }
  return e;
}

Errors plane_errors(const Surface& s, Method m, int source, const Propagator::Options& options = {}) {
  const Vec3 c = s.positions[source];
  return errors(
      s, field(s, m, source, options), [&](const Vec3& p) { return (p - c).norm(); }, 0.5);
}

Errors sphere_errors(const Surface& s, double radius, int source) {
  const Vec3 c = s.positions[source];
  auto great_circle = [&](const Vec3& p) {
    return radius * std::acos(std::clamp(p.dot(c) / (radius * radius), -1.0, 1.0));
  };
  return errors(s, field(s, Method::fmm, source), great_circle, 0.5 * radius);
}

bool scratch_is_clean(const Propagator::Scratch& s) {
  return std::all_of(s.distance.begin(), s.distance.end(), [](double d) { return d == kInf; }) &&
         std::all_of(s.state.begin(), s.state.end(), [](unsigned char c) { return c == 0; }) &&
         std::all_of(s.heap_pos.begin(), s.heap_pos.end(), [](int i) { return i == -1; }) && s.touched.empty() &&
         s.heap.empty();
}

}  // namespace

TEST_CASE("primitives: sizes and measures") {
  // The geodesic tests below trust these meshes to be what they claim.
  const Surface g = primitives::grid(5, 4, 2.0, 3.0);
  CHECK(g.n_vertices() == 20);
  CHECK(g.n_faces() == 24);
  CHECK(g.area == doctest::Approx(6.0));
  CHECK(g.positions[0].x() == doctest::Approx(-1.0));
  CHECK(g.positions[19].y() == doctest::Approx(1.5));

  const Surface d = primitives::disc(1.0, 5);
  CHECK(d.n_vertices() == 1 + 3 * 5 * 6);
  CHECK(d.n_vertices() - d.n_edges + d.n_faces() == 1);  // a topological disc
  CHECK(d.positions[0].norm() == 0.0);
  CHECK(d.area == doctest::Approx(std::numbers::pi).epsilon(0.03));

  const Surface s = primitives::icosphere(2.0, 2);
  CHECK(s.n_vertices() == 162);
  CHECK(s.n_faces() == 320);
  CHECK(s.n_vertices() - s.n_edges + s.n_faces() == 2);  // a closed sphere, no duplicated midpoints
  for (const Vec3& p : s.positions) CHECK(p.norm() == doctest::Approx(2.0));
  CHECK(s.area == doctest::Approx(16.0 * std::numbers::pi).epsilon(0.05));
}

TEST_CASE("primitives: irregular_disc is deterministic, unflipped and obtuse-heavy") {
  const Surface a = primitives::irregular_disc(1.0, 10, 7);
  const Surface b = primitives::irregular_disc(1.0, 10, 7);
  const Surface c = primitives::irregular_disc(1.0, 10, 8);
  const Surface regular = primitives::disc(1.0, 10);
  REQUIRE(a.n_vertices() == regular.n_vertices());
  CHECK(a.positions == b.positions);  // tests built on it must be reproducible
  CHECK(a.positions != c.positions);
  // Same orientation as the regular disc, face by face: jitter never folds the sheet.
  for (int f = 0; f < a.n_faces(); ++f) {
    auto signed_z = [&](const Surface& s) {
      const Face& t = s.faces[f];
      return (s.positions[t[1]] - s.positions[t[0]]).cross(s.positions[t[2]] - s.positions[t[0]]).z();
    };
    CHECK(signed_z(a) * signed_z(regular) > 0.0);
  }
  CHECK(a.area == doctest::Approx(regular.area));  // only interior vertices move
  CHECK(obtuse_fraction(a) > 0.25);
}

TEST_CASE("geodesic: fmm and dijkstra on a flat grid vs euclidean distance") {
  // h = 0.1 and 0.05 on a 2 x 2 square, source at the centre.
  const Surface coarse = primitives::grid(21, 21, 2.0, 2.0);
  const Surface fine = primitives::grid(41, 41, 2.0, 2.0);
  const Errors fmm_coarse = plane_errors(coarse, Method::fmm, centre_vertex(21));
  const Errors fmm_fine = plane_errors(fine, Method::fmm, centre_vertex(41));
  const Errors dij_coarse = plane_errors(coarse, Method::dijkstra, centre_vertex(21));
  const Errors dij_fine = plane_errors(fine, Method::dijkstra, centre_vertex(41));

  // fmm is first order: the error is a fraction of an edge (measured 0.024 and 0.016), 2% relative
  // at distances >= 0.5 (measured 0.022), and it shrinks with refinement.
  CHECK(fmm_coarse.max_abs < 0.03);
  CHECK(fmm_fine.max_abs < 0.02);
  CHECK(fmm_fine.max_abs < 0.8 * fmm_coarse.max_abs);
  CHECK(fmm_fine.mean_abs < 0.8 * fmm_coarse.mean_abs);
  CHECK(fmm_fine.max_rel_far < 0.03);

  // Dijkstra measures paths along edges (0 / 45 / 90 degrees here): up to ~8% too long whatever
  // the resolution, which is why fmm exists.
  CHECK(dij_coarse.max_rel_far > 0.05);
  CHECK(dij_fine.max_rel_far > 0.05);
  CHECK(dij_fine.max_rel_far < 0.09);
  CHECK(dij_fine.mean_abs > 3.0 * fmm_fine.mean_abs);
}

TEST_CASE("geodesic: fmm on an icosphere vs great-circle distance") {
  // Curved surface: the unfolding is not involved (no obtuse corners), the update must work on
  // triangles that are not coplanar with their neighbours.
  const double r = 1.0;
  const Errors s3 = sphere_errors(primitives::icosphere(r, 3), r, 0);  // 642 vertices
  const Errors s4 = sphere_errors(primitives::icosphere(r, 4), r, 0);  // 2562 vertices
  CHECK(s3.max_abs < 0.06);                                            // measured 0.044 with edges of 0.15
  CHECK(s4.max_abs < 0.04);                                            // measured 0.031 with edges of 0.075
  CHECK(s4.max_abs < 0.8 * s3.max_abs);
  CHECK(s4.mean_abs < 0.8 * s3.mean_abs);
  CHECK(s4.max_rel_far < 0.06);  // measured 0.048, at the nearest vertices counted (0.5 r)
}

TEST_CASE("geodesic: unfolding keeps fmm accurate on obtuse triangles") {
  // Every triangle has a ~162 degree corner. Without the split the obtuse corners fall back to the
  // graph metric along edges that point the wrong way; with it the error stays first order.
  const int n = 41;
  const Surface s = sheared_grid(n, 3.0);
  REQUIRE(obtuse_fraction(s) == 1.0);
  const Propagator p(s, Method::fmm);
  const auto& stats = p.unfold_stats();
  CHECK(stats.obtuse_corners == s.n_faces());
  CHECK(stats.split + stats.sector + stats.unsplit == stats.obtuse_corners);
  CHECK(stats.split > 0.9 * stats.obtuse_corners);  // measured 95%; walks off the boundary miss
  Propagator::Options plain;
  plain.unfold_obtuse = false;
  const Errors unfolded = plane_errors(s, Method::fmm, centre_vertex(n));
  const Errors as_is = plane_errors(s, Method::fmm, centre_vertex(n), plain);
  CHECK(unfolded.mean_abs < 0.006);                 // measured 0.0036 (h = 0.05 along x)
  CHECK(unfolded.max_rel_far < 0.08);               // measured 0.046, at the boundary
  CHECK(as_is.mean_abs > 5.0 * unfolded.mean_abs);  // measured 15x
  CHECK(as_is.max_rel_far > 0.5);

  // Jittered disc: a realistic mix (~30% obtuse, some thin) rather than a worst case.
  const Surface d = primitives::irregular_disc(1.0, 20, 7);
  const Errors fmm = plane_errors(d, Method::fmm, 0);
  const Errors fmm_plain = plane_errors(d, Method::fmm, 0, plain);
  const Errors dijkstra = plane_errors(d, Method::dijkstra, 0);
  CHECK(fmm.mean_abs < 0.02);  // measured 0.0156 (h = 0.05)
  CHECK(fmm.mean_abs < fmm_plain.mean_abs);
  CHECK(fmm.mean_abs < 0.5 * dijkstra.mean_abs);
}

TEST_CASE("geodesic: degenerate-looking triangles stay robust") {
  // Shear 20: corners of 0.14 and 179.7 degrees, where no acute split exists within the walk. The
  // values get worse but must stay usable: finite, never below the straight-line distance, never
  // negative, no NaN, and accepted in increasing order.
  const int n = 21;
  const Surface s = sheared_grid(n, 20.0);
  const int src = centre_vertex(n);
  for (const Method m : {Method::fmm, Method::dijkstra}) {
    const std::vector<double> d = field(s, m, src);
    for (int v = 0; v < s.n_vertices(); ++v) {
      REQUIRE(std::isfinite(d[v]));
      CHECK(d[v] >= (s.positions[v] - s.positions[src]).norm() * (1.0 - 1e-9));
    }
    const Propagator p(s, m);
    auto scratch = p.make_scratch();
    std::vector<Reached> out;
    const int sources[] = {src};
    p.propagate(sources, kInf, scratch, out);
    REQUIRE(static_cast<int>(out.size()) == s.n_vertices());
    CHECK(std::is_sorted(out.begin(), out.end(),
                         [](const Reached& a, const Reached& b) { return a.distance < b.distance; }));
  }
}

TEST_CASE("geodesic: metric properties") {
  // Downstream code treats these as a metric: symmetric matrices, triangle inequality in the
  // sampling. fmm is only approximately symmetric (its error depends on the source), dijkstra
  // exactly. A bumpy sheet so that the triangles are not coplanar.
  const Surface s = bumpy_grid(31);
  const double h = s.mean_edge_length;  // ~0.077
  for (const Method m : {Method::fmm, Method::dijkstra}) {
    CAPTURE(isoring::geodesic::method_name(m));
    const Propagator p(s, m);
    auto scratch = p.make_scratch();
    const double tol = m == Method::fmm ? 0.3 * h : 1e-12;  // fmm: measured 0.012 = 0.16 h
    std::mt19937 rng(5);
    std::uniform_int_distribution<int> pick(0, s.n_vertices() - 1);
    for (int k = 0; k < 20; ++k) {
      const int a = pick(rng), b = pick(rng), c = pick(rng);
      CHECK(p.distance(a, a, scratch) == 0.0);
      const double ab = p.distance(a, b, scratch), ba = p.distance(b, a, scratch);
      const double ac = p.distance(a, c, scratch), bc = p.distance(b, c, scratch);
      CHECK(ab >= 0.0);
      CHECK(std::abs(ab - ba) <= tol);
      CHECK(ac <= ab + bc + tol);
      // A geodesic is never shorter than the chord.
      CHECK(ab >= (s.positions[a] - s.positions[b]).norm() * (1.0 - 1e-9));
    }
  }
}

TEST_CASE("geodesic: propagate returns exactly the ball of distances_from, then the front") {
  // Descriptors sample isolines from the ball and interpolate along edges crossing the radius;
  // both need the final part to agree with the full field and the front to enclose it.
  const Surface s = primitives::irregular_disc(1.0, 16, 3);
  for (const Method m : {Method::fmm, Method::dijkstra}) {
    CAPTURE(isoring::geodesic::method_name(m));
    const Propagator p(s, m);
    auto scratch = p.make_scratch();
    for (const int source : {0, 17, 300}) {
      const int sources[] = {source};
      const std::vector<double> full = p.distances_from(sources, scratch);
      for (const double radius : {0.0, 0.15, 0.4}) {
        CAPTURE(source);
        CAPTURE(radius);
        std::vector<Reached> out;
        p.propagate(sources, radius, scratch, out);
        std::vector<char> in_ball(s.n_vertices(), 0), in_front(s.n_vertices(), 0);
        size_t n_final = 0;
        while (n_final < out.size() && out[n_final].distance <= radius) ++n_final;
        for (size_t i = 0; i < out.size(); ++i) {
          const Reached& r = out[i];
          if (i < n_final) {
            CHECK(r.distance == static_cast<float>(full[r.vertex]));
            CHECK(in_ball[r.vertex] == 0);
            in_ball[r.vertex] = 1;
            if (i > 0) CHECK(out[i - 1].distance <= r.distance);
          } else {
            CHECK(r.distance > radius);  // the front comes after every final vertex
            CHECK(in_front[r.vertex] == 0);
            in_front[r.vertex] = 1;
          }
        }
        for (int v = 0; v < s.n_vertices(); ++v) CHECK((in_ball[v] == 1) == (full[v] <= radius));
        CHECK(in_ball[source] == 1);
        // Every edge leaving the ball ends on the front, so crossings can be interpolated.
        const auto& nb = s.vertex_neighbors;
        for (int v = 0; v < s.n_vertices(); ++v)
          if (in_ball[v])
            for (int i = nb.begin(v); i < nb.end(v); ++i) CHECK((in_ball[nb.items[i]] || in_front[nb.items[i]]));
        CHECK(scratch_is_clean(scratch));
      }
    }
  }
}

TEST_CASE("geodesic: several components and unreachable vertices") {
  // TOSCA meshes can carry stray components: they must stay at +inf, not break the propagation.
  const Surface one = primitives::grid(9, 9, 1.0, 1.0);
  const Surface s = primitives::two_copies(one, 5.0);
  const int n = one.n_vertices();
  for (const Method m : {Method::fmm, Method::dijkstra}) {
    const Propagator p(s, m);
    auto scratch = p.make_scratch();
    const int sources[] = {n + 40};
    const std::vector<double> d = p.distances_from(sources, scratch);
    for (int v = 0; v < n; ++v) CHECK(d[v] == kInf);
    for (int v = n; v < 2 * n; ++v) CHECK(std::isfinite(d[v]));
    std::vector<Reached> out;
    p.propagate(sources, 100.0, scratch, out);
    CHECK(static_cast<int>(out.size()) == n);  // the whole second component, no front
    for (const Reached& r : out) CHECK(r.vertex >= n);
    CHECK(p.distance(0, n, scratch) == kInf);
    CHECK(scratch_is_clean(scratch));
  }
}

TEST_CASE("geodesic: scratch reuse gives identical results") {
  // One scratch serves thousands of calls per thread; any state left behind would corrupt the next
  // call, and an early stop (distance(a, b)) leaves the most behind.
  const Surface s = bumpy_grid(25);
  const Propagator p(s, Method::fmm);
  auto scratch = p.make_scratch();
  const int sources[] = {100};
  const int others[] = {7, 500};
  std::vector<Reached> first, again;
  p.propagate(sources, 0.5, scratch, first);
  for (int k = 0; k < 3; ++k) {
    p.distance(3, 400, scratch);
    p.distances_from(others, scratch);
    std::vector<Reached> big;
    p.propagate(others, 10.0, scratch, big);
    again.clear();
    p.propagate(sources, 0.5, scratch, again);
    REQUIRE(again.size() == first.size());
    for (size_t i = 0; i < first.size(); ++i) {
      CHECK(again[i].vertex == first[i].vertex);
      CHECK(again[i].distance == first[i].distance);
    }
  }
  CHECK(scratch_is_clean(scratch));
}

TEST_CASE("geodesic: distance(a, b) equals distances_from({a})[b]") {
  // The early exit must not change the value: same order of acceptance up to b.
  const Surface s = primitives::irregular_disc(1.0, 12, 11);
  for (const Method m : {Method::fmm, Method::dijkstra}) {
    const Propagator p(s, m);
    auto scratch = p.make_scratch();
    std::mt19937 rng(2);
    std::uniform_int_distribution<int> pick(0, s.n_vertices() - 1);
    for (int k = 0; k < 10; ++k) {
      const int a = pick(rng), b = pick(rng);
      const int sources[] = {a};
      CHECK(p.distance(a, b, scratch) == p.distances_from(sources, scratch)[b]);
    }
  }
}

TEST_CASE("geodesic: several sources") {
  // Sources all start at 0: the field is the distance to the nearest one (exactly so for the
  // graph metric, within the usual error for fmm).
  const int n = 31;
  const Surface s = primitives::grid(n, n, 2.0, 2.0);
  const int a = 5 * n + 5, b = 20 * n + 24;
  const int both[] = {a, b};
  const std::vector<double> da = field(s, Method::dijkstra, a), db = field(s, Method::dijkstra, b);
  const Propagator dijkstra(s, Method::dijkstra), fmm(s, Method::fmm);
  auto scratch = dijkstra.make_scratch();
  const std::vector<double> d2 = dijkstra.distances_from(both, scratch);
  const std::vector<double> f2 = fmm.distances_from(both, scratch);
  for (int v = 0; v < s.n_vertices(); ++v) {
    CHECK(d2[v] == std::min(da[v], db[v]));
    const double exact = std::min((s.positions[v] - s.positions[a]).norm(), (s.positions[v] - s.positions[b]).norm());
    CHECK(std::abs(f2[v] - exact) < 0.03);
  }
  CHECK(d2[a] == 0.0);
  CHECK(d2[b] == 0.0);
}

TEST_CASE("geodesic: face orientation does not matter") {
  // Loaded meshes are not always consistently oriented; nothing may depend on the winding.
  const Surface s = primitives::irregular_disc(1.0, 12, 5);
  std::vector<Face> flipped = s.faces;
  for (size_t f = 0; f < flipped.size(); f += 2) std::swap(flipped[f][1], flipped[f][2]);
  const Surface t = Surface::build(s.positions, flipped);
  const std::vector<double> ds = field(s, Method::fmm, 0), dt = field(t, Method::fmm, 0);
  for (int v = 0; v < s.n_vertices(); ++v) CHECK(dt[v] == doctest::Approx(ds[v]).epsilon(1e-9));
}

TEST_CASE("geodesic: shared propagator, one scratch per thread") {
  // The engine shares one const Propagator between worker threads.
  const Surface s = primitives::icosphere(1.0, 3);
  const Propagator p(s, Method::fmm);
  const int n_threads = 2, per_thread = 20;
  std::vector<std::vector<double>> expected(n_threads * per_thread), got(n_threads * per_thread);
  {
    auto scratch = p.make_scratch();
    for (int i = 0; i < n_threads * per_thread; ++i) {
      const int sources[] = {i * 13};
      expected[i] = p.distances_from(sources, scratch);
    }
  }
  std::vector<std::thread> threads;
  for (int t = 0; t < n_threads; ++t)
    threads.emplace_back([&, t] {
      auto scratch = p.make_scratch();
      for (int i = t * per_thread; i < (t + 1) * per_thread; ++i) {
        const int sources[] = {i * 13};
        got[i] = p.distances_from(sources, scratch);
      }
    });
  for (auto& th : threads) th.join();
  for (int i = 0; i < n_threads * per_thread; ++i) CHECK(got[i] == expected[i]);
}

TEST_CASE("geodesic: argument errors") {
  const Surface s = primitives::grid(4, 4, 1.0, 1.0);
  CHECK_THROWS_AS(Propagator(s, Method::exact), std::invalid_argument);
  const Propagator p(s, Method::fmm);
  auto scratch = p.make_scratch();
  const int bad[] = {0, 16};
  std::vector<Reached> out;
  CHECK_THROWS_AS(p.propagate(bad, 1.0, scratch, out), std::out_of_range);
  CHECK(scratch_is_clean(scratch));  // nothing half-done left behind
  CHECK_THROWS_AS(p.distance(0, -1, scratch), std::out_of_range);
  const Surface other = primitives::grid(5, 5, 1.0, 1.0);
  auto wrong = Propagator(other, Method::fmm).make_scratch();
  CHECK_THROWS_AS(p.distance(0, 1, wrong), std::invalid_argument);
  CHECK(isoring::geodesic::method_name(Method::fmm) == "fmm");
  CHECK(isoring::geodesic::method_name(Method::dijkstra) == "dijkstra");
}
