// Dense, direct maps: consistent outward faces, the k-d tree, the functional maps of descriptors (with
// the orientation term), far geodesic pairs by landmark bounds, and through the engine a symmetric
// creature matched to its bent copy, where only the faces' orientation tells the direct map (the
// identity) from its mirror.
#include "algorithms/spectral/functional_map.h"
#include "algorithms/spectral/reduced_operators.h"
#include "algorithms/spectral/intrinsic_symmetry.h"
#include "algorithms/geometry/kd_tree.h"
#include "algorithms/spectral/laplace.h"
#include "algorithms/io/mesh_io.h"
#include "algorithms/geometry/outward_orientation.h"
#include "algorithms/geodesic/pair_distances.h"
#include "algorithms/geometry/procedural.h"
#include "algorithms/geometry/sampling.h"
#include "algorithms/matching/zoomout.h"
#include "nodes/load.h"
#include "nodes/types.h"
#include "tests/node_runner.h"
#include "tests/spectra_skip.h"

#include <doctest/doctest.h>
#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <limits>
#include <filesystem>
#include <fstream>
#include <random>
#include <unistd.h>

using namespace isoring;

namespace {

// The fraction of vertices v whose image lies within `tolerance` sqrt(area) (Euclidean) of truth[v].
double hit_rate(const Surface& target, const std::vector<int>& images, const std::vector<int>& truth,
                double tolerance) {
  int hits = 0;
  for (size_t v = 0; v < images.size(); ++v)
    hits += (target.positions[images[v]] - target.positions[truth[v]]).norm() <= tolerance * std::sqrt(target.area);
  return images.empty() ? 0.0 : static_cast<double>(hits) / images.size();
}

std::filesystem::path temp_dir(const std::string& name) {
  auto dir = std::filesystem::temp_directory_path() / ("isoring-dense-" + name + "-" + std::to_string(::getpid()));
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

}  // namespace

TEST_CASE("outward_orientation: half the faces flipped, or all of them, come back as the clean mesh") {
  const Surface clean = procedural::creature({32, 16, 0.0, 0.0});
  // The procedural creature is consistent and outward already: nothing to do.
  std::vector<Face> faces = clean.faces;
  auto r = outward_orientation::orient(clean.positions, faces);
  CHECK(r.flipped == 0);
  CHECK(r.components == 1);
  CHECK(outward_orientation::signed_volume6(
            clean.positions, faces,
            [&] {
              std::vector<int> all(faces.size());
              for (size_t f = 0; f < all.size(); ++f) all[f] = static_cast<int>(f);
              return all;
            }(),
            Vec3::Zero()) > 0);
  // Every other face flipped: they agree with their neighbours again, outward.
  std::vector<Face> half = clean.faces;
  for (size_t f = 0; f < half.size(); f += 2) std::swap(half[f][1], half[f][2]);
  r = outward_orientation::orient(clean.positions, half);
  CHECK(r.flipped == static_cast<int>((clean.faces.size() + 1) / 2));
  CHECK(half == clean.faces);
  // All flipped (inward normals): the part is turned whole.
  std::vector<Face> inward = clean.faces;
  for (Face& f : inward) std::swap(f[1], f[2]);
  r = outward_orientation::orient(clean.positions, inward);
  CHECK(r.turned == 1);
  CHECK(inward == clean.faces);
}

TEST_CASE("load node: a mesh file with half its faces flipped is re-oriented, with a warning, to the clean mesh") {
  const Surface clean = procedural::creature({32, 16, 0.0, 0.0});
  const auto dir = temp_dir("flipped");
  const auto path = dir / "half-flipped.off";
  {
    std::ofstream out(path);
    out << "OFF\n" << clean.n_vertices() << " " << clean.n_faces() << " 0\n";
    out.precision(17);
    for (const Vec3& p : clean.positions) out << p.x() << " " << p.y() << " " << p.z() << "\n";
    for (int f = 0; f < clean.n_faces(); ++f) {
      const Face& t = clean.faces[f];
      if (f % 2 == 0)
        out << "3 " << t[0] << " " << t[2] << " " << t[1] << "\n";
      else
        out << "3 " << t[0] << " " << t[1] << " " << t[2] << "\n";
    }
  }
  auto run = testing::run_snippet("  m: {type: load, params: {path: \"" + path.string() + "\"}}\n", {}, 0, dir / "run");
  REQUIRE_MESSAGE(run.result.ok, run.result.error);
  const auto mesh = run.output<Mesh>("m", "mesh");
  CHECK(mesh->surface.faces == clean.faces);
  CHECK(mesh->inconsistent_edges == 0);
  std::ifstream log(dir / "run" / "run.log");
  const std::string text((std::istreambuf_iterator<char>(log)), std::istreambuf_iterator<char>());
  CHECK_MESSAGE(text.find(std::to_string(clean.n_faces() / 2) + " of " + std::to_string(clean.n_faces()) +
                          " faces re-oriented") != std::string::npos,
                "the load node says that it re-oriented faces: " << text);
  std::filesystem::remove_all(dir);
}

TEST_CASE("kd_tree::Index: the same nearest rows as brute force, in a high-dimensional embedding") {
  std::mt19937 rng(7);
  std::normal_distribution<double> g;
  Eigen::MatrixXd sites(3000, 40), points(1500, 40);
  for (Eigen::Index i = 0; i < sites.size(); ++i) sites.data()[i] = g(rng);
  for (Eigen::Index i = 0; i < points.size(); ++i) points.data()[i] = g(rng);
  const auto tree = kd_tree::Index(sites).nearest(points);
  const auto brute = zoomout::nearest_rows(points, sites);
  CHECK(tree == brute);
  CHECK_THROWS_AS(kd_tree::Index(sites).nearest(Eigen::MatrixXd(3, 5)), std::invalid_argument);
  CHECK_THROWS_AS(kd_tree::Index(Eigen::MatrixXd(0, 5)), std::invalid_argument);
}

TEST_CASE("functional_map: the wave kernel signature by blocks of rows is the whole product, to the bit") {
  // More rows than one block, and a remainder that is not a multiple of the product kernel's rows.
  std::mt19937 rng(3);
  std::normal_distribution<double> g;
  const Eigen::Index n = 7001, k = 25;
  Eigen::MatrixXd vectors(n, k);
  for (Eigen::Index i = 0; i < vectors.size(); ++i) vectors.data()[i] = g(rng);
  Eigen::VectorXd eigenvalues(k);
  for (Eigen::Index j = 0; j < k; ++j) eigenvalues[j] = j * (j + 1.5);
  const Eigen::MatrixXd got = functional_map::wave_kernel_signature(eigenvalues, vectors, 12);
  // One product of every squared non-constant function (the first eigenvalue, 0, is the constant's) with
  // the energies' weights, built as the function builds them.
  const Eigen::MatrixXd squares = vectors.rightCols(k - 1).array().square();
  const double lo = std::log(eigenvalues[1]), hi = std::log(eigenvalues[k - 1]);
  const double sigma = 6.0 * (hi - lo) / 12, first = lo + 2 * sigma, last = hi - 2 * sigma;
  Eigen::MatrixXd w(k - 1, 12);
  for (int j = 0; j < 12; ++j) {
    const double e = first + (last - first) * j / 11;
    double total = 0;
    for (Eigen::Index i = 0; i < k - 1; ++i) {
      const double d = e - std::log(eigenvalues[i + 1]);
      w(i, j) = std::exp(-d * d / (2 * sigma * sigma));
      total += w(i, j);
    }
    w.col(j) /= total;
  }
  const Eigen::MatrixXd exact = squares * w;
  CHECK(exact == got);
}

TEST_CASE("functional_map: the wave kernel signature ignores rigid motion and is positive") {
  if (testing::skipped_without_spectra()) return;
  const Surface a = procedural::creature({32, 16, 0.0, 0.0});
  std::vector<Vec3> moved;
  const Eigen::Matrix3d rot = Eigen::AngleAxisd(0.7, Vec3(1, 2, 3).normalized()).toRotationMatrix();
  for (const Vec3& p : a.positions) moved.push_back(rot * p + Vec3(5, -2, 1));
  const Surface b = Surface::build(moved, a.faces);
  const auto ba = laplace::smallest_eigenpairs(a, 20), bb = laplace::smallest_eigenpairs(b, 20);
  const Eigen::MatrixXd wa = functional_map::wave_kernel_signature(ba.eigenvalues, ba.vectors, 10);
  const Eigen::MatrixXd wb = functional_map::wave_kernel_signature(bb.eigenvalues, bb.vectors, 10);
  CHECK(wa.rows() == a.n_vertices());
  CHECK(wa.cols() == 10);
  CHECK(wa.minCoeff() >= 0);
  CHECK((wa - wb).norm() / wa.norm() < 1e-4);
  CHECK(functional_map::unit_area_mass(a).sum() == doctest::Approx(1.0));
}

TEST_CASE("functional_map::orientation_operator: the face-by-face integral of phi_i times the derivative of phi_j") {
  // The reference: per face, the area-weighted corner mean of phi_i times the derivative of phi_j along
  // n x grad f, summed over the faces, one entry at a time.
  const Surface s = procedural::creature({16, 8, 0.0, 0.0});
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-1, 1);
  Eigen::MatrixXd phi(s.n_vertices(), 5);
  Eigen::VectorXd f(s.n_vertices());
  for (int v = 0; v < s.n_vertices(); ++v) {
    for (int j = 0; j < phi.cols(); ++j) phi(v, j) = u(rng);
    f[v] = u(rng);
  }
  Eigen::MatrixXd expected = Eigen::MatrixXd::Zero(phi.cols(), phi.cols());
  for (const Face& face : s.faces) {
    const Vec3 a = s.positions[face[0]], b = s.positions[face[1]], c = s.positions[face[2]];
    const Vec3 n = (b - a).cross(c - a);
    const double area = 0.5 * n.norm();
    const Vec3 unit = n.normalized();
    const Vec3 p[3] = {a, b, c};
    Vec3 grad[3];
    for (int k = 0; k < 3; ++k) grad[k] = unit.cross(p[(k + 2) % 3] - p[(k + 1) % 3]) / (2 * area);
    const Vec3 field = unit.cross(f[face[0]] * grad[0] + f[face[1]] * grad[1] + f[face[2]] * grad[2]);
    for (Eigen::Index i = 0; i < phi.cols(); ++i)
      for (Eigen::Index j = 0; j < phi.cols(); ++j) {
        const double mean = (phi(face[0], i) + phi(face[1], i) + phi(face[2], i)) / 3.0;
        const double derivative =
            field.dot(phi(face[0], j) * grad[0] + phi(face[1], j) * grad[1] + phi(face[2], j) * grad[2]);
        expected(i, j) += area * mean * derivative;
      }
  }
  const Eigen::MatrixXd got = functional_map::orientation_operator(s, phi, f);
  CHECK((got - expected).norm() <= 1e-12 * expected.norm());
}

