#pragma once
// Forced-oscillation Fourier analysis (seed 002 eqs. 7-9, docs/conventions.md).
//
// A forced record moves as phi(t) = phi0 + dphi sin(2 pi f t), t as stored (t = 0 at phase 0). After the
// transient the response is periodic and is fitted, by linear least squares, as
//   Cl(t) = Cl0 + sum_{k=1..K} ( a_k sin(2 pi k f t) + b_k cos(2 pi k f t) ).
// The fit is exact for any record length (whole periods are not needed: the regressors are not assumed
// orthogonal). The first harmonic gives the derivatives
//   in-phase      Cl_beta sin(alpha) = Cls / dphi                 (Cls = a_1)
//   out-of-phase  Clp_eff = Cl_p + Cl_betadot sin(alpha) = V Clc / (dphi pi f b)   (Clc = b_1)
// Linear least squares (Eigen QR) is the right tool here: the model is linear in its coefficients, so
// the solution is exact and unique and (X^T X)^-1 gives the covariance directly; an iterative solver
// (Ceres) would add nothing but tolerances.
//
// Standard errors. The textbook ("white") covariance sigma^2 (X^T X)^-1 assumes independent residuals.
// Buffet and turbulence make residuals correlated in time, and then white errors are wrong (optimistic
// when the residual spectrum is high near the harmonics). The default is the heteroscedasticity- and
// autocorrelation-consistent covariance of Newey and West (1987):
//   Cov = (X^T X)^-1 S (X^T X)^-1,  S = sum_{|l| <= L} w_l sum_t x_t e_t e_{t-l} x_{t-l}^T,
//   w_l = 1 - |l| / (L + 1) (Bartlett), lags counted in samples (near-uniform sampling assumed),
// with bandwidth L = one period of samples by default, so that the residual spectrum is resolved to
// about +-f around each harmonic. For white residuals it agrees with the white covariance (within its
// own sampling scatter, ~ sqrt(L / n)); for colored residuals it follows the residual spectrum at the
// fitted frequencies. docs/verification/fourier-derivatives.md shows the coverage of both.
//
// Transient removal is in whole periods from the first sample. Automatic: each whole period is fitted
// on its own (mean + max(K, 3) harmonics when each period holds more than 14 samples, else K; white
// covariance — the extra harmonics keep a non-elliptic loop's shape out of the noise estimate, where
// it would hide a transient); leading periods are dropped until period i and
// period i+1 agree, which they do when either
//   every coefficient differs by at most `periodicity_sigmas` standard errors of the difference
//   (sqrt(2 var) with var the white variance of that coefficient in the last whole period: a transient
//   inflates its own period's residual and would otherwise hide itself): a difference noise explains; or
//   the norm of the difference is within `periodicity_tolerance` of the periodic amplitude
//   sum_k |c_k| (of the last whole period): the floor that decides for (nearly) noise-free data.
// A fixed relative tolerance alone is not enough: at low reduced frequency Clc is a few % of the
// amplitude, and a transient below a 2 % mismatch still biased Clp_eff by several standard errors on
// the shipped synthetic campaign. Per-period fits compare the periodic part only, so sample noise
// averages out instead of failing the check.

#include <cstddef>
#include <span>
#include <string>
#include <vector>

#include <Eigen/Dense>

#include "wingrock/identification/estimate.hpp"

namespace wingrock::identification {

enum class ResidualModel {
  white,       // sigma^2 (X^T X)^-1
  newey_west,  // autocorrelation-consistent (Bartlett window), the default
};
std::string to_string(ResidualModel model);  // "white", "newey_west"

struct HarmonicFitOptions {
  int harmonics = 1;                          // K >= 1, harmonics fitted besides the mean
  ResidualModel residual_model = ResidualModel::newey_west;
  double bandwidth_periods = 1.0;             // Newey-West lag window L, in periods of f (> 0)
  std::string validate() const;               // empty when valid, else the broken constraint
};

// Least-squares harmonic fit of y(t) at the fundamental frequency f (Hz) over every sample given.
struct HarmonicFit {
  double frequency = 0.0;               // Hz
  int harmonics = 0;                    // K
  Estimate mean;                        // Cl0
  std::vector<Estimate> sine;           // a_k, index k - 1
  std::vector<Estimate> cosine;         // b_k, index k - 1
  Eigen::VectorXd coefficients;         // [Cl0, a_1, b_1, a_2, b_2, ...]
  Eigen::MatrixXd covariance;           // of `coefficients`, per the residual model
  Eigen::MatrixXd white_covariance;     // sigma^2 (X^T X)^-1, always
  ResidualModel residual_model = ResidualModel::white;
  std::size_t samples = 0;
  double residual_rms = 0.0;            // sqrt(SSR / n)
  double residual_std = 0.0;            // sqrt(SSR / (n - p)), p = 2K + 1
  double periods = 0.0;                 // record length (t_last - t_first) f

