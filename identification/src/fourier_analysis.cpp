#include "wingrock/identification/fourier_analysis.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>

#include "fourier_least_squares.hpp"

namespace wingrock::identification {

namespace {

constexpr double kTwoPi = 2.0 * std::numbers::pi;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

void check_series(std::span<const double> t, std::span<const double> y, double frequency, const char* what) {
  if (t.size() != y.size())
    throw std::invalid_argument(std::string(what) + ": t and Cl differ in length (" + std::to_string(t.size()) +
                                " vs " + std::to_string(y.size()) + ")");
  if (!(frequency > 0.0) || !std::isfinite(frequency))
    throw std::invalid_argument(std::string(what) + ": frequency must be finite and > 0");
  for (std::size_t i = 0; i < t.size(); ++i) {
    if (!std::isfinite(t[i]) || !std::isfinite(y[i]))
      throw std::invalid_argument(std::string(what) + ": non-finite sample at row " + std::to_string(i));
    if (i > 0 && !(t[i] > t[i - 1]))
      throw std::invalid_argument(std::string(what) + ": time is not strictly increasing at row " + std::to_string(i));
  }
}

// Columns [1, sin w t, cos w t, sin 2 w t, cos 2 w t, ...].
Eigen::MatrixXd harmonic_design(std::span<const double> t, double frequency, int harmonics) {
  const auto n = static_cast<Eigen::Index>(t.size());
  Eigen::MatrixXd x(n, 1 + 2 * harmonics);
  for (Eigen::Index i = 0; i < n; ++i) {
    x(i, 0) = 1.0;
    for (int k = 1; k <= harmonics; ++k) {
      const double angle = kTwoPi * k * frequency * t[static_cast<std::size_t>(i)];
      x(i, 2 * k - 1) = std::sin(angle);
      x(i, 2 * k) = std::cos(angle);
    }
  }
  return x;
}

Estimate estimate_of(const Eigen::VectorXd& c, const Eigen::MatrixXd& cov, Eigen::Index i) {
  return {c[i], std::sqrt(cov(i, i))};
}

// Index of the first sample with t >= time (up to a relative rounding of the period boundary).
std::size_t first_index_at(std::span<const double> t, double time, double period) {
  const double slack = 1e-9 * period;
  return static_cast<std::size_t>(std::lower_bound(t.begin(), t.end(), time - slack) - t.begin());
}

}  // namespace

std::string to_string(ResidualModel model) {
  return model == ResidualModel::white ? "white" : "newey_west";
}

std::string to_string(RotationSense sense) {
  switch (sense) {
    case RotationSense::clockwise: return "clockwise";
    case RotationSense::counterclockwise: return "counterclockwise";
    case RotationSense::none: break;
  }
  return "none";
}

std::string HarmonicFitOptions::validate() const {
  if (harmonics < 1) return "harmonics must be >= 1 (got " + std::to_string(harmonics) + ")";
  if (!(bandwidth_periods > 0.0) || !std::isfinite(bandwidth_periods))
    return "bandwidth_periods must be finite and > 0";
  return {};
}

std::string TransientOptions::validate() const {
  if (!(periodicity_tolerance > 0.0) || !std::isfinite(periodicity_tolerance))
    return "periodicity_tolerance must be finite and > 0";
  if (!(periodicity_sigmas > 0.0) || !std::isfinite(periodicity_sigmas))
    return "periodicity_sigmas must be finite and > 0";
  if (min_periods_kept < 1) return "min_periods_kept must be >= 1";
  return {};
}

std::string ForcedOscillation::validate() const {
  if (!std::isfinite(alpha)) return "alpha must be finite";
  if (!std::isfinite(phi0)) return "phi0 must be finite";
  if (!(amplitude > 0.0) || !std::isfinite(amplitude)) return "amplitude must be finite and > 0";
  if (!(frequency > 0.0) || !std::isfinite(frequency)) return "frequency must be finite and > 0";
  if (!(speed > 0.0) || !std::isfinite(speed)) return "speed must be finite and > 0";
  if (!(span > 0.0) || !std::isfinite(span)) return "span must be finite and > 0";
  return {};
}

std::string ForcedAnalysisOptions::validate() const {
  if (std::string e = fit.validate(); !e.empty()) return e;
  return transient.validate();
}

double HarmonicFit::evaluate(double t) const {
  double value = coefficients.size() > 0 ? coefficients[0] : kNaN;
  for (int k = 1; k <= harmonics; ++k) {
    const double angle = kTwoPi * k * frequency * t;
    value += coefficients[2 * k - 1] * std::sin(angle) + coefficients[2 * k] * std::cos(angle);
  }
  return value;
}

HarmonicFit fit_harmonics(std::span<const double> t, std::span<const double> y, double frequency,
                          const HarmonicFitOptions& options) {
  if (std::string e = options.validate(); !e.empty()) throw std::invalid_argument("harmonic fit: " + e);
  check_series(t, y, frequency, "harmonic fit");
  const int k_max = options.harmonics;
  const std::size_t p = static_cast<std::size_t>(1 + 2 * k_max);
  if (t.size() <= p)
    throw std::invalid_argument("harmonic fit: " + std::to_string(t.size()) + " samples for " + std::to_string(p) +
                                " coefficients (need more samples than coefficients)");
  const Eigen::MatrixXd x = harmonic_design(t, frequency, k_max);
  const Eigen::VectorXd data = Eigen::Map<const Eigen::VectorXd>(y.data(), static_cast<Eigen::Index>(y.size()));
  const detail::LinearLeastSquares ls = detail::solve_least_squares(x, data, "harmonic fit");

  HarmonicFit fit;
  fit.frequency = frequency;
  fit.harmonics = k_max;
  fit.coefficients = ls.coefficients;
  fit.samples = t.size();
  fit.white_covariance = detail::white_covariance(ls, t.size());
  fit.residual_model = options.residual_model;
  if (options.residual_model == ResidualModel::newey_west) {
    // Lags in samples from the mean sampling interval.
    const double dt = (t.back() - t.front()) / static_cast<double>(t.size() - 1);
    const auto lags = static_cast<std::size_t>(std::lround(options.bandwidth_periods / (frequency * dt)));
    fit.covariance = detail::newey_west_covariance(x, ls, lags);
  } else {
    fit.covariance = fit.white_covariance;
  }
  fit.residual_rms = std::sqrt(ls.ssr / static_cast<double>(t.size()));
  fit.residual_std = std::sqrt(ls.ssr / static_cast<double>(t.size() - p));
  fit.periods = (t.back() - t.front()) * frequency;
  fit.mean = estimate_of(fit.coefficients, fit.covariance, 0);
  for (int k = 1; k <= k_max; ++k) {
    fit.sine.push_back(estimate_of(fit.coefficients, fit.covariance, 2 * k - 1));
    fit.cosine.push_back(estimate_of(fit.coefficients, fit.covariance, 2 * k));
  }
  return fit;
}

TransientRemoval find_transient(std::span<const double> t, std::span<const double> y, double frequency,
                                int harmonics, const TransientOptions& options) {
  if (std::string e = options.validate(); !e.empty()) throw std::invalid_argument("transient removal: " + e);
  if (harmonics < 1) throw std::invalid_argument("transient removal: harmonics must be >= 1");
  check_series(t, y, frequency, "transient removal");
  if (t.empty()) throw std::invalid_argument("transient removal: empty record");
  const double period = 1.0 / frequency;
  const double t0 = t.front();
  const std::size_t p = static_cast<std::size_t>(1 + 2 * harmonics);
  TransientRemoval out;

  if (options.periods >= 0) {
    out.periods_dropped = options.periods;
    out.start_time = t0 + options.periods * period;
    const std::size_t kept = t.size() - first_index_at(t, out.start_time, period);
    if (kept <= p)
      throw std::invalid_argument("transient removal: dropping " + std::to_string(options.periods) +
                                  " periods leaves " + std::to_string(kept) + " samples, the fit needs more than " +
                                  std::to_string(p));
    return out;
  }

  const auto whole = static_cast<int>(std::floor((t.back() - t0) * frequency + 1e-9));
  if (whole < 2) {  // nothing to compare: keep everything, unverified
    out.periodic = false;
    out.start_time = t0;
    return out;
  }
  // Harmonics of the check: at least kCheckHarmonics where the periods hold enough samples, so that
  // the loop's own non-elliptic shape does not count as noise and hide a transient.
  std::size_t fewest = t.size();
  for (int i = 0; i < whole; ++i)
    fewest = std::min(fewest, first_index_at(t, t0 + (i + 1) * period, period) - first_index_at(t, t0 + i * period, period));
  constexpr int kCheckHarmonics = 3;
  HarmonicFitOptions per_period;
  per_period.harmonics = harmonics;
  if (harmonics < kCheckHarmonics && fewest > static_cast<std::size_t>(2 * (2 * kCheckHarmonics + 1)))
    per_period.harmonics = kCheckHarmonics;
  per_period.residual_model = ResidualModel::white;
  std::vector<Eigen::VectorXd> coefficients, variances;
  for (int i = 0; i < whole; ++i) {
    const std::size_t a = first_index_at(t, t0 + i * period, period);
    const std::size_t b = first_index_at(t, t0 + (i + 1) * period, period);
    if (b - a <= p)
      throw std::invalid_argument("transient removal: period " + std::to_string(i) + " holds " + std::to_string(b - a) +
                                  " samples, the periodicity check needs more than " + std::to_string(p));
    const HarmonicFit fit = fit_harmonics(t.subspan(a, b - a), y.subspan(a, b - a), frequency, per_period);
    coefficients.push_back(fit.coefficients);
    variances.push_back(fit.white_covariance.diagonal());
  }
  const Eigen::VectorXd& last = coefficients.back();
  double amplitude = 0.0;
  for (int k = 1; k <= per_period.harmonics; ++k) amplitude += std::hypot(last[2 * k - 1], last[2 * k]);
  if (!(amplitude > 0.0)) amplitude = std::max(std::abs(last[0]), std::numeric_limits<double>::min());
  std::vector<bool> agree;
  for (int i = 0; i + 1 < whole; ++i) {
    const Eigen::VectorXd difference = coefficients[i] - coefficients[i + 1];
    // Noise level of the converged state: the last whole period's, for both members of the pair (a
    // transient inflates the residual of its own period and would hide itself).
    const Eigen::VectorXd std = (2.0 * variances.back()).cwiseSqrt();
    double sigmas = 0.0;
    for (Eigen::Index j = 0; j < difference.size(); ++j)
      sigmas = std::max(sigmas, difference[j] == 0.0 ? 0.0
                                : std[j] > 0.0      ? std::abs(difference[j]) / std[j]
                                                    : std::numeric_limits<double>::infinity());
    out.period_mismatch.push_back(difference.norm() / amplitude);
    out.period_sigmas.push_back(sigmas);
    agree.push_back(sigmas <= options.periodicity_sigmas || out.period_mismatch.back() <= options.periodicity_tolerance);
  }

  const int max_drop = std::max(0, whole - options.min_periods_kept);
  out.periodic = false;
  out.periods_dropped = max_drop;
  for (int i = 0; i <= max_drop && i + 1 < whole; ++i) {
    if (agree[static_cast<std::size_t>(i)]) {
      out.periods_dropped = i;
      out.periodic = true;
      break;
    }
  }
  out.start_time = t0 + out.periods_dropped * period;
  return out;
}

ForcedDerivatives forced_oscillation_derivatives(std::span<const double> t, std::span<const double> cl,
                                                 const ForcedOscillation& motion,
                                                 const ForcedAnalysisOptions& options) {
  if (std::string e = motion.validate(); !e.empty()) throw std::invalid_argument("forced oscillation: " + e);
  if (std::string e = options.validate(); !e.empty()) throw std::invalid_argument("forced oscillation: " + e);
  ForcedDerivatives d;
  d.transient = find_transient(t, cl, motion.frequency, options.fit.harmonics, options.transient);
  const std::size_t first = first_index_at(t, d.transient.start_time, 1.0 / motion.frequency);
  d.fit = fit_harmonics(t.subspan(first), cl.subspan(first), motion.frequency, options.fit);

  d.cls = d.fit.sine[0];
  d.clc = d.fit.cosine[0];
  const double dphi = motion.amplitude;
  d.cl_beta_sin_alpha = {d.cls.value / dphi, d.cls.std / dphi};
  const double sin_alpha = std::sin(motion.alpha);
  if (sin_alpha != 0.0)
    d.cl_beta = {d.cls.value / (dphi * sin_alpha), d.cls.std / (dphi * std::abs(sin_alpha))};
  const double out_of_phase = motion.speed / (dphi * std::numbers::pi * motion.frequency * motion.span);
  d.clp_eff = {out_of_phase * d.clc.value, out_of_phase * d.clc.std};
  d.cycle_work = std::numbers::pi * dphi * d.clc.value;
  d.sense = d.clc.value > 0 ? RotationSense::clockwise
            : d.clc.value < 0 ? RotationSense::counterclockwise
                              : RotationSense::none;
  return d;
}

FourierEllipse fourier_ellipse(const ForcedDerivatives& derivatives, const ForcedOscillation& motion, int points) {
  if (points < 2) throw std::invalid_argument("fourier_ellipse: points must be >= 2");
  FourierEllipse e;
  e.phi.resize(static_cast<std::size_t>(points));
  e.cl.resize(static_cast<std::size_t>(points));
  const double cl0 = derivatives.fit.mean.value;
  for (int i = 0; i < points; ++i) {
    const double theta = i == points - 1 ? 0.0 : kTwoPi * i / (points - 1);
    e.phi[static_cast<std::size_t>(i)] = motion.phi0 + motion.amplitude * std::sin(theta);
    e.cl[static_cast<std::size_t>(i)] =
        cl0 + derivatives.cls.value * std::sin(theta) + derivatives.clc.value * std::cos(theta);
  }
  return e;
}

}  // namespace wingrock::identification