TEST_CASE("reduced_operators: many fields at once, by blocks of rows, as each field's operator alone") {
  // More vertices and faces than a block (256), so that the sums run over several.
  const Surface s = procedural::creature({40, 20, 0.0, 0.0});
  REQUIRE(s.n_vertices() > 600);
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(-1, 1);
  Eigen::MatrixXd phi(s.n_vertices(), 6), fields(s.n_vertices(), 3);
  for (int v = 0; v < s.n_vertices(); ++v) {
    for (int j = 0; j < phi.cols(); ++j) phi(v, j) = u(rng);
    for (int j = 0; j < fields.cols(); ++j) fields(v, j) = u(rng);
  }
  const Eigen::VectorXd mass = functional_map::unit_area_mass(s);
  const auto multiplication = reduced_operators::multiplication(phi, mass, fields);
  const auto orientation = reduced_operators::orientation(s, phi, fields);
  REQUIRE(multiplication.size() == 3);
  REQUIRE(orientation.size() == 3);
  for (Eigen::Index i = 0; i < fields.cols(); ++i) {
    const Eigen::MatrixXd expected = phi.transpose() * mass.cwiseProduct(fields.col(i)).asDiagonal() * phi;
    CHECK((multiplication[static_cast<size_t>(i)] - expected).norm() <= 1e-12 * expected.norm());
    const Eigen::MatrixXd alone = functional_map::orientation_operator(s, phi, fields.col(i));
    CHECK((orientation[static_cast<size_t>(i)] - alone).norm() <= 1e-12 * alone.norm());
  }
  // The orientation term depends on the faces' orientation alone (the area weight cancels the
  // gradients' 1 / area): the vertices moved a little, no face turned over, give the same operators.
  Surface moved = s;
  std::normal_distribution<double> jitter(0.0, 0.05 * s.mean_edge_length);
  for (auto& p : moved.positions) p += Vec3(jitter(rng), jitter(rng), jitter(rng));
  moved.face_areas.clear();
  for (const Face& t : moved.faces)
    moved.face_areas.push_back(
        0.5 *
        (moved.positions[t[1]] - moved.positions[t[0]]).cross(moved.positions[t[2]] - moved.positions[t[0]]).norm());
  const auto after = reduced_operators::orientation(moved, phi, fields);
  for (size_t i = 0; i < after.size(); ++i) CHECK((after[i] - orientation[i]).norm() <= 1e-12 * orientation[i].norm());
  CHECK_THROWS_AS(reduced_operators::multiplication(phi, mass.head(10), fields), std::invalid_argument);
  CHECK_THROWS_AS(reduced_operators::orientation(s, phi.topRows(10), fields), std::invalid_argument);
}

