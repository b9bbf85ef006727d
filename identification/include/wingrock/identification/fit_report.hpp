#pragma once
// FitReport: what a model fit says about itself — estimates with standard errors and correlations,
// residual statistics per record (fit and hold-out), information criteria and warnings. Every family
// is fitted per alpha group (records sharing one sting angle); the report holds one AlphaFit per group.
//
// Statistics, per group with n observations, k free parameters and residual sum of squares SSR:
//   sigma^2 = SSR / (n - k)                      residual variance (covariance is scaled by it)
//   AIC = n ln(SSR / n) + 2 k,  BIC = n ln(SSR / n) + k ln n
//   NRMSE of a record = rms(model - data) / (max(data) - min(data))   (RecordResidual::range)
// Report totals sum AIC and BIC over groups (independent data) and pool NRMSE over all samples.

#include <cstddef>
#include <limits>
#include <span>
#include <string>
#include <vector>

#include <Eigen/Dense>

#include "wingrock/identification/estimate.hpp"

namespace wingrock::identification {

struct ParameterEstimate {
  std::string name;  // e.g. "tau1_s", "tau2_s", "Clp", "Cl0", "c_1_0"
  Estimate estimate;
  double lower = -std::numeric_limits<double>::infinity();  // bounds used by the fit
  double upper = std::numeric_limits<double>::infinity();
  bool at_bound = false;  // converged onto a bound: its standard error is not meaningful
  // What the standard error is judged against when it exceeds |value| (0: |value| alone). A table entry
  // that is ~0 by symmetry (Cl_st at phi = 0) is judged against its table's largest magnitude, so an
  // entry known to 1e-5 is not called poorly determined because it is itself ~1e-5.
  double scale = 0.0;
};

struct RecordResidual {
  std::string record;
  std::size_t samples = 0;
  double rms = 0.0;
  double nrmse = 0.0;
  bool holdout = false;  // not used in the fit
  double range = 0.0;    // max(data) - min(data), the NRMSE denominator; 0 = not recorded (pooling then
                         // recovers it as rms / nrmse, which fails for a residual exactly zero)
};

struct AlphaFit {
  double alpha = 0.0;                         // rad
  std::vector<ParameterEstimate> parameters;  // free parameters of this group
  Eigen::MatrixXd correlation;                // parameters x parameters; empty when unavailable
  std::vector<RecordResidual> records;
  std::size_t observations = 0;               // fit samples (hold-out excluded)
  double ssr = 0.0;
  double aic = 0.0;
  double bic = 0.0;
  double nrmse = 0.0;                          // pooled over fit records
  double holdout_nrmse = std::numeric_limits<double>::quiet_NaN();  // pooled over hold-out records
  std::vector<std::string> warnings;
  std::string solver_summary;                  // one line from the optimiser(s)
};

struct FitReport {
  std::string family;  // "lag" | "derivative" | "polynomial"
  std::vector<AlphaFit> groups;
  std::vector<std::string> warnings;  // report-level (each group's also carry the alpha)

  double aic() const;
  double bic() const;
  double nrmse() const;          // pooled over every fit record of every group
  double holdout_nrmse() const;  // NaN when nothing was held out
};

// Pooled NRMSE of the records whose `holdout` flag equals `holdout`: sqrt(sum n_i rms_i^2 / sum n_i) over
// the sample-weighted mean range (each record's `range`, else recovered as rms / nrmse). NaN when no record
// qualifies.
double pooled_nrmse(std::span<const RecordResidual> records, bool holdout);

// Thresholds for flagging what the data do not pin down.
struct IdentifiabilityOptions {
  double max_abs_correlation = 0.95;  // |rho_ij| above -> "parameters i and j are not separable"
  double max_relative_std = 0.25;     // std/|value| above -> "parameter poorly determined"
  std::string validate() const;
};

// Appends warnings to `fit.warnings` (and nothing else): strong correlations, large relative standard
// errors, parameters at a bound, an unavailable covariance (rank-deficient information matrix), fewer
// observations than parameters. Each warning names the alpha (deg) and the parameter(s).
void append_identifiability_warnings(AlphaFit& fit, const IdentifiabilityOptions& options = {});

// sigma^2, AIC, BIC from SSR, n, k as defined above (n > k required for sigma^2; NaN otherwise).
struct InformationCriteria {
  double sigma2 = 0.0;
  double aic = 0.0;
  double bic = 0.0;
};
InformationCriteria information_criteria(double ssr, std::size_t n, std::size_t k);

}  // namespace wingrock::identification
