#pragma once
// Static rolling-moment curves Cl_st(phi) at fixed alpha (seed 002 Fig. 5): a smooth least-squares fit,
// its zeros in the data range (equilibria of the static rig) with slopes and uncertainties, and across
// alpha the pitchfork where the slope at phi = 0 changes sign.
//
// Fit: a least-squares polynomial in x = phi / phi_scale (phi_scale = max |phi| of the data, so the
// powers stay of order one), all powers 0..d or, with `odd`, only the odd ones (Cl_st(-phi) =
// -Cl_st(phi) imposed). The degree is given, or selected by BIC = n ln(SSR/n) + p ln n among the allowed
// degrees up to max_degree (ties to the lower degree; SSR is floored at n (1e-13 max|Cl|)^2 so exact data
// do not drive the criterion to -inf). A polynomial is chosen over a smoothing spline because the
// curves are few-point, smooth and nearly odd, and because its covariance follows directly from linear
// least squares (Eigen QR; Ceres would add nothing for a linear model).
//
// Uncertainty: Cov = sigma^2 (X^T X)^-1 (static points are independent measurements). At a zero phi*:
//   sigma_fit(phi*) = sqrt(g^T Cov g),  g = basis at phi*,    sigma_phi* = sigma_fit(phi*) / |slope|,
//   sigma_slope     = sqrt(g'^T Cov g'), g' = d basis / dphi  (first order, phi* held fixed).
// Stability on a static rig: dCl/dphi < 0 restores (stable), > 0 diverges (unstable).
// Zeros are found as sign changes on a 2001-point grid over the data range, refined by bisection; a zero
// where the curve only touches the axis (no sign change) is not reported.

#include <cstddef>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include <Eigen/Dense>

#include "wingrock/identification/estimate.hpp"

namespace wingrock::identification {

struct StaticCurveOptions {
  int degree = -1;      // polynomial degree (>= 1; odd when `odd`); < 0 = selected by BIC
  int max_degree = 7;   // upper bound of the selection (>= 1)
  bool odd = false;     // only odd powers
  std::string validate() const;
};

struct Equilibrium {
  Estimate phi;    // rad
  Estimate slope;  // dCl/dphi at phi, 1/rad
  bool stable = false;
};

struct StaticCurveFit {
  int degree = 0;
  bool odd = false;
  double phi_scale = 1.0;         // rad
  std::vector<int> powers;        // powers of x = phi / phi_scale, ascending
  Eigen::VectorXd coefficients;   // one per power
  Eigen::MatrixXd covariance;     // of `coefficients`
  double phi_min = 0.0, phi_max = 0.0;  // rad, data range
  std::size_t samples = 0;
  double residual_rms = 0.0;      // sqrt(SSR / n)
  double residual_std = 0.0;      // sqrt(SSR / (n - p))
  double bic = 0.0;
  std::vector<Equilibrium> equilibria;  // ascending in phi
  Estimate slope_at_zero;               // dCl/dphi at phi = 0; NaN when 0 is outside the data range

  Estimate value(double phi) const;   // Cl_st and sigma_fit
  Estimate slope(double phi) const;   // dCl/dphi and its std
};

// Throws std::invalid_argument for mismatched sizes, non-finite values, too few distinct points for the
// degree, or invalid options.
StaticCurveFit fit_static_curve(std::span<const double> phi, std::span<const double> cl,
                                const StaticCurveOptions& options = {});

// The pitchfork across alpha: the first alpha (ascending) where slope_at_zero goes from < 0 to > 0,
// by linear interpolation between the bracketing curves, with the delta-method std
//   sigma_alpha^2 = (a2 - a1)^2 (s2^2 sigma_1^2 + s1^2 sigma_2^2) / (s1 - s2)^4
// (interpolation error itself not included), and the equilibria of the curve just beyond it other
// than the one nearest phi = 0 (the two new zeros; stable when the slope is negative there).
struct Pitchfork {
  Estimate alpha;            // rad
  double alpha_below = 0.0;  // rad, bracketing curves
  double alpha_above = 0.0;
  std::vector<Equilibrium> new_equilibria;
};

// alpha (rad) and curves pairwise; any order. nullopt when no such sign change exists. Throws
// std::invalid_argument for mismatched sizes.
std::optional<Pitchfork> find_pitchfork(std::span<const double> alpha, std::span<const StaticCurveFit> curves);

}  // namespace wingrock::identification