TEST_CASE(
    "functional_map::solve: the direct map of a symmetric creature onto its bent copy is the identity, the "
    "mirrored one its left-right symmetry") {
  if (testing::skipped_without_spectra()) return;
  procedural::CreatureOptions o{64, 28, 0.0, 0.0};
  o.symmetric = true;
  const Surface a = procedural::creature(o);
  o.bend = 0.6;
  const Surface b = procedural::creature(o);
  const std::vector<int> partner = procedural::mirror_partner(o);
  const auto ba = laplace::smallest_eigenpairs(a, 41), bb = laplace::smallest_eigenpairs(b, 41);
  functional_map::Options fo;
  fo.k = 20;
  std::vector<int> identity(a.n_vertices());
  for (int v = 0; v < a.n_vertices(); ++v) identity[v] = v;
  auto pointwise = [&](const Eigen::MatrixXd& c) {
    return kd_tree::Index(bb.vectors.leftCols(fo.k)).nearest(ba.vectors.leftCols(fo.k) * c);
  };
  for (int sign : {1, -1}) {
    fo.sign = sign;
    const auto r = functional_map::solve({&a, ba.eigenvalues, ba.vectors}, {&b, bb.eigenvalues, bb.vectors}, fo);
    const auto map = pointwise(r.map);
    const double direct = hit_rate(b, map, identity, 0.1), mirrored = hit_rate(b, map, partner, 0.1);
    MESSAGE("sign " << sign << ": " << direct << " of the vertices near the identity, " << mirrored
                    << " near the mirror image");
    // Alone it is a rough start (ZoomOut refines it), but on the asked-for side of the symmetry.
    CHECK((sign > 0 ? direct : mirrored) >= 0.15);
    CHECK((sign > 0 ? direct : mirrored) > 4 * (sign > 0 ? mirrored : direct));
  }
  fo.k = 50;
  CHECK_THROWS_AS(functional_map::solve({&a, ba.eigenvalues, ba.vectors}, {&b, bb.eigenvalues, bb.vectors}, fo),
                  std::invalid_argument);
}

