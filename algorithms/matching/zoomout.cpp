#include "algorithms/matching/zoomout.h"

#include "algorithms/geometry/kd_tree.h"
#include "algorithms/geometry/sampling.h"
#include "algorithms/spectral/commuting_normal.h"
#include "algorithms/spectral/procrustes.h"

#include <Eigen/Cholesky>
#include <Eigen/QR>
#include <oneapi/tbb/parallel_for.h>
#include <oneapi/tbb/task_group.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace isoring::zoomout {

namespace {

// The winner among a result's runs: the lowest score of the admissible ones (of all when none is), the
// first of equals; a run whose score is not finite never wins. Returns the run count when none can.
size_t best_run(const Result& r) {
  size_t best = r.start_scores.size();
  double best_score = std::numeric_limits<double>::infinity();
  for (size_t i = 0; i < r.start_scores.size(); ++i)
    if ((r.start_admissible[i] || !r.admissible_found) && r.start_scores[i] < best_score) {
      best = i;
      best_score = r.start_scores[i];
    }
  return best;
}

// Makes run `i` the result's winner: its score, fit, start, map of the samples and C.
void crown(Result& r, size_t i) {
  r.score = r.start_scores[i];
  r.residual = r.start_residuals[i];
  r.winning_start = r.start_first[i];
  r.winning_hypothesis = r.start_hypothesis[i];
  r.map = r.start_maps[i];
  r.sample_targets = r.start_sample_targets[i];
  const auto k = r.map.cols();
  r.orthogonality =
      (r.map.transpose() * r.map - Eigen::MatrixXd::Identity(k, k)).norm() / std::sqrt(static_cast<double>(k));
}

Eigen::MatrixXd rows_of(const Eigen::MatrixXd& m, const std::vector<int>& rows, int k) {
  Eigen::MatrixXd out(static_cast<Eigen::Index>(rows.size()), k);
  for (size_t i = 0; i < rows.size(); ++i) out.row(static_cast<Eigen::Index>(i)) = m.row(rows[i]).head(k);
  return out;
}

using Design = Eigen::ColPivHouseholderQR<Eigen::MatrixXd>;

// The nearest orthogonal matrix (Procrustes, procrustes.h) when asked, else c itself.
Eigen::MatrixXd orthogonalised(Eigen::MatrixXd c, bool orthogonal) {
  if (!orthogonal) return c;
  return procrustes::nearest_orthogonal(c);
}

// C from a factored design matrix and the target rows, orthogonalised when asked.
Eigen::MatrixXd fitted(const Design& design, const Eigen::MatrixXd& target_rows, bool orthogonal) {
  return orthogonalised(design.solve(target_rows), orthogonal);
}

// C fitted to pairs (s_i, t_i) in the first k basis functions: PhiS(s_i) C ~ PhiT(t_i). The source rows
// are the design matrix, so an even sample of the source keeps it well conditioned whatever the map does.
Eigen::MatrixXd fit_map(const Eigen::MatrixXd& phi_s, const Eigen::MatrixXd& phi_t, const std::vector<int>& s,
                        const std::vector<int>& t, int k, bool orthogonal) {
  return fitted(Design(rows_of(phi_s, s, k)), rows_of(phi_t, t, k), orthogonal);
}

void check_vertices(const std::vector<int>& v, Eigen::Index n, const char* what) {
  for (int x : v)
    if (x < 0 || x >= n)
      throw std::invalid_argument(std::string("zoomout: ") + what + " vertex " + std::to_string(x) + " out of range");
}

std::vector<int> sources_of(const std::vector<VertexPair>& pairs) {
  std::vector<int> s;
  for (const VertexPair& p : pairs) s.push_back(p.source);
  return s;
}

std::vector<int> targets_of(const std::vector<VertexPair>& pairs) {
  std::vector<int> t;
  for (const VertexPair& p : pairs) t.push_back(p.target);
  return t;
}

double mean_residual(const Eigen::MatrixXd& moved, const Eigen::MatrixXd& sites, const std::vector<int>& nearest) {
  double sum = 0;
  for (size_t j = 0; j < nearest.size(); ++j)
    sum += (sites.row(nearest[j]) - moved.row(static_cast<Eigen::Index>(j))).norm();
  return nearest.empty() ? 0.0 : sum / static_cast<double>(nearest.size());
}

}  // namespace

