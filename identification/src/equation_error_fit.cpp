#include "wingrock/identification/equation_error_fit.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <set>
#include <stdexcept>

#include <ceres/ceres.h>
#include <ceres/covariance.h>
#include <ceres/dynamic_autodiff_cost_function.h>
#include <Eigen/SVD>

#include "wingrock/identification/record_signals.hpp"
#include "wingrock/rom/derivative_model.hpp"
#include "wingrock/rom/polynomial_model.hpp"

namespace wingrock::identification {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kDegPerRad = 180.0 / std::numbers::pi;

// phi, p_hat and Cl of every sample of one record.
struct RecordSamples {
  const datasets::Record* record = nullptr;
  std::vector<double> phi, p, phat, cl;  // p in rad/s (0 for static points)
};

RecordSamples samples_of(const datasets::Record& r) {
  RecordSamples s;
  s.record = &r;
  s.phi = r.column("phi");
  s.cl = r.column("Cl");
  if (r.kind == datasets::RecordKind::static_points) {
    s.p.assign(s.phi.size(), 0.0);
  } else if (r.kind == datasets::RecordKind::forced || r.kind == datasets::RecordKind::free) {
    s.p = roll_rate(r);
  } else {
    throw std::invalid_argument("record '" + r.name + "': equation-error fits use static, forced and free records, not " +
                                std::string(datasets::to_string(r.kind)));
  }
  // p_hat exactly as the rom models form it (p * (b / (2 V))).
  const double k_phat = r.conditions.span / (2.0 * r.conditions.speed);
  for (double p : s.p) s.phat.push_back(p * k_phat);
  if (s.cl.size() != s.phi.size() || s.p.size() != s.phi.size())
    throw std::invalid_argument("record '" + r.name + "': columns of different lengths");
  return s;
}

// One sample's residual theta . x - Cl in the scaled parameters u (theta_k = scale_k u_k).
struct SampleResidual {
  const double* x = nullptr;  // scaled regressors, k values
  int k = 0;
  double cl = 0.0;
  template <typename T>
  bool operator()(T const* const* parameters, T* residual) const {
    T sum = T(-cl);
    for (int i = 0; i < k; ++i) sum += parameters[0][i] * x[i];
    residual[0] = sum;
    return true;
  }
};

ceres::LossFunction* make_loss(const std::string& name, double scale) {
  if (name == "none") return nullptr;
  if (name == "huber") return new ceres::HuberLoss(scale);
  if (name == "cauchy") return new ceres::CauchyLoss(scale);
  if (name == "soft_l1") return new ceres::SoftLOneLoss(scale);
  if (name == "arctan") return new ceres::ArctanLoss(scale);
  return nullptr;  // unreachable after validate()
}

// A record's residual statistics, with the Cl range its NRMSE divides by (RecordResidual::range).
using Residual = RecordResidual;

Residual residual_of(const RecordSamples& s, const std::vector<double>& model_cl, bool holdout) {
  Residual r;
  r.record = s.record->name;
  r.samples = s.cl.size();
  r.holdout = holdout;
  double squares = 0.0;
  for (std::size_t i = 0; i < s.cl.size(); ++i) squares += (model_cl[i] - s.cl[i]) * (model_cl[i] - s.cl[i]);
  r.rms = r.samples ? std::sqrt(squares / static_cast<double>(r.samples)) : kNaN;
  const auto [lo, hi] = std::minmax_element(s.cl.begin(), s.cl.end());
  r.range = s.cl.empty() ? 0.0 : *hi - *lo;
  r.nrmse = r.range > 0.0 ? r.rms / r.range : kNaN;
  return r;
}

std::string alpha_text(double alpha) {
  char buffer[48];
  std::snprintf(buffer, sizeof buffer, "alpha %.6g deg", alpha * kDegPerRad);
  return buffer;
}

// Model Cl of samples `s` for parameters theta.
std::vector<double> group_model_cl(const EquationErrorOptions& o, const RecordSamples& s, const std::vector<double>& theta) {
  std::vector<double> x(theta.size()), out(s.cl.size());
  for (std::size_t i = 0; i < s.cl.size(); ++i) {
    equation_error_regressors(o.family, o.terms, s.phi[i], s.phat[i], x);
    double sum = 0.0;
    for (std::size_t j = 0; j < theta.size(); ++j) sum += theta[j] * x[j];
    out[i] = sum;
  }
  return out;
}

struct GroupFit {
  AlphaFit fit;
  EquationErrorGroupEstimate estimate;
};

GroupFit fit_group(const EquationErrorOptions& o, const std::vector<std::string>& names, double alpha,
                   const std::vector<RecordSamples>& fit_records) {
  const std::size_t k = names.size();
  std::size_t n = 0;
  for (const RecordSamples& s : fit_records) n += s.cl.size();

  // Regressors of every sample, columns scaled to unit rms so the information matrix is well
  // conditioned whatever the magnitudes of phi^i p_hat^j (theta_k = scale_k u_k).
  std::vector<double> x(n * k), cl(n);
  {
    std::size_t row = 0;
    for (const RecordSamples& s : fit_records)
      for (std::size_t i = 0; i < s.cl.size(); ++i, ++row) {
        equation_error_regressors(o.family, o.terms, s.phi[i], s.phat[i], std::span<double>(x.data() + row * k, k));
        cl[row] = s.cl[i];
      }
  }
  std::vector<double> scale(k, 1.0);
  for (std::size_t j = 0; j < k; ++j) {
    double squares = 0.0;
    for (std::size_t row = 0; row < n; ++row) squares += x[row * k + j] * x[row * k + j];
    const double rms = n ? std::sqrt(squares / static_cast<double>(n)) : 0.0;
    if (rms > 0.0) scale[j] = 1.0 / rms;
    for (std::size_t row = 0; row < n; ++row) x[row * k + j] *= scale[j];
  }

  std::vector<double> lower(k, -std::numeric_limits<double>::infinity()), upper(k, std::numeric_limits<double>::infinity());
  for (const ParameterBound& b : o.bounds) {
    const auto j = static_cast<std::size_t>(std::find(names.begin(), names.end(), b.name) - names.begin());
    lower[j] = b.lower;
    upper[j] = b.upper;
  }
  // Start at 0, moved into the bounds.
  std::vector<double> u(k, 0.0);
  for (std::size_t j = 0; j < k; ++j) {
    double start = std::clamp(0.0, lower[j], upper[j]);
    if (std::isfinite(lower[j]) && std::isfinite(upper[j]) && (start == lower[j] || start == upper[j]))
      start = 0.5 * (lower[j] + upper[j]);
    u[j] = start / scale[j];
  }

  ceres::Problem problem;
  ceres::LossFunction* loss = make_loss(o.robust_loss, o.robust_loss_scale);
  for (std::size_t row = 0; row < n; ++row) {
    auto* cost = new ceres::DynamicAutoDiffCostFunction<SampleResidual, 8>(
        new SampleResidual{x.data() + row * k, static_cast<int>(k), cl[row]});
    cost->AddParameterBlock(static_cast<int>(k));
    cost->SetNumResiduals(1);
    problem.AddResidualBlock(cost, loss, u.data());
  }
  if (n == 0) problem.AddParameterBlock(u.data(), static_cast<int>(k));
  for (std::size_t j = 0; j < k; ++j) {
    if (std::isfinite(lower[j])) problem.SetParameterLowerBound(u.data(), static_cast<int>(j), lower[j] / scale[j]);
    if (std::isfinite(upper[j])) problem.SetParameterUpperBound(u.data(), static_cast<int>(j), upper[j] / scale[j]);
  }

  ceres::Solver::Options so;
  so.linear_solver_type = ceres::DENSE_QR;
  so.max_num_iterations = o.max_iterations;
  so.function_tolerance = 1e-15;
  so.gradient_tolerance = 1e-16;
  so.parameter_tolerance = 1e-14;
  so.logging_type = ceres::SILENT;
  so.minimizer_progress_to_stdout = false;
  so.num_threads = 1;
  ceres::Solver::Summary summary;
  if (n > 0) {
    ceres::Solve(so, &problem, &summary);
    if (!summary.IsSolutionUsable())
      throw std::runtime_error(alpha_text(alpha) + ": the equation-error fit failed: " + summary.message);
  }

  GroupFit g;
  g.estimate.alpha = alpha;
  g.estimate.fitted = true;
  g.estimate.values.resize(k);
  for (std::size_t j = 0; j < k; ++j) g.estimate.values[j] = u[j] * scale[j];

  double ssr = 0.0;
  for (std::size_t row = 0; row < n; ++row) {
    double r = -cl[row];
    for (std::size_t j = 0; j < k; ++j) r += u[j] * x[row * k + j];
    ssr += r * r;
  }
  const InformationCriteria ic = information_criteria(ssr, n, k);

  g.estimate.std.assign(k, kNaN);
  Eigen::MatrixXd correlation;
  // Rank check first: Ceres' own check (reciprocal condition number of J^T J below 1e-14) fails the
  // same way but logs to stderr. J = the scaled regressors (a robust loss reweights rows, same rank).
  double reciprocal_condition = 0.0;
  if (n >= k && k > 0) {
    const Eigen::Map<const Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>> X(
        x.data(), static_cast<Eigen::Index>(n), static_cast<Eigen::Index>(k));
    const Eigen::VectorXd sv = Eigen::JacobiSVD<Eigen::MatrixXd>(X).singularValues();
    if (sv[0] > 0.0) reciprocal_condition = std::pow(sv[sv.size() - 1] / sv[0], 2);
  }
  constexpr double kMinReciprocalCondition = 1e-14;  // Ceres' default for DENSE_SVD
  if (n > k && std::isfinite(ic.sigma2) && reciprocal_condition >= 10 * kMinReciprocalCondition) {
    ceres::Covariance::Options co;
    co.min_reciprocal_condition_number = kMinReciprocalCondition;
    co.algorithm_type = ceres::DENSE_SVD;
    co.num_threads = 1;
    ceres::Covariance covariance(co);
    const std::vector<std::pair<const double*, const double*>> blocks = {{u.data(), u.data()}};
    if (covariance.Compute(blocks, &problem)) {
      Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> c(k, k);
      covariance.GetCovarianceBlock(u.data(), u.data(), c.data());
      Eigen::MatrixXd cov(k, k);
      for (std::size_t i = 0; i < k; ++i)
        for (std::size_t j = 0; j < k; ++j)
          cov(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(j)) =
              ic.sigma2 * scale[i] * scale[j] * c(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(j));
      correlation.resize(static_cast<Eigen::Index>(k), static_cast<Eigen::Index>(k));
      for (std::size_t i = 0; i < k; ++i) {
        const auto ii = static_cast<Eigen::Index>(i);
        g.estimate.std[i] = std::sqrt(std::max(cov(ii, ii), 0.0));
      }
      for (std::size_t i = 0; i < k; ++i)
        for (std::size_t j = 0; j < k; ++j) {
          const auto ii = static_cast<Eigen::Index>(i), jj = static_cast<Eigen::Index>(j);
          const double d = g.estimate.std[i] * g.estimate.std[j];
          correlation(ii, jj) = i == j ? 1.0 : (d > 0.0 ? cov(ii, jj) / d : kNaN);
        }
      g.estimate.covariance = cov;
    }
  }

  AlphaFit& fit = g.fit;
  fit.alpha = alpha;
  fit.correlation = correlation;
  fit.observations = n;
  fit.ssr = ssr;
  fit.aic = ic.aic;
  fit.bic = ic.bic;
  for (std::size_t j = 0; j < k; ++j) {
    ParameterEstimate p;
    p.name = names[j];
    p.estimate = {g.estimate.values[j], g.estimate.std[j]};
    p.lower = lower[j];
    p.upper = upper[j];
    const double v = p.estimate.value;
    p.at_bound = (std::isfinite(lower[j]) && v - lower[j] <= o.at_bound_tolerance * (1.0 + std::abs(lower[j]))) ||
                 (std::isfinite(upper[j]) && upper[j] - v <= o.at_bound_tolerance * (1.0 + std::abs(upper[j])));
    fit.parameters.push_back(std::move(p));
  }
  fit.solver_summary = n > 0 ? summary.BriefReport() : "no fit samples";
  return g;
}

std::unique_ptr<rom::RollModel> build_model(const EquationErrorOptions& o, const std::vector<std::string>& names,
                                            const std::vector<EquationErrorGroupEstimate>& estimates) {
  std::vector<const EquationErrorGroupEstimate*> fitted;
  for (const auto& e : estimates)
    if (e.fitted) fitted.push_back(&e);
  auto coefficient = [&](std::size_t j) {
    if (fitted.size() == 1) return rom::AlphaCoefficient::scalar(fitted.front()->values[j]);
    std::vector<double> alpha, values;
    for (const auto* e : fitted) {
      alpha.push_back(e->alpha);
      values.push_back(e->values[j]);
    }
    return rom::AlphaCoefficient::table(
        rom::Table1D(std::move(alpha), std::move(values), rom::Interpolation::linear, rom::OutOfRange::clamp));
  };
  if (o.family == EquationErrorFamily::derivative)
    return std::make_unique<rom::DerivativeModel>(coefficient(0), coefficient(1), coefficient(2));
  std::vector<rom::PolynomialTerm> terms;
  for (std::size_t j = 0; j < o.terms.size(); ++j) {
    const PolynomialTermSpec& t = o.terms[j];
    terms.push_back({names[j], t.phi_power, t.phat_power, t.abs_phi, t.abs_phat, coefficient(j)});
  }
  return std::make_unique<rom::PolynomialModel>(std::move(terms));
}

}  // namespace

