#pragma once
// Dense kernels for the Newton systems of periodic collocation (AUTO-07p's structure, solved as AUTO
// does by Gaussian elimination with row pivoting restricted to small blocks, not by a general sparse LU):
//  - IntervalCondensation: elimination of the interior nodes of one collocation interval;
//  - PeriodicChainLU: the condensed system, a periodic block-bidiagonal chain with a dense border.
// Storage is sized once per shape and reused: no allocation in factor() or solve() once warm.

#include <vector>

#include <Eigen/Core>
#include <Eigen/LU>

namespace wingrock::dynamics::collocation {

// Rows of one interval: E (r x c) with columns [left (b) | interior (k) | right (c - b - k)], r > k.
// factor() eliminates the interior columns by Gaussian elimination with partial pivoting over all r
// rows; the last r - k rows are then free of the interior unknowns (the condensed equations) and the
// first k rows give interior = U^{-1} (t_top - K_top boundary), boundary = [left; right] unknowns.
class IntervalCondensation {
 public:
  // Returns false when a pivot is exactly zero (the interior block is singular).
  bool factor(const Eigen::MatrixXd& rows, int left, int interior);

  int interior() const { return k_; }
  int boundary() const { return static_cast<int>(work_.cols()) - k_; }
  int condensed() const { return static_cast<int>(work_.rows()) - k_; }
  // Condensed equations on the boundary unknowns [left; right]: condensed() x boundary().
  const Eigen::MatrixXd& condensed_rows() const { return condensed_; }
  // U^{-1} K_top: interior() x boundary().
  const Eigen::MatrixXd& elimination() const { return elimination_; }

  // In place on t (rows() entries): applies the row operations of factor(); then t's first interior()
  // entries are replaced by U^{-1} t_top and its last condensed() entries are the condensed right side.
  void apply(double* t) const;

 private:
  Eigen::MatrixXd work_;  // eliminated rows, columns [interior | left | right]; multipliers below U
  Eigen::MatrixXd condensed_, elimination_;
  std::vector<int> pivots_;
  int b_ = 0, k_ = 0;
};

// Solves, for v_0..v_N in R^n and p in R^q,
//   A_j v_j + B_j v_{j+1} + C_j p = r_j   (j = 0..N-1, n rows each; interval_rows[j] = [A_j B_j C_j]),
//   v_0 - v_N = r_per                     (n rows),
//   sum_j D_j v_j + E p = r_border        (q rows; border = [D_0 .. D_N  E], q x ((N+1) n + q)),
// unknowns and right sides ordered [v_0..v_N, p] and [r_0..r_{N-1}, r_per, r_border]. v_1..v_{N-1}
// are eliminated in turn, each with partial pivoting over the 2n rows that hold it (the running
// relation in v_0, v_j, p and interval j); the border rows are updated, never pivots. The last
// 2n + q equations in v_0, v_N, p are solved by full-pivoting LU.
class PeriodicChainLU {
 public:
  // Returns false on an exactly zero pivot in the chain or a singular final system.
  bool factor(const std::vector<Eigen::MatrixXd>& interval_rows, const Eigen::MatrixXd& border);
  // x = J^{-1} rhs; x must not alias rhs.
  void solve(const Eigen::VectorXd& rhs, Eigen::VectorXd& x) const;

 private:
  int n_ = 0, q_ = 0, intervals_ = 0;
  // Step j (1..N-1): the 2n rows [running relation; interval j] on [v_0 | v_j | v_{j+1} | p] with the
  // v_j columns eliminated; condensed rows = the next running relation. D~_j: the border's v_j
  // columns when v_j is eliminated (q x n).
  std::vector<IntervalCondensation> steps_;
  std::vector<Eigen::MatrixXd> border_columns_;
  Eigen::MatrixXd border_work_;  // q x ((N+1) n + q)
  Eigen::MatrixXd stacked_rows_, running_rows_;
  Eigen::MatrixXd final_;        // (2n + q) square on [v_0 | v_N | p]
  Eigen::FullPivLU<Eigen::MatrixXd> final_lu_;
  mutable Eigen::MatrixXd eliminated_;  // n x N: U_j^{-1} t_top of step j
  mutable Eigen::VectorXd stacked_, final_rhs_, final_x_, boundary_;
};

}  // namespace wingrock::dynamics::collocation
