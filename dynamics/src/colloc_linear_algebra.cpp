#include "colloc_linear_algebra.hpp"

#include <cmath>
#include <stdexcept>
#include <utility>

namespace wingrock::dynamics::collocation {

bool IntervalCondensation::factor(const Eigen::MatrixXd& rows, int left, int interior) {
  const int r = static_cast<int>(rows.rows()), c = static_cast<int>(rows.cols());
  if (left < 0 || interior < 0 || left + interior > c || interior >= r)
    throw std::invalid_argument("IntervalCondensation: inconsistent block sizes");
  b_ = left;
  k_ = interior;
  const int k = k_, nb = c - k_;
  // Working copy with the interior columns first: [interior | left | right], so that U, K_top and the
  // condensed rows are contiguous column blocks.
  work_.resize(r, c);
  work_.leftCols(k) = rows.middleCols(left, k);
  work_.middleCols(k, left) = rows.leftCols(left);
  work_.rightCols(c - left - k) = rows.rightCols(c - left - k);
  pivots_.resize(k);
  double* w = work_.data();
  auto at = [w, r](int i, int j) -> double& { return w[static_cast<std::ptrdiff_t>(j) * r + i]; };
  for (int s = 0; s < k; ++s) {
    int pivot = s;
    double largest = std::abs(at(s, s));
    for (int i = s + 1; i < r; ++i)
      if (std::abs(at(i, s)) > largest) largest = std::abs(at(i, s)), pivot = i;
    if (!(largest > 0.0)) return false;
    pivots_[s] = pivot;
    // Rows swap right of the multiplier columns 0..s-1, which stay where they were computed so that
    // apply() replays swaps and eliminations interleaved.
    if (pivot != s)
      for (int j = s; j < c; ++j) std::swap(at(s, j), at(pivot, j));
    const double inverse = 1.0 / at(s, s);
    double* __restrict multipliers = &at(0, s);
    for (int i = s + 1; i < r; ++i) multipliers[i] *= inverse;
    for (int j = s + 1; j < c; ++j) {
      double* __restrict column = &at(0, j);  // distinct from the multiplier column
      const double pivot_row = column[s];
      for (int i = s + 1; i < r; ++i) column[i] -= multipliers[i] * pivot_row;
    }
  }
  condensed_ = work_.bottomRightCorner(r - k, nb);
  // elimination = U^{-1} K_top by column-oriented back substitution.
  elimination_ = work_.topRightCorner(k, nb);
  for (int q = 0; q < nb; ++q) {
    double* __restrict x = &elimination_(0, q);
    for (int s = k - 1; s >= 0; --s) {
      const double xs = x[s] / at(s, s);
      x[s] = xs;
      const double* __restrict u = &at(0, s);
      for (int i = 0; i < s; ++i) x[i] -= u[i] * xs;
    }
  }
  return true;
}

void IntervalCondensation::apply(double* t) const {
  const int r = static_cast<int>(work_.rows());
  const double* w = work_.data();
  for (int s = 0; s < k_; ++s) {
    if (pivots_[s] != s) std::swap(t[s], t[pivots_[s]]);
    const double ts = t[s];
    if (ts == 0.0) continue;
    const double* multipliers = w + static_cast<std::ptrdiff_t>(s) * r;
    for (int i = s + 1; i < r; ++i) t[i] -= multipliers[i] * ts;
  }
  for (int s = k_ - 1; s >= 0; --s) {
    const double* u = w + static_cast<std::ptrdiff_t>(s) * r;
    const double ts = t[s] / u[s];
    t[s] = ts;
    for (int i = 0; i < s; ++i) t[i] -= u[i] * ts;
  }
}

bool PeriodicChainLU::factor(const std::vector<Eigen::MatrixXd>& interval_rows, const Eigen::MatrixXd& border) {
  intervals_ = static_cast<int>(interval_rows.size());
  if (intervals_ < 1) throw std::invalid_argument("PeriodicChainLU: no intervals");
  n_ = static_cast<int>(interval_rows[0].rows());
  q_ = static_cast<int>(border.rows());
  const int n = n_, q = q_, N = intervals_;
  if (border.cols() != (N + 1) * n + q) throw std::invalid_argument("PeriodicChainLU: border has the wrong width");
  for (const Eigen::MatrixXd& rows : interval_rows)
    if (rows.rows() != n || rows.cols() != 2 * n + q)
      throw std::invalid_argument("PeriodicChainLU: interval rows must be n x (2n + q)");
  border_work_ = border;
  steps_.resize(N);
  border_columns_.resize(N);
  // Running relation [v_0 | v_j | p] = right side, starting with interval 0.
  running_rows_ = interval_rows[0];
  stacked_rows_.setZero(2 * n, 3 * n + q);
  for (int j = 1; j < N; ++j) {
    stacked_rows_.topLeftCorner(n, 2 * n) = running_rows_.leftCols(2 * n);
    stacked_rows_.block(0, 2 * n, n, n).setZero();
    stacked_rows_.block(0, 3 * n, n, q) = running_rows_.rightCols(q);
    stacked_rows_.block(n, 0, n, n).setZero();
    stacked_rows_.block(n, n, n, 2 * n + q) = interval_rows[j];
    if (!steps_[j].factor(stacked_rows_, n, n)) return false;
    running_rows_ = steps_[j].condensed_rows();  // on [v_0 | v_{j+1} | p]
    // v_j = y_j - X_j [v_0; v_{j+1}; p] substituted into the border rows.
    const Eigen::MatrixXd& x = steps_[j].elimination();
    border_columns_[j] = border_work_.middleCols(j * n, n);
    const Eigen::MatrixXd& d = border_columns_[j];
    border_work_.middleCols(0, n).noalias() -= d * x.leftCols(n);
    border_work_.middleCols((j + 1) * n, n).noalias() -= d * x.middleCols(n, n);
    border_work_.rightCols(q).noalias() -= d * x.rightCols(q);
  }
  const int f = 2 * n + q;
  final_.setZero(f, f);
  final_.topRows(n) = running_rows_;
  final_.block(n, 0, n, n).setIdentity();
  final_.block(n, n, n, n) = -Eigen::MatrixXd::Identity(n, n);
  final_.block(2 * n, 0, q, n) = border_work_.leftCols(n);
  final_.block(2 * n, n, q, n) = border_work_.middleCols(N * n, n);
  final_.block(2 * n, 2 * n, q, q) = border_work_.rightCols(q);
  if (!final_.allFinite()) return false;
  final_lu_.compute(final_);
  return final_lu_.isInvertible();
}

void PeriodicChainLU::solve(const Eigen::VectorXd& rhs, Eigen::VectorXd& x) const {
  const int n = n_, q = q_, N = intervals_;
  const int f = 2 * n + q;
  if (rhs.size() != N * n + n + q) throw std::invalid_argument("PeriodicChainLU: right side has the wrong size");
  eliminated_.resize(n, N);
  stacked_.resize(2 * n);
  final_rhs_.resize(f);
  auto border_rhs = final_rhs_.tail(q);
  border_rhs = rhs.tail(q);
  stacked_.head(n) = rhs.head(n);
  for (int j = 1; j < N; ++j) {
    stacked_.tail(n) = rhs.segment(j * n, n);
    steps_[j].apply(stacked_.data());
    eliminated_.col(j) = stacked_.head(n);
    border_rhs.noalias() -= border_columns_[j] * stacked_.head(n);
    stacked_.head(n) = stacked_.tail(n);
  }
  final_rhs_.head(n) = stacked_.head(n);
  final_rhs_.segment(n, n) = rhs.segment(N * n, n);
  final_x_ = final_lu_.solve(final_rhs_);
  x.resize(rhs.size());
  x.head(n) = final_x_.head(n);
  x.segment(N * n, n) = final_x_.segment(n, n);
  x.tail(q) = final_x_.tail(q);
  boundary_.resize(2 * n + q);
  boundary_.head(n) = final_x_.head(n);
  boundary_.tail(q) = final_x_.tail(q);
  for (int j = N - 1; j >= 1; --j) {
    boundary_.segment(n, n) = x.segment((j + 1) * n, n);
    x.segment(j * n, n) = eliminated_.col(j);
    x.segment(j * n, n).noalias() -= steps_[j].elimination() * boundary_;
  }
}

}  // namespace wingrock::dynamics::collocation