std::vector<int> schedule(int first, const Options& o) {
  if (first < 1 || o.k_end < first || o.step < 1)
    throw std::invalid_argument("zoomout: need 1 <= k_start <= k_end and step >= 1");
  std::vector<int> ks;
  for (int k = first; k < o.k_end; k += o.step) ks.push_back(k);
  ks.push_back(o.k_end);
  return ks;
}

int first_basis_size(const Options& o, int start) { return o.k_start + 2 * start; }

std::vector<int> nearest_rows(const Eigen::MatrixXd& points, const Eigen::MatrixXd& sites) {
  if (points.cols() != sites.cols()) throw std::invalid_argument("zoomout: points and sites differ in dimension");
  if (sites.rows() == 0 && points.rows() > 0) throw std::invalid_argument("zoomout: no sites to be nearest to");
  std::vector<int> nearest(static_cast<size_t>(points.rows()), -1);
  if (points.rows() == 0) return nearest;
  // |p - s|^2 = |s|^2 - 2 p.s + |p|^2; the last term does not change the argmin. The products are made
  // in single precision (twice the throughput), and every site within the single-precision error bound
  // of the best is then measured again in double: the answer is the double-precision argmin.
  // |s|^2 rides in the product as one more coordinate, (s, |s|^2) . (-2 p, 1), so that each block's
  // values come out of one matrix product with no pass of their own.
  const Eigen::Index dims = sites.cols();
  const Eigen::VectorXd site_norms = sites.rowwise().squaredNorm();
  Eigen::MatrixXf sites_f(sites.rows(), dims + 1);
  sites_f.leftCols(dims) = sites.cast<float>();
  sites_f.col(dims) = site_norms.cast<float>();
  const double largest_site = std::sqrt(site_norms.maxCoeff());
  // |fl(v) - v| <= (k + 8) u (2 |p| |s| + |s|^2) for v = |s|^2 - 2 p.s in single precision (u = 2^-24);
  // twice that either side of the best keeps every site that could beat it, with a factor 2 to spare.
  const double bound_per_scale = 4.0 * static_cast<double>(dims + 8) * std::ldexp(1.0, -24);
  // Rows per product: a block of products stays in a few MiB whatever the number of sites.
  const Eigen::Index block_rows =
      std::clamp<Eigen::Index>((Eigen::Index{1} << 20) / std::max<Eigen::Index>(sites.rows(), 1), 8, 256);
  const Eigen::Index blocks = (points.rows() + block_rows - 1) / block_rows;
  // Its own task group: when this runs inside one of refine's parallel runs and another run throws (a
  // stop), the cancellation would otherwise skip blocks here and leave -1 in `nearest`.
  tbb::task_group_context own(tbb::task_group_context::isolated);
  tbb::parallel_for(
      Eigen::Index{0}, blocks,
      [&](Eigen::Index b) {
        const Eigen::Index first = b * block_rows, rows = std::min(block_rows, points.rows() - first);
        // Sites x points, so that each point's products are one contiguous column for the scan.
        Eigen::MatrixXf query(dims + 1, rows);
        query.topRows(dims) = (-2.0 * points.middleRows(first, rows)).cast<float>().transpose();
        query.row(dims).setOnes();
        Eigen::MatrixXf values(sites.rows(), rows);
        values.noalias() = sites_f * query;
        std::vector<Eigen::Index> close;
        for (Eigen::Index r = 0; r < rows; ++r) {
          const auto column = values.col(r);
          const float best_f = column.minCoeff();  // vectorised; an index alongside would not be
          const auto point = points.row(first + r);
          const double norm = point.norm();
          const double slack = bound_per_scale * (2.0 * norm * largest_site + largest_site * largest_site);
          const double within = static_cast<double>(best_f) + slack;
          // The largest float at most `within`: for a float x, x > within_f exactly when x > within.
          float within_f = static_cast<float>(within);
          if (static_cast<double>(within_f) > within)
            within_f = std::nextafter(within_f, -std::numeric_limits<float>::infinity());
          const float* col = column.data();
          // Nearly always the best is the only site within the bound (one vectorised count tells): it is
          // then the double-precision argmin too, found by chunks of 16 that all lie above the bound.
          if (std::isfinite(within) && (column.array() > within_f).count() + 1 == sites.rows()) {
            constexpr Eigen::Index kChunk = 16;
            Eigen::Index j = 0;
            while (j + kChunk <= sites.rows() && (column.segment(j, kChunk).array() > within_f).all()) j += kChunk;
            while (col[j] > within_f) ++j;
            nearest[static_cast<size_t>(first + r)] = static_cast<int>(j);
            continue;
          }
          close.clear();
          // Not above, rather than at most: a product that overflowed single precision (NaN) is measured
          // again too, and so is every site when the best itself did (coordinates beyond 1e19).
          for (Eigen::Index j = 0; j < sites.rows(); ++j)
            if (!(static_cast<double>(col[j]) > within)) close.push_back(j);
          Eigen::Index best = close.empty() ? 0 : close.front();
          double best_value = std::numeric_limits<double>::infinity();
          for (Eigen::Index j : close) {
            const double value = site_norms[j] - 2.0 * sites.row(j).dot(point);
            if (value < best_value) {
              best_value = value;
              best = j;
            }
          }
          nearest[static_cast<size_t>(first + r)] = static_cast<int>(best);
        }
      },
      own);
  return nearest;
}

