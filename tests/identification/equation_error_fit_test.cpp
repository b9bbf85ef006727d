// Equation-error fits: recovery of known coefficients from records built here from the exact formulas
// (forced sinusoids with analytic p, static points, an exponential free decay), exact without noise,
// consistent with the reported standard errors with noise (Monte Carlo over seeds); identifiability
// warnings for collinear regressors; bounds, robust loss, hold-out and the model built over alpha.

#include "wingrock/identification/equation_error_fit.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <functional>
#include <numbers>
#include <random>

#include "wingrock/rom/derivative_model.hpp"
#include "wingrock/rom/polynomial_model.hpp"

namespace wingrock::identification {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;
constexpr double kSpan = 0.4, kSpeed = 20.0;       // p_hat = p * 0.01 s
constexpr double kPhatPerP = kSpan / (2 * kSpeed);

using ClFormula = std::function<double(double phi, double phat)>;

datasets::RecordConditions conditions(double alpha) {
  datasets::RecordConditions c;
  c.alpha = alpha;
  c.speed = kSpeed;
  c.density = 1.2;
  c.span = kSpan;
  c.area = 0.2;
  c.inertia = 0.04;
  return c;
}

// phi = A sin(2 pi f t), p = dphi/dt exactly, Cl from the formula plus Gaussian noise of `noise`.
datasets::Record forced(const std::string& name, double alpha, double amplitude, double f, const ClFormula& cl,
                        double noise = 0.0, unsigned seed = 1, std::size_t samples = 400) {
  datasets::Record r;
  r.name = name;
  r.kind = datasets::RecordKind::forced;
  r.conditions = conditions(alpha);
  r.forced = datasets::ForcedMotion{0.0, amplitude, f};
  std::mt19937 rng(seed);
  std::normal_distribution<double> gauss(0.0, 1.0);
  std::vector<double> t(samples), phi(samples), p(samples), c(samples);
  const double w = 2 * std::numbers::pi * f;
  for (std::size_t i = 0; i < samples; ++i) {
    t[i] = 3.0 * static_cast<double>(i) / (f * static_cast<double>(samples));  // three periods
    phi[i] = amplitude * std::sin(w * t[i]);
    p[i] = amplitude * w * std::cos(w * t[i]);
    c[i] = cl(phi[i], p[i] * kPhatPerP) + noise * gauss(rng);
  }
  r.columns = {{"t", t, "s"}, {"phi", phi, "rad"}, {"p", p, "rad/s"}, {"Cl", c, "1"}};
  return r;
}

datasets::Record static_points(const std::string& name, double alpha, const ClFormula& cl, double noise = 0.0,
                               unsigned seed = 7) {
  datasets::Record r;
  r.name = name;
  r.kind = datasets::RecordKind::static_points;
  r.conditions = conditions(alpha);
  std::mt19937 rng(seed);
  std::normal_distribution<double> gauss(0.0, 1.0);
  std::vector<double> phi, c;
  for (int k = -6; k <= 6; ++k) {
    phi.push_back(5.0 * k * kDeg);
    c.push_back(cl(phi.back(), 0.0) + noise * gauss(rng));
  }
  r.columns = {{"phi", phi, "rad"}, {"Cl", c, "1"}};
  return r;
}

// Free decay without oscillation: phi = phi0 exp(-t / T), p = -phi / T, so p_hat = -(0.01 / T) phi
// exactly: phi and p_hat are collinear. `wobble` adds a small sinusoid to phi (and its p) to break it.
datasets::Record aperiodic_free(const std::string& name, double alpha, const ClFormula& cl, double wobble = 0.0,
                                double noise = 0.0) {
  datasets::Record r;
  r.name = name;
  r.kind = datasets::RecordKind::free;
  r.conditions = conditions(alpha);
  std::mt19937 rng(3);
  std::normal_distribution<double> gauss(0.0, 1.0);
  const double T = 0.5, phi0 = 0.4;
  std::vector<double> t, phi, p, c;
  for (int i = 0; i < 500; ++i) {
    const double ti = 0.004 * i;
    t.push_back(ti);
    phi.push_back(phi0 * std::exp(-ti / T) + wobble * std::sin(40.0 * ti));
    p.push_back(-phi0 / T * std::exp(-ti / T) + 40.0 * wobble * std::cos(40.0 * ti));
    c.push_back(cl(phi.back(), p.back() * kPhatPerP) + noise * gauss(rng));
  }
  r.columns = {{"t", t, "s"}, {"phi", phi, "rad"}, {"p", p, "rad/s"}, {"Cl", c, "1"}};
  return r;
}

struct Derivatives {
  double cl0, cl_phi, clp;
  ClFormula formula() const {
    return [*this](double phi, double phat) { return cl0 + cl_phi * phi + clp * phat; };
  }
};

const Derivatives kAt15{0.001, -0.05, -0.3}, kAt25{-0.002, -0.02, 0.15};

std::vector<datasets::Record> derivative_campaign(double noise = 0.0, unsigned seed = 1) {
  std::vector<datasets::Record> records;
  for (auto [alpha, truth] : {std::pair{15.0, kAt15}, std::pair{25.0, kAt25}}) {
    const std::string a = std::to_string(static_cast<int>(alpha));
    records.push_back(forced("f1_a" + a, alpha * kDeg, 10 * kDeg, 1.0, truth.formula(), noise, seed));
    records.push_back(forced("f2_a" + a, alpha * kDeg, 5 * kDeg, 2.0, truth.formula(), noise, seed + 100));
    records.push_back(static_points("s_a" + a, alpha * kDeg, truth.formula(), noise, seed + 200));
  }
  return records;
}

const ParameterEstimate& parameter(const AlphaFit& fit, const std::string& name) {
  for (const auto& p : fit.parameters)
    if (p.name == name) return p;
  throw std::out_of_range(name);
}

bool has_warning(const AlphaFit& fit, const std::string& fragment) {
  for (const auto& w : fit.warnings)
    if (w.find(fragment) != std::string::npos) return true;
  return false;
}

TEST(EquationErrorTerms, NamesAndRegressors) {
  EXPECT_EQ(term_parameter_name({2, 1, false, false}), "c_2_1");
  EXPECT_EQ(term_parameter_name({0, 1, true, true}), "c_0_1_absphi_absphat");
  for (const PolynomialTermSpec t : {PolynomialTermSpec{2, 1, false, false}, PolynomialTermSpec{0, 1, true, false},
                                     PolynomialTermSpec{1, 1, false, true}, PolynomialTermSpec{0, 0, true, true}})
    EXPECT_EQ(parse_term_parameter_name(term_parameter_name(t)), t);
  for (const char* bad : {"c_1", "c_1_", "c__1", "d_1_0", "c_10_0", "c_1_0_abs", "c_1_0_absphat_absphi", "c_-1_0"})
    EXPECT_FALSE(parse_term_parameter_name(bad).has_value()) << bad;
  // phi^2 p_hat |phi| at phi = -0.5, p_hat = 0.1: 0.25 * 0.1 * 0.5 (exact in binary to 1 ulp).
  const std::vector<PolynomialTermSpec> terms = {{2, 1, true, false}, {0, 0, false, false}};
  std::vector<double> x(2);
  equation_error_regressors(EquationErrorFamily::polynomial, terms, -0.5, 0.1, x);
  EXPECT_DOUBLE_EQ(x[0], 0.0125);
  EXPECT_EQ(x[1], 1.0);
  EXPECT_EQ(equation_error_parameter_names(EquationErrorFamily::derivative, {}),
            (std::vector<std::string>{"Cl0", "Cl_phi", "Clp"}));
}

TEST(EquationErrorFit, DerivativeCoefficientsExactWithoutNoise) {
  const auto records = derivative_campaign();
  const RecordSelection selection = select_records(records, {});
  const EquationErrorResult r = fit_equation_error(records, selection);
  ASSERT_EQ(r.report.groups.size(), 2u);
  EXPECT_EQ(r.report.family, "derivative");
  // Noiseless data of the same linear form: the fit reproduces the coefficients to round-off
  // (tolerance 1e-10 absolute, the brief's "exact").
  for (auto [g, truth] : {std::pair{0, kAt15}, std::pair{1, kAt25}}) {
    const AlphaFit& fit = r.report.groups[static_cast<std::size_t>(g)];
    EXPECT_NEAR(parameter(fit, "Cl0").estimate.value, truth.cl0, 1e-10);
    EXPECT_NEAR(parameter(fit, "Cl_phi").estimate.value, truth.cl_phi, 1e-10);
    EXPECT_NEAR(parameter(fit, "Clp").estimate.value, truth.clp, 1e-10);
    EXPECT_EQ(fit.observations, 2 * 400u + 13u);
    for (const RecordResidual& rec : fit.records) EXPECT_LT(rec.nrmse, 1e-9) << rec.record;
  }
  // The model: tables over alpha with nodes 15 and 25 deg, linear between (20 deg: the mean), clamped.
  const auto& m = dynamic_cast<const rom::DerivativeModel&>(*r.model);
  ASSERT_TRUE(m.cl_p().is_table());
  EXPECT_EQ(m.cl_p().tabulated()->grid(), (std::vector<double>{15 * kDeg, 25 * kDeg}));
  const auto p = m.default_parameters();
  rom::ModelEvaluation e;
  e.resize(0, 3);
  m.evaluate({20 * kDeg, kSpeed, 1.2, kSpan}, {0.1, 2.0, {}}, std::span<const double>(p.data(), 3), false, e);
  const double expected = 0.5 * (kAt15.formula()(0.1, 0.02) + kAt25.formula()(0.1, 0.02));
  EXPECT_NEAR(e.cl, expected, 1e-12);
}

TEST(EquationErrorFit, PolynomialCoefficientsExactWithoutNoise) {
  // Nayfeh-Elzebda form (the default terms) plus |phi| p_hat (Hsu-Lan) and a constant.
  const ClFormula truth = [](double phi, double phat) {
    return 0.002 - 0.04 * phi + 0.2 * phat + 0.3 * phi * phi * phi - 1.5 * phi * phi * phat + 2.0 * phi * phat * phat -
           0.7 * std::abs(phi) * phat;
  };
  std::vector<datasets::Record> records = {forced("a", 20 * kDeg, 20 * kDeg, 0.5, truth),
                                           forced("b", 20 * kDeg, 35 * kDeg, 1.5, truth),
                                           forced("c", 20 * kDeg, 10 * kDeg, 3.0, truth),
                                           static_points("s", 20 * kDeg, truth)};
  EquationErrorOptions o;
  o.family = EquationErrorFamily::polynomial;
  o.terms = default_polynomial_terms();
  o.terms.push_back({0, 1, true, false});
  o.terms.push_back({0, 0, false, false});
  const EquationErrorResult r = fit_equation_error(records, select_records(records, {}), o);
  const AlphaFit& fit = r.report.groups.at(0);
  const std::vector<std::pair<std::string, double>> expected = {{"c_1_0", -0.04}, {"c_0_1", 0.2},  {"c_3_0", 0.3},
                                                                {"c_2_1", -1.5},  {"c_1_2", 2.0},  {"c_0_1_absphi", -0.7},
                                                                {"c_0_0", 0.002}};
  // Tolerance 1e-10 absolute (c_1_2 multiplies phi p_hat^2 ~ 1e-4, so its absolute error is the
  // loosest; still round-off level).
  for (const auto& [name, value] : expected) EXPECT_NEAR(parameter(fit, name).estimate.value, value, 1e-10) << name;
  // One group: scalar coefficients, and the report says the model is constant in alpha.
  const auto& m = dynamic_cast<const rom::PolynomialModel&>(*r.model);
  EXPECT_FALSE(m.terms().front().coef.is_table());
  EXPECT_EQ(m.terms().front().name, "c_1_0");
  ASSERT_EQ(r.report.warnings.size(), 1u);
  EXPECT_NE(r.report.warnings[0].find("constant in alpha"), std::string::npos);
  // The model reproduces a record exactly (same formula): 1e-12 absolute.
  const std::vector<double> cl = equation_error_model_cl(r, records[1]);
  for (std::size_t i = 0; i < cl.size(); i += 37) EXPECT_NEAR(cl[i], records[1].column("Cl")[i], 1e-12);
}

TEST(EquationErrorFit, StandardErrorsMatchTheScatterOverNoiseSeeds) {
  // 40 noise realisations (sigma = 5e-4, about 2 % of the Cl range): each estimate should lie within
  // 2 reported sigma about 95 % of the time, and the scatter of the estimates should equal the
  // reported standard error. Bounds: 120 (parameter, seed) pairs -> fraction in [0.88, 0.995]
  // (binomial sd 0.019 about 0.954); sample std over 40 seeds has relative sd 0.11 -> ratio in
  // [0.7, 1.35].
  const double sigma = 5e-4;
  const int seeds = 40;
  std::vector<std::vector<double>> estimates(3);
  std::vector<double> mean_std(3, 0.0);
  int within = 0, total = 0;
  for (int s = 0; s < seeds; ++s) {
    const auto records = derivative_campaign(sigma, 1000u + static_cast<unsigned>(s));
    const EquationErrorResult r = fit_equation_error(records, select_records(records, {}));
    const AlphaFit& fit = r.report.groups[0];
    const double truth[3] = {kAt15.cl0, kAt15.cl_phi, kAt15.clp};
    for (int j = 0; j < 3; ++j) {
      const Estimate& e = fit.parameters[static_cast<std::size_t>(j)].estimate;
      ASSERT_TRUE(std::isfinite(e.std));
      estimates[static_cast<std::size_t>(j)].push_back(e.value);
      mean_std[static_cast<std::size_t>(j)] += e.std / seeds;
      within += std::abs(e.value - truth[j]) <= 2 * e.std;
      ++total;
    }
    if (s == 0) {
      // sigma^2 = SSR / (n - k) estimates the noise variance: within 10 % (n = 813).
      EXPECT_NEAR(std::sqrt(fit.ssr / (fit.observations - 3.0)), sigma, 0.1 * sigma);
      EXPECT_EQ(fit.correlation.rows(), 3);
      EXPECT_TRUE(fit.warnings.empty()) << fit.warnings.front();
    }
  }
  const double fraction = static_cast<double>(within) / total;
  std::printf("within 2 sigma: %d of %d (%.3f)\n", within, total, fraction);
  EXPECT_GE(fraction, 0.88);
  EXPECT_LE(fraction, 0.995);
  for (int j = 0; j < 3; ++j) {
    const auto& v = estimates[static_cast<std::size_t>(j)];
    double mean = 0.0, var = 0.0;
    for (double x : v) mean += x / seeds;
    for (double x : v) var += (x - mean) * (x - mean) / (seeds - 1);
    const double ratio = std::sqrt(var) / mean_std[static_cast<std::size_t>(j)];
    std::printf("parameter %d: scatter / reported std = %.3f\n", j, ratio);
    EXPECT_GT(ratio, 0.7) << j;
    EXPECT_LT(ratio, 1.35) << j;
  }
}

TEST(EquationErrorFit, CollinearRollAngleAndRateAreFlagged) {
  // An aperiodic decay alone: p_hat = -(0.01 / 0.5) phi exactly, Cl_phi and Clp cannot be separated.
  const Derivatives truth{0.0, -0.05, -0.3};
  std::vector<datasets::Record> exact = {aperiodic_free("decay", 20 * kDeg, truth.formula(), 0.0, 1e-4)};
  const EquationErrorResult r = fit_equation_error(exact, select_records(exact, {}));
  const AlphaFit& fit = r.report.groups[0];
  EXPECT_EQ(fit.correlation.size(), 0);  // rank-deficient information matrix
  EXPECT_TRUE(has_warning(fit, "covariance is unavailable")) << (fit.warnings.empty() ? "" : fit.warnings[0]);
  EXPECT_TRUE(std::isnan(parameter(fit, "Clp").estimate.std));

  // Nearly collinear (a 0.2 % wobble): covariance exists but the correlation of Cl_phi and Clp is near
  // -+1 and both standard errors are large: the report says so.
  std::vector<datasets::Record> near = {aperiodic_free("decay", 20 * kDeg, truth.formula(), 1e-3, 1e-4)};
  const EquationErrorResult n = fit_equation_error(near, select_records(near, {}));
  const AlphaFit& nf = n.report.groups[0];
  ASSERT_EQ(nf.correlation.rows(), 3);
  EXPECT_GT(std::abs(nf.correlation(1, 2)), 0.95);
  EXPECT_TRUE(has_warning(nf, "Cl_phi and Clp are not separable")) << (nf.warnings.empty() ? "" : nf.warnings[0]);
  EXPECT_TRUE(has_warning(nf, "alpha 20 deg"));
}

TEST(EquationErrorFit, BoundsRobustLossAndValidation) {
  const auto records = derivative_campaign();
  EquationErrorOptions o;
  o.bounds = {{"Clp", -1.0, -0.5}};  // excludes the truths -0.3 and 0.15
  const EquationErrorResult r = fit_equation_error(records, select_records(records, {}), o);
  const ParameterEstimate& clp = parameter(r.report.groups[0], "Clp");
  EXPECT_TRUE(clp.at_bound);
  EXPECT_NEAR(clp.estimate.value, -0.5, 1e-8);  // the constrained optimum of a convex problem is the bound
  EXPECT_EQ(clp.upper, -0.5);
  EXPECT_TRUE(has_warning(r.report.groups[0], "Clp converged onto a bound"));

  // Outliers: 1 % of the samples of one record shifted by 0.05 (100 x the noise). Least squares is
  // pulled off; the Cauchy loss (scale 1e-3) recovers Cl_phi to 1e-4 absolute, least squares does not.
  auto spiked = derivative_campaign(2e-4, 5);
  auto& cl = spiked[0].columns[3].values;
  for (std::size_t i = 0; i < cl.size(); i += 100) cl[i] += 0.05;
  const RecordSelection sel = select_records(spiked, {{15.0}, {}});
  const EquationErrorResult plain = fit_equation_error(spiked, sel);
  EquationErrorOptions robust;
  robust.robust_loss = "cauchy";
  robust.robust_loss_scale = 1e-3;
  const EquationErrorResult rob = fit_equation_error(spiked, sel, robust);
  EXPECT_GT(std::abs(parameter(plain.report.groups[0], "Cl0").estimate.value - kAt15.cl0), 1e-4);
  EXPECT_LT(std::abs(parameter(rob.report.groups[0], "Cl0").estimate.value - kAt15.cl0), 1e-4);
  EXPECT_LT(std::abs(parameter(rob.report.groups[0], "Cl_phi").estimate.value - kAt15.cl_phi), 1e-4);

  EquationErrorOptions bad;
  bad.robust_loss = "tukey";
  EXPECT_NE(bad.validate().find("robust_loss"), std::string::npos);
  bad = {};
  bad.bounds = {{"tau1_s", 0, 1}};
  EXPECT_NE(bad.validate().find("no such parameter"), std::string::npos);
  EXPECT_THROW(fit_equation_error(records, select_records(records, {}), bad), std::invalid_argument);
  bad = {};
  bad.family = EquationErrorFamily::polynomial;
  bad.terms = {{1, 0, false, false}, {1, 0, false, false}};
  EXPECT_NE(bad.validate().find("twice"), std::string::npos);
}

TEST(EquationErrorFit, HoldOutRecordsAndWholeAlphaGroups) {
  // Three alphas with coefficients linear in alpha: holding out the middle one, the model interpolated
  // between 15 and 25 deg reproduces its records exactly (hold-out NRMSE < 1e-10); a held-out record of
  // a fitted group is evaluated with its group's parameters (also exact).
  auto records = derivative_campaign();
  const Derivatives mid{0.5 * (kAt15.cl0 + kAt25.cl0), 0.5 * (kAt15.cl_phi + kAt25.cl_phi), 0.5 * (kAt15.clp + kAt25.clp)};
  records.push_back(forced("f1_a20", 20 * kDeg, 10 * kDeg, 1.0, mid.formula()));
  records.push_back(static_points("s_a20", 20 * kDeg, mid.formula()));
  SelectionOptions so;
  so.holdout = {"alpha_deg=20", "f2_a15"};
  const RecordSelection sel = select_records(records, so);
  const EquationErrorResult r = fit_equation_error(records, sel);
  ASSERT_EQ(r.report.groups.size(), 3u);
  const AlphaFit& middle = r.report.groups[1];
  EXPECT_TRUE(middle.parameters.empty());
  EXPECT_TRUE(std::isnan(middle.nrmse));  // nothing fitted there
  EXPECT_FALSE(r.estimates[1].fitted);
  ASSERT_EQ(middle.records.size(), 2u);
  EXPECT_TRUE(middle.records[0].holdout);
  EXPECT_LT(middle.holdout_nrmse, 1e-10);
  const AlphaFit& low = r.report.groups[0];
  EXPECT_EQ(low.observations, 400u + 13u);
  EXPECT_LT(low.holdout_nrmse, 1e-10);
  EXPECT_LT(r.report.holdout_nrmse(), 1e-10);
  // The model's alpha nodes are the fitted groups only.
  const auto& m = dynamic_cast<const rom::DerivativeModel&>(*r.model);
  EXPECT_EQ(m.cl_phi().tabulated()->grid().size(), 2u);
}

}  // namespace
}  // namespace wingrock::identification