TEST_CASE(
    "intrinsic_symmetry::find: the refined symmetry of a symmetric creature stays its mirror image, and an "
    "unreflecting refinement is not kept") {
  if (testing::skipped_without_spectra()) return;
  procedural::CreatureOptions o{64, 28, 0.0, 0.0};
  o.symmetric = true;
  o.bend = 0.4;
  const Surface s = procedural::creature(o);
  const std::vector<int> partner = procedural::mirror_partner(o);
  const auto basis = laplace::smallest_eigenpairs(s, 41);
  functional_map::Options fo;
  fo.k = 20;
  const auto prepared = functional_map::prepare({&s, basis.eigenvalues, basis.vectors}, fo);
  const double scale = std::sqrt(s.area);
  const std::vector<int> samples = sampling::poisson_sample(s, 0.04 * scale);
  std::vector<int> every(s.n_vertices());
  for (int v = 0; v < s.n_vertices(); ++v) every[v] = v;
  auto error = [&](const intrinsic_symmetry::Result& r) {
    double sum = 0;
    for (int v = 0; v < s.n_vertices(); ++v) sum += (s.positions[r.partner[v]] - s.positions[partner[v]]).norm();
    return sum / s.n_vertices() / scale;
  };
  const auto raw = intrinsic_symmetry::find(s, prepared, basis.vectors, samples, every, fo);
  intrinsic_symmetry::Refinement refinement;
  refinement.samples = samples;
  refinement.candidates = sampling::poisson_sample(s, 0.03 * scale);
  refinement.k_end = 40;
  const auto refined = intrinsic_symmetry::find(s, prepared, basis.vectors, samples, every, fo, refinement);
  MESSAGE("unrefined: " << error(raw) << " of sqrt(area) off, vote " << raw.vote << "; refined from "
                        << refined.refined_from << ": " << error(refined) << ", vote " << refined.vote);
  CHECK(raw.refined_from == 0);
  CHECK(refined.refined_from > 0);
  CHECK(refined.vote < -0.3);
  CHECK(refined.unrefined_vote == raw.vote);
  // Exact before (the mesh is exactly symmetric); the refinement fitted on sampled vertices stays close.
  CHECK(error(raw) < 1e-9);
  CHECK(error(refined) < 0.01);
  // No refinement votes below -1: the unrefined symmetry is kept as it was.
  refinement.max_vote = -1.01;
  const auto kept = intrinsic_symmetry::find(s, prepared, basis.vectors, samples, every, fo, refinement);
  CHECK(kept.refined_from == 0);
  CHECK(kept.partner == raw.partner);
}