std::string EquationErrorOptions::validate() const {
  if (family == EquationErrorFamily::polynomial) {
    if (terms.empty()) return "terms must hold at least one term for the polynomial family";
    std::set<std::string> seen;
    for (const PolynomialTermSpec& t : terms) {
      if (t.phi_power < 0 || t.phi_power > 9 || t.phat_power < 0 || t.phat_power > 9)
        return "term " + term_parameter_name(t) + ": powers must be integers 0 .. 9";
      if (!seen.insert(term_parameter_name(t)).second) return "term " + term_parameter_name(t) + " is listed twice";
    }
  }
  const std::vector<std::string> names = equation_error_parameter_names(family, terms);
  for (const ParameterBound& b : bounds) {
    if (std::find(names.begin(), names.end(), b.name) == names.end()) {
      std::string list;
      for (const auto& n : names) list += (list.empty() ? "" : ", ") + n;
      return "bound on '" + b.name + "': no such parameter (parameters: " + list + ")";
    }
    if (std::isnan(b.lower) || std::isnan(b.upper) || !(b.lower < b.upper))
      return "bound on '" + b.name + "': lower must be < upper";
  }
  if (robust_loss != "none" && robust_loss != "huber" && robust_loss != "cauchy" && robust_loss != "soft_l1" &&
      robust_loss != "arctan")
    return "robust_loss must be none, huber, cauchy, soft_l1 or arctan, got '" + robust_loss + "'";
  if (!(robust_loss_scale > 0.0) || !std::isfinite(robust_loss_scale))
    return "robust_loss_scale must be > 0, got " + std::to_string(robust_loss_scale);
  if (max_iterations <= 0) return "max_iterations must be > 0, got " + std::to_string(max_iterations);
  if (!(at_bound_tolerance > 0.0)) return "at_bound_tolerance must be > 0";
  if (std::string e = identifiability.validate(); !e.empty()) return "identifiability: " + e;
  return {};
}

