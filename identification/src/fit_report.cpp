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

// Sums of one pooled NRMSE, accumulated over records of any number of groups.
struct NrmsePool {
  double squares = 0.0, samples = 0.0, ranges = 0.0;
  void add(const RecordResidual& r) {
    const double n = static_cast<double>(r.samples);
    squares += r.rms * r.rms * n;
    samples += n;
    if (r.range > 0.0)
      ranges += r.range * n;
    else if (r.nrmse > 0.0)
      ranges += (r.rms / r.nrmse) * n;
  }
  double value() const { return samples == 0.0 || ranges == 0.0 ? kNaN : std::sqrt(squares / samples) / (ranges / samples); }
};

double pooled_over_groups(const std::vector<AlphaFit>& groups, bool holdout) {
  NrmsePool pool;
  for (const AlphaFit& g : groups)
    for (const RecordResidual& r : g.records)
      if (r.holdout == holdout) pool.add(r);
  return pool.value();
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

double pooled_nrmse(std::span<const RecordResidual> records, bool holdout) {
  NrmsePool pool;
  for (const RecordResidual& r : records)
    if (r.holdout == holdout) pool.add(r);
  return pool.value();
}

double FitReport::nrmse() const { return pooled_over_groups(groups, false); }

double FitReport::holdout_nrmse() const { return pooled_over_groups(groups, true); }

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
    const bool by_scale = p.scale > std::abs(p.estimate.value);
    const double relative = p.estimate.std / (by_scale ? p.scale : std::abs(p.estimate.value));
    if (relative > options.max_relative_std) {
      std::snprintf(buffer, sizeof buffer, "parameter %s is poorly determined (standard error %.0f %% of %s)",
                    p.name.c_str(), 100.0 * relative, by_scale ? "its table's largest magnitude" : "its value");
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
