#pragma once
// Equation-error fits of the derivative and polynomial families (rom::DerivativeModel,
// rom::PolynomialModel), per alpha group: each sample of a record is one residual
//   r = Cl_model(phi, p_hat) - Cl,   p_hat = p b / (2 V)
// with phi, p from the record (p from record_signals.hpp roll_rate: the p column or dphi/dt) for forced
// and free records and p = 0 for static points; rotary records are not used. The families:
//   derivative  Cl = Cl0 + Cl_phi phi + Clp p_hat                   parameters "Cl0", "Cl_phi", "Clp"
//   polynomial  Cl = sum_k c_k phi^i p_hat^j |phi|^a |p_hat|^b       parameters "c_<i>_<j>[_absphi][_absphat]"
// The model is linear in its parameters; Ceres solves it (automatic derivatives, bounds, optional
// robust loss), so bounds and robust losses work like in the other fits. Covariance: ceres::Covariance
// at the optimum (dense SVD; rank deficiency = unavailable) scaled by sigma^2 = SSR / (n - k).
//
// The model built from the fit: one alpha node per fitted group, coefficients as tables over alpha
// interpolated linearly (clamped outside the fitted range). A single fitted group gives scalar
// coefficients: the model is then the same at every alpha.
//
// Hold-out records are evaluated with their group's parameters; a group whose records are all held
// out (alpha_deg=A) is not fitted: its records are evaluated with the model interpolated in alpha from
// the fitted groups (its AlphaFit has no parameters, only residuals).

#include <limits>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "wingrock/datasets/campaign.hpp"
#include "wingrock/identification/fit_report.hpp"
#include "wingrock/identification/record_selection.hpp"
#include "wingrock/rom/roll_model.hpp"

namespace wingrock::identification {

enum class EquationErrorFamily { derivative, polynomial };
std::string_view to_string(EquationErrorFamily family);  // "derivative" | "polynomial"
std::optional<EquationErrorFamily> parse_equation_error_family(std::string_view text);

// One term phi^i p_hat^j |phi|^a |p_hat|^b of the polynomial family.
struct PolynomialTermSpec {
  int phi_power = 0;   // 0 .. 9 (the model-file range)
  int phat_power = 0;  // 0 .. 9
  bool abs_phi = false;
  bool abs_phat = false;
  bool operator==(const PolynomialTermSpec&) const = default;
};

// "c_<i>_<j>" with "_absphi" / "_absphat" appended when those factors are on; the inverse returns
// nullopt for any other text.
std::string term_parameter_name(const PolynomialTermSpec& term);
std::optional<PolynomialTermSpec> parse_term_parameter_name(std::string_view name);

// The default term set: the Nayfeh / Elzebda wing-rock polynomial
//   c_1_0 phi + c_0_1 p_hat + c_3_0 phi^3 + c_2_1 phi^2 p_hat + c_1_2 phi p_hat^2
// (odd in (phi, p_hat): a symmetric wing; add c_0_0 for an asymmetric one).
std::vector<PolynomialTermSpec> default_polynomial_terms();

struct ParameterBound {
  std::string name;  // a parameter name of the family ("Clp", "c_1_0", ...)
  double lower = -std::numeric_limits<double>::infinity();
  double upper = std::numeric_limits<double>::infinity();
};

struct EquationErrorOptions {
  EquationErrorFamily family = EquationErrorFamily::derivative;
  std::vector<PolynomialTermSpec> terms = default_polynomial_terms();  // polynomial family only; unique
  std::vector<ParameterBound> bounds;  // the same in every group; lower < upper
  std::string robust_loss = "none";    // "none" | "huber" | "cauchy" | "soft_l1" | "arctan"
  double robust_loss_scale = 1e-3;     // Cl units, > 0: the residual size where the loss bends
  int max_iterations = 100;            // > 0 (Ceres Levenberg-Marquardt)
  // A parameter within this distance (relative to 1 + |bound|) of a finite bound counts as at_bound.
  double at_bound_tolerance = 1e-8;    // > 0
  IdentifiabilityOptions identifiability;
  // Empty when valid, else the first broken constraint ("robust_loss_scale must be > 0, got 0").
  std::string validate() const;
};

// The regressors of one sample: x_k(phi, p_hat) with Cl = sum_k theta_k x_k (pure kernel; `out` has
// one entry per parameter of the family).
void equation_error_regressors(EquationErrorFamily family, std::span<const PolynomialTermSpec> terms, double phi,
                               double phat, std::span<double> out);
std::vector<std::string> equation_error_parameter_names(EquationErrorFamily family,
                                                        std::span<const PolynomialTermSpec> terms);

struct EquationErrorGroupEstimate {
  double alpha = 0.0;           // rad
  bool fitted = false;          // false: every record held out
  std::vector<double> values;   // parameters, in parameter_names order (empty when not fitted)
  std::vector<double> std;      // standard errors (NaN when unavailable)
  Eigen::MatrixXd covariance;   // scaled by sigma^2; empty when unavailable
};

struct EquationErrorResult {
  FitReport report;  // family "derivative" | "polynomial", one AlphaFit per group, alpha increasing
  std::vector<std::string> parameter_names;
  std::vector<EquationErrorGroupEstimate> estimates;  // same order as report.groups
  std::unique_ptr<rom::RollModel> model;              // the identified model (see the top of this file)
  EquationErrorOptions options;                       // as used
};

// Fits every group of `selection` (indices into `records`). Throws std::invalid_argument for invalid
// options, a bound naming no parameter, a record without the columns its kind needs; std::runtime_error
// when Ceres fails.
EquationErrorResult fit_equation_error(std::span<const datasets::Record> records, const RecordSelection& selection,
                                       const EquationErrorOptions& options = {});

// Cl of the fitted model along a record (static, forced or free) at the record's alpha, with the
// record's phi and p (rotary: std::invalid_argument). For plots and hold-out checks.
std::vector<double> equation_error_model_cl(const EquationErrorResult& result, const datasets::Record& record);

}  // namespace wingrock::identification