EquationErrorResult fit_equation_error(std::span<const datasets::Record> records, const RecordSelection& selection,
                                       const EquationErrorOptions& options) {
  if (std::string e = options.validate(); !e.empty()) throw std::invalid_argument("equation-error fit: " + e);
  EquationErrorResult result;
  result.options = options;
  result.report.family = std::string(to_string(options.family));
  result.parameter_names = equation_error_parameter_names(options.family, options.terms);
  const std::vector<std::string>& names = result.parameter_names;

  for (const RecordGroup& group : selection.groups) {
    std::vector<RecordSamples> fit_samples, held_samples;
    for (std::size_t i : group.fit) fit_samples.push_back(samples_of(records[i]));
    for (std::size_t i : group.holdout) held_samples.push_back(samples_of(records[i]));
    if (fit_samples.empty()) {
      AlphaFit fit;
      fit.alpha = group.alpha;
      fit.solver_summary = "not fitted: every record held out (evaluated with the model interpolated in alpha)";
      fit.nrmse = kNaN;  // no fit records; aic, bic, ssr stay 0 (the group adds nothing to the totals)
      result.report.groups.push_back(std::move(fit));
      EquationErrorGroupEstimate e;
      e.alpha = group.alpha;
      result.estimates.push_back(std::move(e));
      continue;
    }
    GroupFit g = fit_group(options, names, group.alpha, fit_samples);
    std::vector<Residual> residuals;
    for (const RecordSamples& s : fit_samples)
      residuals.push_back(residual_of(s, group_model_cl(options, s, g.estimate.values), false));
    for (const RecordSamples& s : held_samples)
      residuals.push_back(residual_of(s, group_model_cl(options, s, g.estimate.values), true));
    g.fit.records.assign(residuals.begin(), residuals.end());
    g.fit.nrmse = pooled_nrmse(residuals, false);
    if (!held_samples.empty()) g.fit.holdout_nrmse = pooled_nrmse(residuals, true);
    append_identifiability_warnings(g.fit, options.identifiability);
    result.report.groups.push_back(std::move(g.fit));
    result.estimates.push_back(std::move(g.estimate));
  }

  result.model = build_model(options, names, result.estimates);

  std::vector<double> fitted_alphas;
  for (const auto& e : result.estimates)
    if (e.fitted) fitted_alphas.push_back(e.alpha);
  if (fitted_alphas.size() == 1 && selection.groups.size() == 1)
    result.report.warnings.push_back("one alpha group (" + alpha_text(fitted_alphas.front()) +
                                     "): the model's coefficients are constant in alpha");
  for (std::size_t gi = 0; gi < selection.groups.size(); ++gi) {
    if (result.estimates[gi].fitted) continue;
    AlphaFit& fit = result.report.groups[gi];
    const double a = selection.groups[gi].alpha;
    if (a < fitted_alphas.front() || a > fitted_alphas.back())
      result.report.warnings.push_back(alpha_text(a) +
                                       " (held out) lies outside the fitted alpha range: the model holds its end "
                                       "coefficients there");
    std::vector<Residual> residuals;
    for (std::size_t i : selection.groups[gi].holdout)
      residuals.push_back(residual_of(samples_of(records[i]), equation_error_model_cl(result, records[i]), true));
    fit.records.assign(residuals.begin(), residuals.end());
    fit.holdout_nrmse = pooled_nrmse(residuals, true);
  }
  return result;
}

std::vector<double> equation_error_model_cl(const EquationErrorResult& result, const datasets::Record& record) {
  if (!result.model) throw std::invalid_argument("equation_error_model_cl: the result holds no model");
  const RecordSamples s = samples_of(record);
  const rom::RollModel& model = *result.model;
  const Eigen::VectorXd params = model.default_parameters();
  const std::span<const double> ps(params.data(), static_cast<std::size_t>(params.size()));
  rom::ModelEvaluation e;
  e.resize(0, static_cast<int>(params.size()));
  const rom::AeroCondition condition{record.conditions.alpha, record.conditions.speed, record.conditions.density,
                                     record.conditions.span};
  std::vector<double> out(s.cl.size());
  for (std::size_t i = 0; i < out.size(); ++i) {
    model.evaluate(condition, {s.phi[i], s.p[i], {}}, ps, false, e);
    out[i] = e.cl;
  }
  return out;
}

}  // namespace wingrock::identification