std::vector<int> dense_targets(const Eigen::MatrixXd& moved, const Eigen::Ref<const Eigen::MatrixXd>& phi_t,
                               const Surface& source, const Surface& target, const std::vector<int>& guesses) {
  if (moved.rows() != source.n_vertices() || phi_t.rows() != target.n_vertices() || moved.cols() != phi_t.cols() ||
      guesses.size() != static_cast<size_t>(source.n_vertices()))
    throw std::invalid_argument("zoomout: the dense read-out's rows do not match the meshes");
  std::vector<int> sites;  // the target vertices in a face
  std::vector<int> slot(static_cast<size_t>(target.n_vertices()), -1);
  for (int v = 0; v < target.n_vertices(); ++v)
    if (target.vertex_faces.size(v) > 0) {
      slot[static_cast<size_t>(v)] = static_cast<int>(sites.size());
      sites.push_back(v);
    }
  if (sites.empty()) throw std::invalid_argument("zoomout: the target has no vertex in a face");
  std::vector<int> targets;
  if (sites.size() == slot.size()) {
    targets = kd_tree::Index(phi_t).nearest(moved, guesses);
  } else {
    Eigen::MatrixXd site_rows(static_cast<Eigen::Index>(sites.size()), phi_t.cols());
    for (size_t i = 0; i < sites.size(); ++i) site_rows.row(static_cast<Eigen::Index>(i)) = phi_t.row(sites[i]);
    std::vector<int> site_guesses;
    for (int g : guesses) site_guesses.push_back(g < 0 ? -1 : slot[static_cast<size_t>(g)]);
    targets = kd_tree::Index(site_rows).nearest(moved, site_guesses);
    for (int& t : targets) t = sites[static_cast<size_t>(t)];
  }
  const std::vector<int> in_faces = sampling::nearest_in_faces(source);
  for (size_t v = 0; v < targets.size(); ++v)
    if (in_faces[v] >= 0 && in_faces[v] != static_cast<int>(v)) targets[v] = targets[static_cast<size_t>(in_faces[v])];
  return targets;
}

