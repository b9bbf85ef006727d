#include "wingrock/identification/fit_report.hpp"

#include <cmath>
#include <cstdio>

namespace wingrock::identification {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kDegPerRad = 57.29577951308232;

std::string alpha_prefix(double alpha) {
  char buffer[48];
  std::snprintf(buffer, sizeof buffer, "alpha %.6g deg: ", alpha * kDegPerRad);
  return buffer;
}

// Pools sum of squared residuals and ranges into one NRMSE: sqrt(sum n_i rms_i^2 / sum n_i) over the
// sample-weighted mean range (each record's own, else recovered as rms / nrmse).
double pooled_nrmse(const std::vector<const RecordResidual*>& records) {
  double squares = 0.0, samples = 0.0, ranges = 0.0;
  for (const RecordResidual* r : records) {
    squares += r->rms * r->rms * static_cast<double>(r->samples);
    samples += static_cast<double>(r->samples);
    if (r->range > 0.0)
      ranges += r->range * static_cast<double>(r->samples);
    else if (r->nrmse > 0.0)
      ranges += (r->rms / r->nrmse) * static_cast<double>(r->samples);
  }
  if (samples == 0.0 || ranges == 0.0) return kNaN;
  return std::sqrt(squares / samples) / (ranges / samples);
}

}  // namespace

double FitReport::aic() const {
  double total = 0.0;
  for (const AlphaFit& g : groups) total += g.aic;
  return total;
}

double FitReport::bic() const {
  double total = 0.0;
  for (const AlphaFit& g : groups) total += g.bic;
  return total;
}

double FitReport::nrmse() const {
  std::vector<const RecordResidual*> fit;
  for (const AlphaFit& g : groups)
    for (const RecordResidual& r : g.records)
      if (!r.holdout) fit.push_back(&r);
  return pooled_nrmse(fit);
}

double FitReport::holdout_nrmse() const {
  std::vector<const RecordResidual*> held;
  for (const AlphaFit& g : groups)
    for (const RecordResidual& r : g.records)
      if (r.holdout) held.push_back(&r);
  return held.empty() ? kNaN : pooled_nrmse(held);
}

std::string IdentifiabilityOptions::validate() const {
  if (!(max_abs_correlation > 0.0 && max_abs_correlation < 1.0)) return "max_abs_correlation must be in (0, 1)";
  if (!(max_relative_std > 0.0)) return "max_relative_std must be > 0";
  return {};
}

void append_identifiability_warnings(AlphaFit& fit, const IdentifiabilityOptions& options) {
  const std::string prefix = alpha_prefix(fit.alpha);
  const std::size_t k = fit.parameters.size();
  if (fit.observations <= k) {
    fit.warnings.push_back(prefix + std::to_string(fit.observations) + " observations for " + std::to_string(k) +
                           " parameters: no uncertainty can be given");
  }
  if (fit.correlation.rows() != static_cast<Eigen::Index>(k) && k > 0) {
    fit.warnings.push_back(prefix +
                           "the parameter covariance is unavailable (the information matrix is rank deficient): "
                           "the data do not determine every parameter");
  }
  char buffer[256];
  for (std::size_t i = 0; i < k; ++i) {
    const ParameterEstimate& p = fit.parameters[i];
    if (p.at_bound) {
      fit.warnings.push_back(prefix + "parameter " + p.name + " converged onto a bound of its search interval");
      continue;
    }
    if (std::isnan(p.estimate.std)) continue;
    if (p.estimate.relative_std() > options.max_relative_std) {
      std::snprintf(buffer, sizeof buffer, "parameter %s is poorly determined (standard error %.0f %% of its value)",
                    p.name.c_str(), 100.0 * p.estimate.relative_std());
      fit.warnings.push_back(prefix + buffer);
    }
  }
  if (fit.correlation.rows() == static_cast<Eigen::Index>(k)) {
    for (std::size_t i = 0; i < k; ++i)
      for (std::size_t j = i + 1; j < k; ++j) {
        const double rho = fit.correlation(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(j));
        if (std::abs(rho) > options.max_abs_correlation) {
          std::snprintf(buffer, sizeof buffer,
                        "parameters %s and %s are not separable by these data (correlation %+.3f)",
                        fit.parameters[i].name.c_str(), fit.parameters[j].name.c_str(), rho);
          fit.warnings.push_back(prefix + buffer);
        }
      }
  }
}

InformationCriteria information_criteria(double ssr, std::size_t n, std::size_t k) {
  InformationCriteria c;
  const double nn = static_cast<double>(n), kk = static_cast<double>(k);
  c.sigma2 = n > k ? ssr / (nn - kk) : kNaN;
  const double log_term = n > 0 && ssr > 0.0 ? nn * std::log(ssr / nn) : kNaN;
  c.aic = log_term + 2.0 * kk;
  c.bic = log_term + kk * std::log(nn);
  return c;
}

}  // namespace wingrock::identification