TEST_CASE("pair_distances::measure: exact up to exact_within, beyond it estimates that are known to be farther") {
  const Surface s = procedural::creature({48, 20, 0.0, 0.0});
  const auto oracle = geodesic::make_propagation_oracle(s, geodesic::Method::fmm);
  std::mt19937 rng(3);
  std::uniform_int_distribution<int> any(0, s.n_vertices() - 1);
  std::vector<VertexPair> pairs;
  for (int i = 0; i < 300; ++i) pairs.push_back({any(rng), any(rng)});
  pair_distances::Options o;
  o.exact_within = 0.25 * std::sqrt(s.area);
  const auto landmarks = pair_distances::make_landmarks(*oracle, s.positions, 24);
  const auto r = pair_distances::measure(*oracle, landmarks, pairs, o);
  CHECK(r.n_estimated > 0);
  CHECK(r.n_estimated < static_cast<int>(pairs.size()));
  for (size_t i = 0; i < pairs.size(); ++i) {
    const double exact = oracle->between(pairs[i].source, pairs[i].target);
    if (r.estimated[i]) {
      CHECK(exact > o.exact_within);
      CHECK(r.distances[i] == doctest::Approx(exact).epsilon(0.25));
    } else {
      CHECK(r.distances[i] == doctest::Approx(exact));
    }
  }
  // Without landmarks every pair is measured; from the bounds alone, every bounded one is estimated, and
  // the bounds hold the measured distances.
  const auto all = pair_distances::measure(*oracle, {}, pairs, o);
  CHECK(all.n_estimated == 0);
  const auto bounds = pair_distances::measure(*oracle, landmarks, pairs, {o.exact_within, false});
  CHECK(bounds.n_estimated == static_cast<int>(pairs.size()));
  double sum = 0;
  for (const auto& p : pairs) sum += oracle->between(p.source, p.target);
  CHECK(bounds.lower_sum <= sum * (1 + 1e-9));
  CHECK(bounds.upper_sum >= sum * (1 - 1e-9));
}