  double evaluate(double t) const;      // the fitted periodic signal
};

// Throws std::invalid_argument for mismatched sizes, f <= 0, too few samples (n <= 2K + 1), non-finite
// data, a rank-deficient design (e.g. sampling aliased onto a harmonic) or invalid options.
HarmonicFit fit_harmonics(std::span<const double> t, std::span<const double> y, double frequency,
                          const HarmonicFitOptions& options = {});

struct TransientOptions {
  int periods = -1;                     // whole periods dropped; < 0 = automatic periodicity check
  double periodicity_sigmas = 3.0;      // automatic: agreement within this many standard errors (> 0)
  double periodicity_tolerance = 1e-3;  // automatic: or within this fraction of the amplitude (> 0)
  int min_periods_kept = 2;             // automatic: never drop below this many whole periods (>= 1)
  std::string validate() const;
};

struct TransientRemoval {
  int periods_dropped = 0;
  double start_time = 0.0;              // s, first time kept: t_first + periods_dropped / f
  bool periodic = true;                 // automatic: a converged pair of periods was found
  std::vector<double> period_mismatch;  // automatic: |c_i - c_i+1| / amplitude, i = 0, 1, ...
  std::vector<double> period_sigmas;    // automatic: max_j |c_i,j - c_i+1,j| / std of that difference
};

// Whole periods to drop at the start of (t, y). Automatic mode: when no pair of consecutive periods
// agrees before only min_periods_kept whole periods remain, drops down to those and sets periodic =
// false. Throws std::invalid_argument on invalid options, or when a user-set count leaves fewer samples
// than the fit needs.
TransientRemoval find_transient(std::span<const double> t, std::span<const double> y, double frequency,
                                int harmonics, const TransientOptions& options = {});

// The prescribed motion and the conditions that turn Fourier coefficients into derivatives.
struct ForcedOscillation {
  double alpha = 0.0;      // rad, sting pitch angle
  double phi0 = 0.0;       // rad
  double amplitude = 0.0;  // rad, dphi > 0
  double frequency = 0.0;  // Hz, > 0
  double speed = 0.0;      // m/s, V > 0
  double span = 0.0;       // m, b > 0
  std::string validate() const;
};

// Sense in which (phi, Cl) runs round the loop, phi on the horizontal axis and Cl upward. Clockwise
// <=> Clc > 0 <=> the cycle work integral of Cl dphi = pi dphi Clc is positive (energy taken from the
// flow, negative damping, Clp_eff > 0).
enum class RotationSense { clockwise, counterclockwise, none };
std::string to_string(RotationSense sense);

struct ForcedDerivatives {
  Estimate cls;                // first-harmonic in-phase coefficient a_1
  Estimate clc;                // first-harmonic out-of-phase coefficient b_1
  Estimate cl_beta_sin_alpha;  // Cls / dphi
  Estimate cl_beta;            // Cls / (dphi sin alpha); NaN at alpha = 0
  Estimate clp_eff;            // V Clc / (dphi pi f b)
  double cycle_work = 0.0;     // integral of Cl dphi over one cycle = pi dphi Clc
  RotationSense sense = RotationSense::none;
  TransientRemoval transient;
  HarmonicFit fit;             // over the samples kept
};

struct ForcedAnalysisOptions {
  HarmonicFitOptions fit;
  TransientOptions transient;
  std::string validate() const;
};

// Transient removal, harmonic fit and eqs. 9 for one forced record (t, Cl). Throws std::invalid_argument
// (with the broken constraint) for invalid conditions, options or data.
ForcedDerivatives forced_oscillation_derivatives(std::span<const double> t, std::span<const double> cl,
                                                 const ForcedOscillation& motion,
                                                 const ForcedAnalysisOptions& options = {});

// The harmonically equivalent ellipse (first harmonic + mean) at `points` phases theta in [0, 2 pi]
// (closed: the last point repeats the first): phi = phi0 + dphi sin theta, Cl = Cl0 + Cls sin theta +
// Clc cos theta.
struct FourierEllipse {
  std::vector<double> phi;  // rad
  std::vector<double> cl;
};
FourierEllipse fourier_ellipse(const ForcedDerivatives& derivatives, const ForcedOscillation& motion,
                               int points = 181);

}  // namespace wingrock::identification