Nearest nearest_both_ways(const Eigen::MatrixXd& points, const Eigen::MatrixXd& sites) {
  return {nearest_rows(points, sites), nearest_rows(sites, points)};
}

Result refine(const Eigen::MatrixXd& phi_s, const Eigen::MatrixXd& phi_t,
              const std::vector<std::vector<VertexPair>>& hypotheses, const std::vector<int>& samples,
              const std::vector<int>& candidates, const std::vector<int>& queries, const Options& options,
              const std::function<void()>& stop, const std::vector<int>& starts) {
  schedule(options.k_start, options);  // checks the sizes
  if (options.starts < 1) throw std::invalid_argument("zoomout: at least one start");
  if (!starts.empty() && starts.size() != hypotheses.size())
    throw std::invalid_argument("zoomout: one number of starts per hypothesis is needed");
  for (int n : starts)
    if (n < 1 || n > options.starts)
      throw std::invalid_argument("zoomout: a hypothesis's starts must be in [1, starts]");
  if (phi_s.cols() < options.k_end || phi_t.cols() < options.k_end)
    throw std::invalid_argument("zoomout: the bases have fewer than k_end = " + std::to_string(options.k_end) +
                                " functions");
  if (hypotheses.empty()) throw std::invalid_argument("zoomout: no map to start from");
  for (const auto& pairs : hypotheses) {
    if (static_cast<int>(pairs.size()) < options.k_start)
      throw std::invalid_argument("zoomout: " + std::to_string(pairs.size()) + " pairs cannot fit a " +
                                  std::to_string(options.k_start) + "-function map (k_start)");
    check_vertices(sources_of(pairs), phi_s.rows(), "pair source");
    check_vertices(targets_of(pairs), phi_t.rows(), "pair target");
  }
  if (static_cast<int>(samples.size()) < options.k_end)
    throw std::invalid_argument("zoomout: " + std::to_string(samples.size()) + " samples cannot fit a " +
                                std::to_string(options.k_end) + "-function map (k_end)");
  if (candidates.empty()) throw std::invalid_argument("zoomout: no candidate target vertices");
  check_vertices(samples, phi_s.rows(), "sample");
  check_vertices(queries, phi_s.rows(), "query");
  check_vertices(candidates, phi_t.rows(), "candidate");

  const int k = options.k_end;
  const Eigen::MatrixXd sample_rows = rows_of(phi_s, samples, k), candidate_rows = rows_of(phi_t, candidates, k);
  // Every run (hypothesis, first basis size) is independent: they run in parallel, and the winner is
  // picked in their order afterwards, so the result does not depend on the scheduling.
  struct Run {
    size_t hypothesis = 0;
    int first = 0;
    Eigen::MatrixXd map;
    double residual = std::numeric_limits<double>::infinity();
    int iterations = 0;
    std::vector<int> sample_targets;
    bool admissible = true;
  };
  std::vector<Run> runs;
  for (size_t h = 0; h < hypotheses.size(); ++h) {
    const int count = starts.empty() ? options.starts : starts[h];
    for (int start = 0; start < count; ++start) {
      const int first = first_basis_size(options, start);
      if (first > k || first > static_cast<int>(hypotheses[h].size())) break;
      Run run;
      run.hypothesis = h;
      run.first = first;
      runs.push_back(std::move(run));
    }
  }
  // Without `bijective` every iteration fits the samples' rows: the same design matrix in every run at a
  // basis size, so each size's factorization is made once, before the runs share it (read-only).
  std::vector<int> sizes;
  if (!options.bijective)
    for (const Run& run : runs) {
      const std::vector<int> ks = schedule(run.first, options);
      sizes.insert(sizes.end(), ks.begin() + 1, ks.end());
    }
  std::sort(sizes.begin(), sizes.end());
  sizes.erase(std::unique(sizes.begin(), sizes.end()), sizes.end());
  std::vector<Design> designs(sizes.size());
  tbb::parallel_for(size_t{0}, sizes.size(), [&](size_t i) { designs[i].compute(sample_rows.leftCols(sizes[i])); });
  // Where a basis size's factors are kept.
  auto slot_of = [&](int k) {
    return static_cast<size_t>(std::lower_bound(sizes.begin(), sizes.end(), k) - sizes.begin());
  };
  // With the orientation term, a fit at a basis size up to max_k solves its normal equations: one
  // Cholesky factor per size and side, shared by the runs as the designs are.
  const Options::OrientationTerm& ot = options.orientation;
  const bool oriented = ot.weight > 0 && ot.source && ot.target && !ot.source->empty() && ot.vote && !options.bijective;
  std::vector<Eigen::LLT<Eigen::MatrixXd>> oriented_normal[2];  // [side: direct, mirrored][size]
  if (oriented) {
    if (!ot.sides.empty() && ot.sides.size() != hypotheses.size())
      throw std::invalid_argument("zoomout: one orientation side per hypothesis is needed");
    if (ot.source->size() != ot.target->size())
      throw std::invalid_argument("zoomout: the source and the target have different numbers of orientation operators");
    for (const auto* ops : {ot.source, ot.target})
      for (const Eigen::MatrixXd& m : *ops)
        if (m.rows() < std::min(ot.max_k, k) || m.cols() != m.rows())
          throw std::invalid_argument("zoomout: an orientation operator is smaller than max_k");
    for (auto& side : oriented_normal) side.resize(sizes.size());
    tbb::parallel_for(size_t{0}, 2 * sizes.size(), [&](size_t job) {
      const size_t i = job / 2;
      const int kk = sizes[i];
      if (kk > ot.max_k) return;
      const int sign = job % 2 == 0 ? 1 : -1;
      const double w = ot.weight * static_cast<double>(samples.size());
      std::vector<commuting_normal::Term> terms;
      for (size_t f = 0; f < ot.source->size(); ++f)
        terms.push_back({w, (*ot.source)[f].topLeftCorner(kk, kk), (*ot.target)[f].topLeftCorner(kk, kk), sign});
      const auto a = sample_rows.leftCols(kk);
      Eigen::MatrixXd normal = Eigen::MatrixXd::Zero(kk * kk, kk * kk);
      commuting_normal::add(normal, a.transpose() * a, Eigen::MatrixXd::Zero(kk, kk), terms);
      oriented_normal[job % 2][i].compute(normal);  // LLT reads the lower triangle
    });
  }
  auto oriented_fit = [&](int kk, int sign, const Eigen::MatrixXd& target_rows) {
    const Eigen::MatrixXd rhs = sample_rows.leftCols(kk).transpose() * target_rows;
    const Eigen::VectorXd x =
        oriented_normal[sign > 0 ? 0 : 1][slot_of(kk)].solve(Eigen::Map<const Eigen::VectorXd>(rhs.data(), rhs.size()));
    return orthogonalised(Eigen::Map<const Eigen::MatrixXd>(x.data(), kk, kk), options.orthogonal);
  };
  auto design_of = [&](int k) -> const Design& { return designs[slot_of(k)]; };
  // The runs advance together, one iteration each per pass. Two runs of the same schedule that reach
  // the same point map at the same pass go on identically from there (each fit depends only on that
  // map and the basis size), so the later one follows the earlier and is not computed again; with
  // follow_agreement below 1, so does one that reaches nearly the same map.
  struct State {
    std::vector<int> ks;
    Eigen::MatrixXd c;
    std::vector<int> from, to;  // the point map the last fit was made to (`from` empty: the samples)
    int leader = -1;            // the run this one follows, once their point maps met
    int side = 0;               // the orientation term's sign, from the first point map (0: not yet)
  };
  std::vector<State> states(runs.size());
  tbb::parallel_for(size_t{0}, runs.size(), [&](size_t r) {
    const std::vector<VertexPair>& pairs = hypotheses[runs[r].hypothesis];
    states[r].ks = schedule(runs[r].first, options);
    states[r].c = fit_map(phi_s, phi_t, sources_of(pairs), targets_of(pairs), states[r].ks.front(), options.orthogonal);
  });
  // Whether two point maps of the samples agree closely enough for one run to follow the other.
  auto agree = [&](const std::vector<int>& a, const std::vector<int>& b) {
    if (a.size() != b.size()) return false;
    if (options.follow_agreement >= 1.0) return a == b;
    const auto needed = static_cast<size_t>(std::ceil(options.follow_agreement * static_cast<double>(a.size())));
    size_t same = 0;
    for (size_t j = 0; j < a.size(); ++j) same += a[j] == b[j];
    return same >= needed;
  };
  std::vector<size_t> active;
  for (size_t r = 0; r < runs.size(); ++r)
    if (states[r].ks.size() > 1) active.push_back(r);
  for (size_t i = 1; !active.empty(); ++i) {
    tbb::parallel_for(size_t{0}, active.size(), [&](size_t a) {
      if (stop) stop();
      Run& run = runs[active[a]];
      State& st = states[active[a]];
      // Map the samples with the current map, then fit the next, larger one to that point map.
      const int ki = st.ks[i - 1];
      const Eigen::MatrixXd moved = sample_rows.leftCols(ki) * st.c;
      st.to.clear();
      if (options.bijective) {
        st.from = samples;
        const Nearest both = nearest_both_ways(moved, candidate_rows.leftCols(ki));
        for (int n : both.of_points) st.to.push_back(candidates[n]);
        for (size_t j = 0; j < both.of_sites.size(); ++j) {
          st.from.push_back(samples[both.of_sites[j]]);
          st.to.push_back(candidates[j]);
        }
        st.c = fit_map(phi_s, phi_t, st.from, st.to, st.ks[i], options.orthogonal);
      } else {
        for (int n : nearest_rows(moved, candidate_rows.leftCols(ki))) st.to.push_back(candidates[n]);
        if (oriented && st.ks[i] <= ot.max_k) {
          if (st.side == 0) {
            const int fixed = ot.sides.empty() ? 0 : ot.sides[run.hypothesis];
            st.side = fixed != 0 ? fixed : ot.vote(st.to) >= 0 ? 1 : -1;
          }
          st.c = oriented_fit(st.ks[i], st.side, rows_of(phi_t, st.to, st.ks[i]));
        } else {
          st.c = fitted(design_of(st.ks[i]), rows_of(phi_t, st.to, st.ks[i]), options.orthogonal);
        }
      }
      ++run.iterations;
    });
    std::vector<size_t> leaders, next;
    for (size_t r : active) {
      State& st = states[r];
      for (size_t l : leaders)
        if (runs[l].first == runs[r].first && states[l].side == st.side && states[l].from == st.from &&
            agree(states[l].to, st.to)) {
          st.leader = static_cast<int>(l);
          break;
        }
      if (st.leader >= 0) continue;
      leaders.push_back(r);
      if (i + 1 < st.ks.size()) next.push_back(r);
    }
    active = std::move(next);
  }
  tbb::parallel_for(size_t{0}, runs.size(), [&](size_t r) {
    if (states[r].leader >= 0) return;
    Run& run = runs[r];
    const Eigen::MatrixXd moved = sample_rows * states[r].c;
    const std::vector<int> nearest = nearest_rows(moved, candidate_rows);
    run.residual = mean_residual(moved, candidate_rows, nearest);
    for (int n : nearest) run.sample_targets.push_back(candidates[n]);
    if (options.admissible) run.admissible = options.admissible(run.sample_targets);
    run.map = std::move(states[r].c);
  });
  // A follower ends where its leader ends (a leader follows no run).
  for (size_t r = 0; r < runs.size(); ++r) {
    if (states[r].leader < 0) continue;
    const Run& lead = runs[static_cast<size_t>(states[r].leader)];
    runs[r].residual = lead.residual;
    runs[r].sample_targets = lead.sample_targets;
    runs[r].admissible = lead.admissible;
    runs[r].map = lead.map;
  }
  Result result;
  result.admissible_found = std::any_of(runs.begin(), runs.end(), [](const Run& r) { return r.admissible; });
  for (Run& run : runs) {
    result.iterations += run.iterations;
    result.start_residuals.push_back(run.residual);
    result.start_hypothesis.push_back(static_cast<int>(run.hypothesis));
    result.start_sample_targets.push_back(run.sample_targets);
    const double score = options.preference ? run.residual - options.preference(run.sample_targets) : run.residual;
    result.start_scores.push_back(score);
    result.start_admissible.push_back(static_cast<char>(run.admissible));
    result.start_first.push_back(run.first);
    result.start_maps.push_back(std::move(run.map));
  }
  if (stop) stop();
  const size_t winner = best_run(result);
  if (winner == runs.size()) throw std::runtime_error("zoomout: no run gave a finite residual (a basis with NaN?)");
  crown(result, winner);
  if (!queries.empty())
    result.targets = kd_tree::Index(phi_t.leftCols(k)).nearest(rows_of(phi_s, queries, k) * result.map);
  return result;
}