TEST_CASE("pair_distances::measure: pairs sharing a first vertex share a propagation, with the same distances") {
  // As a dense map's error asks: many vertices sent to one image, each against its own true image.
  const Surface s = procedural::creature({48, 20, 0.0, 0.0});
  const auto oracle = geodesic::make_propagation_oracle(s, geodesic::Method::fmm);
  std::mt19937 rng(5);
  std::uniform_int_distribution<int> any(0, s.n_vertices() - 1);
  std::vector<VertexPair> pairs;
  for (int image = 0; image < 40; ++image) {
    const int a = any(rng);
    for (int j = 0; j < 1 + image % 7; ++j) pairs.push_back({a, any(rng)});
    pairs.push_back({a, a});
    pairs.push_back(pairs.back());  // a repeated pair
  }
  std::shuffle(pairs.begin(), pairs.end(), rng);
  pair_distances::Options o;
  o.exact_within = 0.3 * std::sqrt(s.area);
  for (const auto& landmarks : {pair_distances::Landmarks{}, pair_distances::make_landmarks(*oracle, s.positions, 8)}) {
    const auto r = pair_distances::measure(*oracle, landmarks, pairs, o);
    for (size_t i = 0; i < pairs.size(); ++i) {
      const double alone = landmarks.empty() ? oracle->between(pairs[i].source, pairs[i].target)
                                             : oracle->between_within(pairs[i].source, pairs[i].target, o.exact_within);
      if (!r.estimated[i]) CHECK(r.distances[i] == alone);  // bit for bit: the same propagation's values
    }
  }
  // The propagator itself: one run to many targets gives each the value a run to it alone gives.
  geodesic::Propagator propagator(s, geodesic::Method::fmm);
  auto scratch = propagator.make_scratch();
  std::vector<int> targets;
  for (int j = 0; j < 25; ++j) targets.push_back(any(rng));
  targets.push_back(targets.front());
  for (const double within : {std::numeric_limits<double>::infinity(), 0.2 * std::sqrt(s.area)}) {
    const auto together = propagator.distances_to(targets.back(), targets, scratch, within);
    for (size_t j = 0; j < targets.size(); ++j)
      CHECK(together[j] == propagator.distance(targets.back(), targets[j], scratch, within));
  }
  CHECK_THROWS_AS(propagator.distances_to(0, std::vector<int>{s.n_vertices()}, scratch), std::out_of_range);
  // A refused call leaves the scratch clean for the next.
  CHECK(propagator.distance(0, 0, scratch) == 0.0);
  CHECK(std::all_of(scratch.goal.begin(), scratch.goal.end(), [](unsigned char g) { return g == 0; }));
}

TEST_CASE("zoomout::refine: with an orientation test, the admissible start wins even when it fits worse") {
  if (testing::skipped_without_spectra()) return;
  const Surface a = procedural::creature({48, 20, 0.0, 0.0});
  const Surface b = procedural::creature({48, 20, 0.8, 0.2});
  const auto ba = laplace::smallest_eigenpairs(a, 20), bb = laplace::smallest_eigenpairs(b, 20);
  std::mt19937 rng(11);
  std::uniform_int_distribution<int> any(0, b.n_vertices() - 1);
  std::vector<VertexPair> right, wrong;
  std::vector<int> queries;
  for (int v = 0; v < a.n_vertices(); v += 4) {
    right.push_back({v, v});
    wrong.push_back({v, any(rng)});
    queries.push_back(v);
  }
  const auto samples = sampling::poisson_sample(a, 0.05 * std::sqrt(a.area));
  const auto candidates = sampling::poisson_sample(b, 0.03 * std::sqrt(b.area));
  zoomout::Options o;
  o.k_end = 20;
  auto r = zoomout::refine(ba.vectors, bb.vectors, {wrong, right}, samples, candidates, queries, o);
  CHECK(r.winning_hypothesis == 1);  // the planted right start fits best
  CHECK(r.admissible_found);
  CHECK(r.sample_targets.size() == samples.size());
  // Accept only maps that send the first sample far from itself: the right start's runs are refused.
  o.admissible = [&](const std::vector<int>& t) {
    return (b.positions[t[0]] - b.positions[samples[0]]).norm() > 0.1 * std::sqrt(b.area);
  };
  r = zoomout::refine(ba.vectors, bb.vectors, {wrong, right}, samples, candidates, queries, o);
  CHECK(r.winning_hypothesis == 0);
  // Accept none: the best of all wins, and the result says so.
  o.admissible = [](const std::vector<int>&) { return false; };
  r = zoomout::refine(ba.vectors, bb.vectors, {wrong, right}, samples, candidates, queries, o);
  CHECK_FALSE(r.admissible_found);
  CHECK(r.winning_hypothesis == 1);
}

