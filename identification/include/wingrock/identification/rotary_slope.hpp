#pragma once
// Rotary-balance (conical rotation) data: Cl against the reduced rotation rate Omega_hat = Omega b / (2 V)
// fitted by the straight line Cl = Cl0 + Cl_Omega Omega_hat (linear least squares, Eigen QR). The slope
// is the autorotation indicator of seed 002 Fig. 11: Cl_Omega > 0 means the moment drives the rotation
// (propelling, autorotation possible), < 0 damps it. Rotary points are independent steady measurements,
// so the covariance is sigma^2 (X^T X)^-1, sigma^2 = SSR / (n - 2).

#include <cstddef>
#include <span>
#include <vector>

#include <Eigen/Dense>

#include "wingrock/identification/estimate.hpp"

namespace wingrock::identification {

struct RotarySlope {
  Estimate intercept;           // Cl at Omega_hat = 0
  Estimate slope;               // dCl / dOmega_hat
  Eigen::Matrix2d covariance;   // of (intercept, slope); NaN for 2 points
  std::size_t samples = 0;
  double residual_rms = 0.0;
  double omega_hat_min = 0.0, omega_hat_max = 0.0;
  bool propelling() const { return slope.value > 0; }
};

// Omega_hat = Omega b / (2 V) for Omega in rad/s. Throws std::invalid_argument unless b, V > 0.
std::vector<double> reduced_rotation_rate(std::span<const double> omega, double span, double speed);

// Throws std::invalid_argument for mismatched sizes, non-finite values, or fewer than 2 distinct rates.
RotarySlope fit_rotary_slope(std::span<const double> omega_hat, std::span<const double> cl);

}  // namespace wingrock::identification
