#include "algorithms/matching/assignment.h"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>
#include <numeric>
#include <stdexcept>
#include <string>

namespace isoring::assignment {

namespace {

// Shortest augmenting path form of Jonker-Volgenant, as laid out by Crouse (2016, IEEE TAES 52(4)):
// each free row is assigned by a Dijkstra search over reduced costs to the nearest free column, then the
// dual potentials u, v are updated so reduced costs stay non-negative. `cost` is nr x nc row-major with
// nr <= nc; returns the column of every row in a minimum-cost assignment. O(nr^2 nc).
std::vector<int> min_cost_assignment(const std::vector<double>& cost, int nr, int nc) {
  const double inf = std::numeric_limits<double>::infinity();
  std::vector<double> u(nr, 0.0), v(nc, 0.0), dist(nc);
  std::vector<int> path(nc, -1), col4row(nr, -1), row4col(nc, -1), remaining(nc);
  std::vector<char> row_visited(nr), col_visited(nc);

  for (int cur = 0; cur < nr; ++cur) {
    std::fill(dist.begin(), dist.end(), inf);
    std::fill(row_visited.begin(), row_visited.end(), 0);
    std::fill(col_visited.begin(), col_visited.end(), 0);
    // Reversed order only fixes tie-breaking; any order is correct.
    for (int k = 0; k < nc; ++k) remaining[k] = nc - 1 - k;
    int n_remaining = nc;
    double min_val = 0.0;
    int i = cur;
    int sink = -1;
    while (sink < 0) {
      row_visited[i] = 1;
      const double* ci = cost.data() + static_cast<std::size_t>(i) * nc;
      const double base = min_val - u[i];
      int best = -1;
      double lowest = inf;
      for (int k = 0; k < n_remaining; ++k) {
        const int j = remaining[k];
        const double r = base + ci[j] - v[j];
        if (r < dist[j]) {
          path[j] = i;
          dist[j] = r;
        }
        // On ties prefer a free column: it ends the search sooner.
        if (dist[j] < lowest || (dist[j] == lowest && row4col[j] < 0)) {
          lowest = dist[j];
          best = k;
        }
      }
      // Only reachable when the reduced costs overflowed (weights near the double range).
      if (best < 0 || !std::isfinite(lowest)) throw std::overflow_error("assignment::solve_max: weights too large");
      min_val = lowest;
      const int j = remaining[best];
      col_visited[j] = 1;
      remaining[best] = remaining[--n_remaining];
      if (row4col[j] < 0) {
        sink = j;
      } else {
        i = row4col[j];
      }
    }

    u[cur] += min_val;
    for (int r = 0; r < nr; ++r) {
      if (row_visited[r] && r != cur) u[r] += min_val - dist[col4row[r]];
    }
    for (int j = 0; j < nc; ++j) {
      if (col_visited[j]) v[j] -= min_val - dist[j];
    }
    // Flip the alternating path back from the sink to cur.
    for (int j = sink;;) {
      const int r = path[j];
      row4col[j] = r;
      std::swap(col4row[r], j);
      if (r == cur) break;
    }
  }
  return col4row;
}

void check_entries(const char* who, int rows, int cols, const std::vector<Candidate>& entries) {
  if (rows < 0 || cols < 0) throw std::invalid_argument(std::string(who) + ": negative problem size");
  for (std::size_t k = 0; k < entries.size(); ++k) {
    const Candidate& c = entries[k];
    if (c.row < 0 || c.row >= rows || c.col < 0 || c.col >= cols) {
      throw std::invalid_argument(std::string(who) + ": candidate " + std::to_string(k) + " (" + std::to_string(c.row) +
                                  ", " + std::to_string(c.col) + ") is outside " + std::to_string(rows) + " x " +
                                  std::to_string(cols));
    }
    if (!std::isfinite(c.weight)) {
      throw std::invalid_argument(std::string(who) + ": candidate " + std::to_string(k) + " has a non-finite weight");
    }
  }
}

}  // namespace

Result solve_max(const Eigen::MatrixXd& weights) {
  const int rows = static_cast<int>(weights.rows());
  const int cols = static_cast<int>(weights.cols());
  for (int j = 0; j < cols; ++j) {
    for (int i = 0; i < rows; ++i) {
      if (!std::isfinite(weights(i, j))) {
        throw std::invalid_argument("assignment::solve_max: weight (" + std::to_string(i) + ", " + std::to_string(j) +
                                    ") is " + (std::isnan(weights(i, j)) ? "NaN" : "infinite"));
      }
    }
  }
  Result result;
  result.row_to_col.assign(rows, -1);
  if (rows == 0 || cols == 0) return result;

  // The solver wants the short side as rows; a row-major copy keeps its inner loop contiguous.
  const bool transposed = rows > cols;
  const int nr = transposed ? cols : rows;
  const int nc = transposed ? rows : cols;
  std::vector<double> cost(static_cast<std::size_t>(nr) * nc);
  for (int i = 0; i < nr; ++i) {
    double* ci = cost.data() + static_cast<std::size_t>(i) * nc;
    for (int j = 0; j < nc; ++j) ci[j] = -(transposed ? weights(j, i) : weights(i, j));
  }
  const std::vector<int> assigned = min_cost_assignment(cost, nr, nc);
  for (int i = 0; i < nr; ++i) {
    if (transposed) {
      result.row_to_col[assigned[i]] = i;
    } else {
      result.row_to_col[i] = assigned[i];
    }
  }
  for (int i = 0; i < rows; ++i) {
    if (result.row_to_col[i] >= 0) result.total += weights(i, result.row_to_col[i]);
  }
  return result;
}

Result solve_max_sparse(int rows, int cols, const std::vector<Candidate>& entries) {
  check_entries("assignment::solve_max_sparse", rows, cols, entries);
  Result result;
  result.row_to_col.assign(rows, -1);

  // Only rows and columns with a positive candidate can contribute, so the dense problem is built over them.
  std::vector<int> row_slot(rows, -1), col_slot(cols, -1), slot_row, slot_col;
  for (const Candidate& c : entries) {
    if (c.weight <= 0.0) continue;
    if (row_slot[c.row] < 0) {
      row_slot[c.row] = static_cast<int>(slot_row.size());
      slot_row.push_back(c.row);
    }
    if (col_slot[c.col] < 0) {
      col_slot[c.col] = static_cast<int>(slot_col.size());
      slot_col.push_back(c.col);
    }
  }
  if (slot_row.empty()) return result;

  // Unlisted pairs get weight 0, so choosing one adds nothing and it is dropped below. With all weights
  // >= 0 any partial matching extends to a full one without losing weight, hence the dense optimum equals
  // the optimum over matchings of listed positive pairs.
  const auto n_rows = static_cast<Eigen::Index>(slot_row.size());
  const auto n_cols = static_cast<Eigen::Index>(slot_col.size());
  Eigen::MatrixXd dense = Eigen::MatrixXd::Zero(n_rows, n_cols);
  for (const Candidate& c : entries) {
    if (c.weight <= 0.0) continue;
    double& w = dense(row_slot[c.row], col_slot[c.col]);
    w = std::max(w, c.weight);
  }
  const Result compact = solve_max(dense);
  for (Eigen::Index r = 0; r < n_rows; ++r) {
    const int s = compact.row_to_col[r];
    if (s < 0 || dense(r, s) <= 0.0) continue;
    result.row_to_col[slot_row[r]] = slot_col[s];
    result.total += dense(r, s);
  }
  return result;
}

Result greedy(int rows, int cols, const std::vector<Candidate>& entries) {
  check_entries("assignment::greedy", rows, cols, entries);
  Result result;
  result.row_to_col.assign(rows, -1);

  // Sorting once and skipping conflicts is the same as repeatedly taking the maximum and deleting its row
  // and column; the stable sort keeps the lower index first among equal weights.
  std::vector<int> order(entries.size());
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&](int a, int b) { return entries[a].weight > entries[b].weight; });
  std::vector<char> col_used(cols, 0);
  for (const int k : order) {
    const Candidate& c = entries[k];
    if (c.weight <= 0.0) break;
    if (result.row_to_col[c.row] >= 0 || col_used[c.col]) continue;
    result.row_to_col[c.row] = c.col;
    col_used[c.col] = 1;
    result.total += c.weight;
  }
  return result;
}

}  // namespace isoring::assignment