namespace {

// The symmetric creature's mirror partners as a sym: ground-truth file in `dir`.
std::filesystem::path write_mirror_truth(const std::filesystem::path& dir) {
  const auto sym = dir / "creature.sym";
  procedural::CreatureOptions o;
  o.symmetric = true;
  std::ofstream out(sym);
  for (int p : procedural::mirror_partner(o)) out << p + 1 << "\n";
  return sym;
}

// graphs/paper.yaml on the symmetric creature and its bent copy, with the mirrored ground truth.
testing::SnippetRun run_symmetric(const std::string& sym_file, const std::string& direction, int threads,
                                  std::vector<std::string> more = {}) {
  std::ifstream in(std::string(ISORING_SOURCE_DIR) + "/graphs/paper.yaml");
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  std::vector<std::string> overrides{"source=builtin:creature-symmetric", "target=builtin:creature-symmetric-bent",
                                     "truth_sym=sym:" + sym_file, "pictures=false", "zoomout.direction=" + direction};
  overrides.insert(overrides.end(), more.begin(), more.end());
  return testing::run_snippet(text, overrides, threads);
}

}  // namespace

TEST_CASE(
    "zoomout node: on a left-right symmetric pair, direct gives the identity, mirrored the mirror image, the "
    "dense map covers every vertex once and is the same at 1 and 2 threads") {
  if (testing::skipped_without_spectra()) return;
  const auto dir = temp_dir("symmetric");
  const auto sym = write_mirror_truth(dir);
  for (const std::string direction : {"direct", "mirrored"}) {
    auto run = run_symmetric(sym.string(), direction, 2);
    REQUIRE_MESSAGE(run.result.ok, run.result.error);
    const auto& m = run.metrics_of("dense_error");
    const double direct = m["dense_mean_error"].get<double>(), mirrored = m["dense_mean_error_sym"].get<double>();
    MESSAGE(direction << ": dense error " << direct << " against the identity, " << mirrored << " against the mirror");
    CHECK((direction == "direct" ? direct : mirrored) < 0.03);
    CHECK((direction == "direct" ? mirrored : direct) > 0.1);
    const double vote = run.metrics_of("zoomout")["map_orientation"].get<double>();
    CHECK((direction == "direct" ? vote > 0.5 : vote < -0.5));
    CHECK(run.metrics_of("zoomout")["direction_met"].get<int>() == 1);
    // The paper graph tries up to 3 mirror repairs; a map right as a whole keeps what it had or better.
    const int repairs = run.metrics_of("zoomout")["zoomout_repairs"].get<int>();
    CHECK(repairs >= 0);
    CHECK(repairs <= 3);
    // The winner ranks first among the runs that could win, so no competitor scored better.
    const auto& zm = run.metrics_of("zoomout");
    CHECK(zm["map_competitors"].get<int>() >= 0);
    if (zm.contains("map_margin")) CHECK(zm["map_margin"].get<double>() >= 0);
    // The paper graph ranks the runs last with their distortion: the map right as a whole (the
    // identity, or the mirror, which keeps distances as well) keeps them nearly.
    CHECK(zm["map_distortion"].get<double>() >= 0);
    CHECK(zm["map_distortion"].get<double>() < 0.05);
    const auto map = run.output<Correspondences>("zoomout", "dense_map");
    const auto src = run.output<Mesh>("src", "mesh");
    REQUIRE(static_cast<int>(map->matches.size()) == src->surface.n_vertices());
    for (int v = 0; v < src->surface.n_vertices(); ++v) CHECK(map->matches[v].source_vertex == v);
    if (direction == "direct") {
      auto one = run_symmetric(sym.string(), direction, 1);
      REQUIRE_MESSAGE(one.result.ok, one.result.error);
      const auto map1 = one.output<Correspondences>("zoomout", "dense_map");
      bool same = map1->matches.size() == map->matches.size();
      for (size_t v = 0; same && v < map->matches.size(); ++v)
        same = map1->matches[v].target_vertex == map->matches[v].target_vertex;
      CHECK_MESSAGE(same, "the dense map is the same at 1 and 2 threads");
    }
  }
  std::filesystem::remove_all(dir);
}