bool keep_better(Result& into, Result&& other) {
  const bool better = other.admissible_found && (!into.admissible_found || other.score < into.score);
  if (!better) {
    merge_runs(into, other, false);
    return false;
  }
  merge_runs(other, into, true);
  into = std::move(other);
  return true;
}

void merge_runs(Result& into, const Result& other, bool other_first) {
  into.iterations += other.iterations;
  auto join = [other_first](auto& mine, const auto& theirs) {
    mine.insert(other_first ? mine.begin() : mine.end(), theirs.begin(), theirs.end());
  };
  join(into.start_residuals, other.start_residuals);
  join(into.start_hypothesis, other.start_hypothesis);
  join(into.start_sample_targets, other.start_sample_targets);
  join(into.start_scores, other.start_scores);
  join(into.start_admissible, other.start_admissible);
  join(into.start_first, other.start_first);
  join(into.start_maps, other.start_maps);
}

size_t rerank(Result& result, const std::function<double(const std::vector<int>& sample_targets)>& extra) {
  const size_t n = result.start_scores.size();
  if (n == 0 || result.start_maps.size() != n || result.start_sample_targets.size() != n)
    throw std::invalid_argument("zoomout::rerank: a result with its runs is needed");
  // Runs that ended on the same map (a follower and its leader) are read once.
  std::vector<size_t> first_with(n);
  std::vector<size_t> distinct;
  for (size_t i = 0; i < n; ++i) {
    first_with[i] = i;
    for (size_t j : distinct)
      if (result.start_sample_targets[j] == result.start_sample_targets[i]) {
        first_with[i] = j;
        break;
      }
    if (first_with[i] == i) distinct.push_back(i);
  }
  std::vector<double> added(n, 0);
  tbb::parallel_for(size_t{0}, distinct.size(),
                    [&](size_t d) { added[distinct[d]] = extra(result.start_sample_targets[distinct[d]]); });
  for (size_t i = 0; i < n; ++i) result.start_scores[i] += added[first_with[i]];
  const size_t winner = best_run(result);
  if (winner == n) throw std::invalid_argument("zoomout::rerank: no run has a finite score");
  crown(result, winner);
  return winner;
}

}  // namespace isoring::zoomout
