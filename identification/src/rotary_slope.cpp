#include "wingrock/identification/rotary_slope.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "fourier_least_squares.hpp"

namespace wingrock::identification {

std::vector<double> reduced_rotation_rate(std::span<const double> omega, double span, double speed) {
  if (!(span > 0.0) || !std::isfinite(span)) throw std::invalid_argument("reduced rotation rate: span must be finite and > 0");
  if (!(speed > 0.0) || !std::isfinite(speed)) throw std::invalid_argument("reduced rotation rate: speed must be finite and > 0");
  std::vector<double> out(omega.size());
  const double factor = span / (2.0 * speed);
  std::transform(omega.begin(), omega.end(), out.begin(), [factor](double w) { return w * factor; });
  return out;
}

RotarySlope fit_rotary_slope(std::span<const double> omega_hat, std::span<const double> cl) {
  if (omega_hat.size() != cl.size())
    throw std::invalid_argument("rotary slope: omega and Cl differ in length (" + std::to_string(omega_hat.size()) +
                                " vs " + std::to_string(cl.size()) + ")");
  const auto n = static_cast<Eigen::Index>(cl.size());
  Eigen::MatrixXd x(n, 2);
  Eigen::VectorXd y(n);
  for (Eigen::Index i = 0; i < n; ++i) {
    const double w = omega_hat[static_cast<std::size_t>(i)], c = cl[static_cast<std::size_t>(i)];
    if (!std::isfinite(w) || !std::isfinite(c))
      throw std::invalid_argument("rotary slope: non-finite value at row " + std::to_string(i));
    x(i, 0) = 1.0;
    x(i, 1) = w;
    y[i] = c;
  }
  const auto [lo, hi] = std::minmax_element(omega_hat.begin(), omega_hat.end());
  if (n < 2 || !(*hi > *lo)) throw std::invalid_argument("rotary slope: needs at least 2 distinct rotation rates");
  const detail::LinearLeastSquares ls = detail::solve_least_squares(x, y, "rotary slope");
  RotarySlope out;
  out.covariance = detail::white_covariance(ls, cl.size());
  out.intercept = {ls.coefficients[0], std::sqrt(out.covariance(0, 0))};
  out.slope = {ls.coefficients[1], std::sqrt(out.covariance(1, 1))};
  out.samples = cl.size();
  out.residual_rms = std::sqrt(ls.ssr / static_cast<double>(n));
  out.omega_hat_min = *lo;
  out.omega_hat_max = *hi;
  return out;
}

}  // namespace wingrock::identification
