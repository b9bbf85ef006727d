#pragma once
// Dense linear least squares shared by the Fourier, static-curve and rotary kernels (private).
// Column-pivoted Householder QR: X P = Q R, so (X^T X)^-1 = P R^-1 R^-T P^T without forming X^T X.

#include <cstddef>
#include <string>

#include <Eigen/Dense>

namespace wingrock::identification::detail {

struct LinearLeastSquares {
  Eigen::VectorXd coefficients;
  Eigen::MatrixXd xtx_inverse;  // (X^T X)^-1
  Eigen::VectorXd residuals;    // y - X c
  double ssr = 0.0;
};

// Throws std::invalid_argument("<what>: ...") when X has fewer rows than columns or is rank deficient
// (relative pivot threshold 1e-12 * the largest).
LinearLeastSquares solve_least_squares(const Eigen::MatrixXd& x, const Eigen::VectorXd& y, const std::string& what);

// sigma^2 (X^T X)^-1 with sigma^2 = SSR / (n - p); NaN-filled when n <= p.
Eigen::MatrixXd white_covariance(const LinearLeastSquares& fit, std::size_t rows);

// Newey-West covariance (X^T X)^-1 S (X^T X)^-1 with Bartlett weights over lags 0..max_lag (samples),
// scaled by n / (n - p) as the white one is (small-sample degrees of freedom).
Eigen::MatrixXd newey_west_covariance(const Eigen::MatrixXd& x, const LinearLeastSquares& fit, std::size_t max_lag);

}  // namespace wingrock::identification::detail