TEST_CASE("zoomout node: with the geodesic distortion in the ranking, the map stays direct and reports it") {
  if (testing::skipped_without_spectra()) return;
  const auto dir = temp_dir("geodesic");
  const auto sym = write_mirror_truth(dir);
  auto run = run_symmetric(sym.string(), "direct", 2, {"zoomout.geodesic_distortion_weight=10"});
  REQUIRE_MESSAGE(run.result.ok, run.result.error);
  const auto& zm = run.metrics_of("zoomout");
  REQUIRE(zm.contains("map_geodesic_distortion"));
  const double geodesic = zm["map_geodesic_distortion"].get<double>();
  MESSAGE("geodesic distortion of the winner: " << geodesic);
  // The bent copy keeps geodesics nearly; the floor of two graphs over different samples stays below 0.2.
  CHECK(geodesic >= 0);
  CHECK(geodesic < 0.2);
  CHECK(run.metrics_of("dense_error")["dense_mean_error"].get<double>() < 0.03);
  // Off (the graph's setting), it is not read.
  auto off = run_symmetric(sym.string(), "direct", 2);
  REQUIRE_MESSAGE(off.result.ok, off.result.error);
  CHECK_FALSE(off.metrics_of("zoomout").contains("map_geodesic_distortion"));
  std::filesystem::remove_all(dir);
}

TEST_CASE("export_dense_map: header source,target, one row per source vertex in vertex order") {
  if (testing::skipped_without_spectra()) return;
  const auto dir = temp_dir("export");
  const std::string graph = testing::kSmallPairGraph +
                            "  lap_src:  {type: laplacian, in: {mesh: src.mesh}, params: {eigenpairs: 41}}\n"
                            "  lap_tgt:  {type: laplacian, in: {mesh: tgt.mesh}, params: {eigenpairs: 41}}\n"
                            "  zoomout:  {type: zoomout, in: {hypotheses: match.hypotheses, source: "
                            "lap_src.basis, target: lap_tgt.basis}, params: {k_end: 30, step: 3, fmap_k: 20}}\n"
                            "  export:   {type: export_dense_map, in: {map: zoomout.dense_map}}\n";
  auto run = testing::run_snippet(graph, {}, 0, dir / "run");
  REQUIRE_MESSAGE(run.result.ok, run.result.error);
  std::ifstream in(dir / "run" / "dense_map.csv");
  std::string line;
  std::getline(in, line);
  CHECK(line == "source,target");
  int rows = 0;
  const auto n = run.output<Mesh>("src", "mesh")->surface.n_vertices();
  while (std::getline(in, line)) {
    CHECK(line.rfind(std::to_string(rows) + ",", 0) == 0);
    ++rows;
  }
  CHECK(rows == n);
  std::filesystem::remove_all(dir);
}

TEST_CASE(
    "outward_orientation: a Moebius strip cannot be oriented, its disagreeing edges stay for the load node to report") {
  // A band of 24 x 3 quads, its ends glued with a half twist.
  const int around = 24, across = 4;
  std::vector<Vec3> positions;
  for (int i = 0; i < around; ++i) {
    const double t = 2 * 3.141592653589793 * i / around;
    for (int j = 0; j < across; ++j) {
      const double w = (j / double(across - 1) - 0.5) * 0.6;
      positions.emplace_back((1 + w * std::cos(t / 2)) * std::cos(t), (1 + w * std::cos(t / 2)) * std::sin(t),
                             w * std::sin(t / 2));
    }
  }
  std::vector<Face> faces;
  for (int i = 0; i < around; ++i)
    for (int j = 0; j + 1 < across; ++j) {
      const bool last = i + 1 == around;
      // Across the seam the strip comes back upside down: row j meets row across - 1 - j.
      const int a = i * across + j, b = i * across + j + 1;
      const int c = last ? across - 1 - j : (i + 1) * across + j;
      const int d = last ? across - 2 - j : (i + 1) * across + j + 1;
      faces.push_back({a, c, b});
      faces.push_back({b, c, d});
    }
  outward_orientation::orient(positions, faces);
  const auto topo = mesh_io::analyze(Surface::build(positions, faces));
  CHECK(topo.inconsistent_edges > 0);
  CHECK(topo.components == 1);
}
