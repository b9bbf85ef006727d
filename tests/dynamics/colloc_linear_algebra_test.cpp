// The dense kernels of the collocation Newton systems against Eigen's dense LU of the same matrices.
#include "../dynamics/src/colloc_linear_algebra.hpp"

#include <gtest/gtest.h>

#include <random>

#include <Eigen/LU>

namespace {

using namespace wingrock::dynamics::collocation;
using Eigen::MatrixXd;
using Eigen::VectorXd;

MatrixXd random_matrix(int r, int c, std::mt19937& rng) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  MatrixXd m(r, c);
  for (int j = 0; j < c; ++j)
    for (int i = 0; i < r; ++i) m(i, j) = u(rng);
  return m;
}

// Interior unknowns of a square system [E; G] x = [t; s] with E the interval rows: condensation of E's
// interior columns must give the same solution as a dense LU of the whole system.
TEST(IntervalCondensation, MatchesDenseSolve) {
  std::mt19937 rng(7);
  const int left = 2, interior = 6, right = 4, rows = 8;  // n = 2, m = 4, two border unknowns
  const int cols = left + interior + right;
  const MatrixXd e = random_matrix(rows, cols, rng);
  const MatrixXd g = random_matrix(cols - rows, cols, rng);  // closes the system
  MatrixXd full(cols, cols);
  full << e, g;
  const VectorXd rhs = random_matrix(cols, 1, rng);
  const VectorXd exact = full.fullPivLu().solve(rhs);

  IntervalCondensation c;
  ASSERT_TRUE(c.factor(e, left, interior));
  VectorXd t = rhs.head(rows);
  c.apply(t.data());
  // Boundary unknowns from the condensed rows and G (G's interior part eliminated through X).
  const MatrixXd& x = c.elimination();
  MatrixXd gb(g.rows(), left + right);
  gb << g.leftCols(left), g.rightCols(right);
  gb -= g.middleCols(left, interior) * x;
  MatrixXd reduced(left + right, left + right);
  reduced << c.condensed_rows(), gb;
  VectorXd reduced_rhs(left + right);
  reduced_rhs << t.tail(rows - interior), rhs.tail(cols - rows) - g.middleCols(left, interior) * t.head(interior);
  const VectorXd boundary = reduced.fullPivLu().solve(reduced_rhs);
  const VectorXd inner = t.head(interior) - x * boundary;
  // Tolerance 1e-10: both are backward-stable eliminations of a well-conditioned random 12 x 12 system.
  EXPECT_LT((boundary.head(left) - exact.head(left)).lpNorm<Eigen::Infinity>(), 1e-10);
  EXPECT_LT((inner - exact.segment(left, interior)).lpNorm<Eigen::Infinity>(), 1e-10);
  EXPECT_LT((boundary.tail(right) - exact.tail(right)).lpNorm<Eigen::Infinity>(), 1e-10);
}

TEST(IntervalCondensation, ReportsSingularInterior) {
  MatrixXd e = MatrixXd::Ones(4, 5);
  e.col(1).setZero();
  IntervalCondensation c;
  EXPECT_FALSE(c.factor(e, 1, 2));
}

// The periodic bordered chain assembled densely (rows ordered as in the class contract) against a dense LU.
TEST(PeriodicChainLU, MatchesDenseSolve) {
  std::mt19937 rng(11);
  for (const int intervals : {1, 2, 7, 50}) {
    const int n = 3, q = 2;
    const int size = (intervals + 1) * n + q;
    std::vector<MatrixXd> rows(intervals);
    MatrixXd dense = MatrixXd::Zero(size, size);
    for (int j = 0; j < intervals; ++j) {
      rows[j] = random_matrix(n, 2 * n + q, rng);
      rows[j].middleCols(n, n) += 3.0 * MatrixXd::Identity(n, n);  // transfer-like, as collocation gives
      dense.block(j * n, j * n, n, 2 * n) = rows[j].leftCols(2 * n);
      dense.block(j * n, size - q, n, q) = rows[j].rightCols(q);
    }
    dense.block(intervals * n, 0, n, n).setIdentity();
    dense.block(intervals * n, intervals * n, n, n) = -MatrixXd::Identity(n, n);
    const MatrixXd border = random_matrix(q, size, rng);
    dense.bottomRows(q) = border;
    const VectorXd rhs = random_matrix(size, 1, rng);
    const VectorXd exact = dense.fullPivLu().solve(rhs);

    PeriodicChainLU lu;
    ASSERT_TRUE(lu.factor(rows, border));
    VectorXd x;
    lu.solve(rhs, x);
    // Relative to the solution size, 1e-9: dense LU and the structured elimination are both stable
    // here (condition numbers of these systems are ~1e2-1e4).
    EXPECT_LT((x - exact).lpNorm<Eigen::Infinity>(), 1e-9 * (1.0 + exact.lpNorm<Eigen::Infinity>()))
        << "intervals " << intervals;
    // Residual of the structured solution in the dense system.
    EXPECT_LT((dense * x - rhs).lpNorm<Eigen::Infinity>(), 1e-10) << "intervals " << intervals;
  }
}

}  // namespace
