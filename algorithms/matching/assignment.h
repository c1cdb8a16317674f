// Linear assignment for discretizing match scores: the exact dense solver (Jonker-Volgenant shortest
// augmenting paths), its front end for sparse candidate lists, and the Leordeanu-Hebert greedy rule.
// All three maximize; callers with costs negate them.
#pragma once

#include <Eigen/Core>

#include <vector>

namespace isoring::assignment {

// One allowed pair: source feature `row` may be matched to target feature `col`, worth `weight`.
struct Candidate {
  int row;
  int col;
  double weight;
};

struct Result {
  std::vector<int> row_to_col;  // one entry per row: the assigned column, or -1
  double total = 0.0;           // sum of the weights of the assigned pairs
};

// Rectangular assignment maximizing the sum of weights(i, row_to_col[i]). Each row gets at most one
// column and each column at most one row; the smaller side is fully assigned (every row if rows <= cols,
// every column otherwise). O(min^2 * max) time. Throws std::invalid_argument on NaN or infinite weights.
// An empty matrix gives rows entries of -1 and a total of 0.
Result solve_max(const Eigen::MatrixXd& weights);

// Maximum-weight matching in the bipartite graph of the listed pairs: it maximizes the sum of weights over
// the assigned pairs, each of which must be listed. Rows and columns may stay unassigned, and pairs with
// weight <= 0 are never reported as assigned (they cannot raise the total). A pair listed twice counts with
// its larger weight. Solved exactly by solve_max on a dense problem over the rows and columns that have a
// positive candidate, with weight 0 for unlisted pairs; memory is O(those rows * those columns).
// Throws std::invalid_argument on negative sizes, out-of-range indices and non-finite weights.
Result solve_max_sparse(int rows, int cols, const std::vector<Candidate>& entries);

// Leordeanu-Hebert (2005) discretization: repeatedly accept the remaining candidate with the largest weight,
// stop once that weight is <= 0, and drop every candidate sharing its row or column. Ties go to the lower
// index in entries, so the result is deterministic. A 1/2-approximation of solve_max_sparse.
// Same argument checks as solve_max_sparse.
Result greedy(int rows, int cols, const std::vector<Candidate>& entries);

}  // namespace isoring::assignment
