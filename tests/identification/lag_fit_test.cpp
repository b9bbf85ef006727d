#include "wingrock/identification/lag_fit.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <iostream>
#include <numbers>
#include <vector>

#include "wingrock/dynamics/equilibrium_continuation.hpp"
#include "wingrock/dynamics/rig_system.hpp"
#include "wingrock/identification/synthetic_records.hpp"
#include "wingrock/rom/model_file.hpp"

namespace wingrock::identification {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

// ---- The simulation kernel against the analytic solutions of tau1 x' + x = u(t). ----

// Non-uniform grid so the exactness does not rely on a constant step.
std::vector<double> uneven_times() {
  std::vector<double> t{0.0};
  for (int k = 1; k < 60; ++k) t.push_back(t.back() + 0.002 + 0.003 * ((k * 7) % 5));
  return t;
}

TEST(LagSimulationKernel, ConstantInputGivesTheExponentialApproach) {
  const std::vector<double> t = uneven_times();
  const double tau1 = 0.023, u0 = 0.7, x0 = -0.4;
  const std::vector<double> u(t.size(), u0);
  const std::vector<double> x = simulate_lag_response(t, u, tau1, x0);
  for (std::size_t k = 0; k < t.size(); ++k) {
    const double exact = u0 + (x0 - u0) * std::exp(-t[k] / tau1);
    EXPECT_NEAR(x[k], exact, 1e-14) << "k = " << k;  // exact update: rounding only
  }
}

TEST(LagSimulationKernel, LinearInputGivesTheRampResponse) {
  const std::vector<double> t = uneven_times();
  const double tau1 = 0.017, c0 = 0.2, c1 = -3.0, x0 = 0.5;
  std::vector<double> u(t.size());
  for (std::size_t k = 0; k < t.size(); ++k) u[k] = c0 + c1 * t[k];
  const std::vector<double> x = simulate_lag_response(t, u, tau1, x0);
  for (std::size_t k = 0; k < t.size(); ++k) {
    // x(t) = c0 + c1 (t - tau1) + (x0 - c0 + c1 tau1) exp(-t / tau1)
    const double exact = c0 + c1 * (t[k] - tau1) + (x0 - c0 + c1 * tau1) * std::exp(-t[k] / tau1);
    EXPECT_NEAR(x[k], exact, 1e-13) << "k = " << k;  // exact for piecewise-linear u: rounding only
  }
}

TEST(LagSimulationKernel, PiecewiseLinearInputIsExactOnEverySegment) {
  // u changes slope at every sample; reference: segment-by-segment analytic solution written out
  // independently (x at the segment end for the ramp from u_k to u_{k+1}).
  const std::vector<double> t = uneven_times();
  const double tau1 = 0.01;
  std::vector<double> u(t.size());
  for (std::size_t k = 0; k < t.size(); ++k) u[k] = std::sin(40.0 * t[k]) + ((k % 3) == 0 ? 0.3 : 0.0);
  const std::vector<double> x = simulate_lag_response(t, u, tau1, 0.1);
  double ref = 0.1;
  for (std::size_t k = 1; k < t.size(); ++k) {
    const double h = t[k] - t[k - 1], slope = (u[k] - u[k - 1]) / h;
    // particular solution u(t) - tau1 slope, homogeneous C exp(-(t - t_k)/tau1)
    const double c = ref - (u[k - 1] - tau1 * slope);
    ref = u[k] - tau1 * slope + c * std::exp(-h / tau1);
    EXPECT_NEAR(x[k], ref, 1e-13) << "k = " << k;
  }
}

TEST(LagSimulationKernel, RejectsBadInput) {
  const std::vector<double> t{0.0, 1.0}, u{1.0, 2.0}, short_u{1.0};
  EXPECT_THROW(simulate_lag_response(t, short_u, 0.1, 0.0), std::invalid_argument);
  EXPECT_THROW(simulate_lag_response(t, u, 0.0, 0.0), std::invalid_argument);
}

// ---- Options. ----

TEST(LagFitOptions, ValidateNamesTheBrokenConstraint) {
  LagFitOptions o;
  EXPECT_EQ(o.validate(), "");
  o.tau1_min = 0.0;
  EXPECT_NE(o.validate().find("tau1_min"), std::string::npos);
  o = {};
  o.global_algorithm = "LN_BOBYQA";
  EXPECT_NE(o.validate().find("global_algorithm"), std::string::npos);
  o = {};
  o.robust_loss = "tukey";
  EXPECT_NE(o.validate().find("robust_loss"), std::string::npos);
  o = {};
  o.phi_grid = {0.0, 0.0};
  EXPECT_NE(o.validate().find("phi_grid"), std::string::npos);
}

// ---- Recovery of the delta80-lag model from synthetic, noisy records. ----

rom::ModelDefinition truth_model() {
  return rom::load_model_file(std::string(WINGROCK_SOURCE_DIR) + "/examples/models/delta80-lag.toml");
}

// Static sweep on the model's own phi nodes, 3 frequencies x 3 amplitudes forced at 200 Hz, cut out of
// a periodic run (3 settling periods). Noise: 1 % of each record's Cl range.
std::vector<datasets::Record> campaign_at(const rom::ModelDefinition& truth, double alpha_deg, unsigned seed) {
  const auto& lag = dynamic_cast<const rom::LagModel&>(*truth.model);
  std::vector<datasets::Record> records;
  SyntheticNoise noise;
  noise.noise_fraction = 0.01;
  noise.seed = seed;
  records.push_back(synthesize_static_record(lag, truth.rig, alpha_deg * kDeg, lag.cl_static().phi_grid(), noise));
  for (double f : {0.5, 1.0, 2.0})
    for (double amplitude_deg : {5.0, 10.0, 20.0}) {
      ForcedRecordSpec spec;
      spec.alpha = alpha_deg * kDeg;
      spec.amplitude = amplitude_deg * kDeg;
      spec.frequency = f;
      spec.duration = f < 1.0 ? 4.0 : (f < 2.0 ? 3.0 : 2.0);
      spec.sample_interval = 0.005;
      records.push_back(synthesize_forced_record(lag, truth.rig, spec, noise));
    }
  return records;
}

// Alpha (deg) of the first Hopf point of the phi = 0 equilibrium of the rig between 15 and 29 deg.
double first_hopf_alpha_deg(const rom::RigParameters& rig, const rom::RollModel& model) {
  const dynamics::RigSystem system(rig, model.clone(), 15.0 * kDeg);
  const dynamics::Vector lambda = system.default_parameters();
  const dynamics::Vector x0 = system.rest_state(0.0, lambda);
  dynamics::ContinuationOptions options;
  options.parameter_min = 15.0 * kDeg;
  options.parameter_max = 29.0 * kDeg;
  options.detect_branch_points = false;
  options.detect_folds = false;
  const auto result = dynamics::continue_equilibria(system, x0, lambda, dynamics::RigSystem::kAlpha, +1, options);
  for (const auto& sp : result.special_points)
    if (sp.type == dynamics::SpecialPointType::hopf) return sp.parameter / kDeg;
  return std::nan("");
}

double truth_at(const rom::AlphaCoefficient& c, double alpha) { return c.evaluate(alpha, c.default_parameter()).value; }

TEST(LagFit, RecoversTau1Tau2ClpAndTheHopfAlphaFromNoisyForcedData) {
  const rom::ModelDefinition truth = truth_model();
  const auto& lag = dynamic_cast<const rom::LagModel&>(*truth.model);
  std::vector<datasets::Record> records;
  unsigned seed = 11;
  for (double alpha_deg : {20.0, 25.0, 30.0}) {
    std::vector<datasets::Record> at = campaign_at(truth, alpha_deg, seed++);
    records.insert(records.end(), at.begin(), at.end());
  }
  LagFitOptions options;
  options.fit_static = true;
  const LagFitResult result = fit_lag_model(records, truth.rig, options);
  ASSERT_EQ(result.estimates.size(), 3u);
  EXPECT_EQ(result.phi_grid.size(), lag.cl_static().phi_grid().size());  // derived from the static sweep

  for (const LagAlphaEstimate& e : result.estimates) {
    const double tau1 = truth_at(lag.tau1(), e.alpha), tau2 = truth_at(lag.tau2(), e.alpha),
                 clp = truth_at(lag.cl_p(), e.alpha);
    std::cout << "alpha " << e.alpha / kDeg << " deg: tau1 " << format_estimate(e.tau1) << " (truth " << tau1
              << "), tau2 " << format_estimate(e.tau2) << " (truth " << tau2 << "), Clp " << format_estimate(e.clp)
              << " (truth " << clp << ")\n";
    // Acceptance: within 3 % of the truth and within 2 standard errors.
    for (const auto& [est, exact, name] : {std::tuple{e.tau1, tau1, "tau1"}, std::tuple{e.tau2, tau2, "tau2"},
                                           std::tuple{e.clp, clp, "Clp"}}) {
      EXPECT_NEAR(est.value, exact, 0.03 * std::abs(exact)) << name << " at alpha " << e.alpha / kDeg;
      ASSERT_TRUE(std::isfinite(est.std)) << name;
      EXPECT_LE(std::abs(est.value - exact), 2.0 * est.std) << name << " at alpha " << e.alpha / kDeg;
    }
  }
  for (const AlphaFit& g : result.report.groups) {
    // Noise is 1 % of each record's range; a consistent fit leaves about that.
    EXPECT_LT(g.nrmse, 0.0125) << g.solver_summary;
    EXPECT_GT(g.nrmse, 0.0075) << g.solver_summary;
  }

  const double hopf_truth = first_hopf_alpha_deg(truth.rig, lag);
  const auto fitted = make_lag_model(result);
  const double hopf_fit = first_hopf_alpha_deg(truth.rig, *fitted);
  std::cout << "Hopf alpha: truth " << hopf_truth << " deg, recovered model " << hopf_fit << " deg\n";
  ASSERT_TRUE(std::isfinite(hopf_truth));
  EXPECT_NEAR(hopf_fit, hopf_truth, 0.2);  // acceptance: within 0.2 deg
}

// One alpha, a free-to-roll release (steady start) among the forced records, one forced record held out.
TEST(LagFit, HoldOutFreeRecordsAndTheSingleAlphaModel) {
  const rom::ModelDefinition truth = truth_model();
  const auto& lag = dynamic_cast<const rom::LagModel&>(*truth.model);
  std::vector<datasets::Record> records = campaign_at(truth, 25.0, 21);
  FreeRecordSpec release;
  release.alpha = 25.0 * kDeg;
  release.phi0 = 30.0 * kDeg;
  release.duration = 3.0;
  release.sample_interval = 0.005;
  SyntheticNoise noise;
  noise.noise_fraction = 0.01;
  records.push_back(synthesize_free_record(lag, truth.rig, release, noise));
  LagFitOptions options;
  options.holdout = {"forced_a25_f1_A10"};
  const LagFitResult result = fit_lag_model(records, truth.rig, options);
  ASSERT_EQ(result.report.groups.size(), 1u);
  const AlphaFit& g = result.report.groups.front();
  EXPECT_EQ(result.holdout_records, options.holdout);
  EXPECT_EQ(result.records_used.size(), records.size() - 1);
  // Hold-out record: simulated with the fitted parameters; its NRMSE is the 1 % noise (bounds +-25 %).
  EXPECT_GT(g.holdout_nrmse, 0.0075);
  EXPECT_LT(g.holdout_nrmse, 0.0125);
  EXPECT_NEAR(result.report.holdout_nrmse(), g.holdout_nrmse, 1e-15);
  const LagAlphaEstimate& e = result.estimates.front();
  EXPECT_NEAR(e.tau1.value, 0.020, 0.03 * 0.020);  // within 3 % of the truth
  EXPECT_NEAR(e.tau2.value, 0.020, 0.03 * 0.020);
  EXPECT_NEAR(e.clp.value, -0.30, 0.03 * 0.30);

  // simulate_lag_record reproduces the residuals the report states (same kernel, same initial states).
  for (const datasets::Record& r : records) {
    if (r.kind == datasets::RecordKind::static_points) continue;
    const std::vector<double> model = simulate_lag_record(result, r);
    double sum = 0.0;
    for (std::size_t k = 0; k < model.size(); ++k) sum += std::pow(model[k] - r.column("Cl")[k], 2);
    const auto it = std::find_if(g.records.begin(), g.records.end(), [&](const auto& x) { return x.record == r.name; });
    ASSERT_NE(it, g.records.end());
    EXPECT_NEAR(std::sqrt(sum / static_cast<double>(model.size())), it->rms, 1e-12 * it->rms) << r.name;
  }
  // The free record starts steady; forced records carry free initial states.
  for (const LagInitialStateEstimate& s : e.initial_states)
    EXPECT_EQ(s.free, s.record.rfind("forced", 0) == 0) << s.record;

  // One group: scalar coefficients, the static row at alpha -+ 1 deg.
  const auto model = make_lag_model(result);
  EXPECT_FALSE(model->tau1().is_table());
  EXPECT_DOUBLE_EQ(model->tau1().scalar_value(), e.tau1.value);
  EXPECT_DOUBLE_EQ(model->tau2().scalar_value(), e.tau2.value);
  EXPECT_DOUBLE_EQ(model->cl_p().scalar_value(), e.clp.value);
  ASSERT_EQ(model->cl_static().alpha_grid().size(), 2u);
  EXPECT_NEAR(model->cl_static().alpha_grid()[0], e.alpha - kDeg, 1e-15);
  EXPECT_NEAR(model->cl_static().alpha_grid()[1], e.alpha + kDeg, 1e-15);
  for (std::size_t j = 0; j < result.phi_grid.size(); ++j)
    EXPECT_DOUBLE_EQ(model->cl_static().evaluate(e.alpha + 0.3 * kDeg, result.phi_grid[j]).value, e.cl_static[j]);

  // The fit's own PCHIP and exponential update against rom::LagModel (rom's PCHIP) integrated by RK4:
  // a clean 20 deg, 1 Hz record of the identified model, sampled at 2 kHz, simulated by the fit's kernel.
  // Reference error of the kernel for smooth u: about (h w)^2 / 12 |u| = 2e-8; tolerance 1e-7.
  ForcedRecordSpec spec;
  spec.alpha = e.alpha;
  spec.amplitude = 20.0 * kDeg;
  spec.frequency = 1.0;
  spec.duration = 1.0;
  spec.sample_interval = 5e-4;
  spec.name = "identified_model_check";
  const datasets::Record check = synthesize_forced_record(*model, truth.rig, spec);
  const std::vector<double> kernel = simulate_lag_record(result, check);
  double worst = 0.0;
  for (std::size_t k = 0; k < kernel.size(); ++k) {
    EXPECT_NEAR(kernel[k], check.column("Cl")[k], 1e-7) << "k = " << k;
    worst = std::max(worst, std::abs(kernel[k] - check.column("Cl")[k]));
  }
  std::cout << "fit kernel vs rom::LagModel + RK4: max |dCl| = " << worst << "\n";
}

// Static points 20 times noisier than the forced records: per-record weighting gives the nodes that only
// static points determine (cl_st[-80], the end of the sweep) the static noise as standard error; one
// pooled noise level would give them about the forced records' level instead.
TEST(LagFit, PerRecordWeightingGivesEachRecordItsOwnNoiseLevel) {
  const rom::ModelDefinition truth = truth_model();
  const auto& lag = dynamic_cast<const rom::LagModel&>(*truth.model);
  const double static_sigma = 2e-3, forced_sigma = 1e-4;
  std::vector<datasets::Record> records;
  SyntheticNoise noise;
  noise.noise_std = static_sigma;
  records.push_back(synthesize_static_record(lag, truth.rig, 25.0 * kDeg, lag.cl_static().phi_grid(), noise));
  noise.noise_std = forced_sigma;
  for (double f : {0.5, 1.0, 2.0})
    for (double a : {5.0, 10.0, 20.0}) {
      ForcedRecordSpec spec;
      spec.alpha = 25.0 * kDeg;
      spec.amplitude = a * kDeg;
      spec.frequency = f;
      spec.duration = 2.0;
      spec.sample_interval = 0.005;
      records.push_back(synthesize_forced_record(lag, truth.rig, spec, noise));
    }
  auto end_node_std = [&](const std::string& weighting) {
    LagFitOptions options;
    options.record_weighting = weighting;
    const LagFitResult r = fit_lag_model(records, truth.rig, options);
    const LagAlphaEstimate& e = r.estimates.front();
    std::cout << weighting << ": tau1 " << format_estimate(e.tau1) << ", tau2 " << format_estimate(e.tau2)
              << ", Clp " << format_estimate(e.clp) << ", std of cl_st[-80] " << e.cl_static_std.front() << "\n";
    for (const auto& [est, exact] : {std::pair{e.tau1, 0.02}, std::pair{e.tau2, 0.02}, std::pair{e.clp, -0.3}})
      EXPECT_LE(std::abs(est.value - exact), 2.0 * est.std) << weighting;  // consistent: within 2 sigma
    return e.cl_static_std.front();
  };
  // The end node is the end point itself: its standard error is the static noise. The record's noise
  // level is estimated from its few residual degrees of freedom (17 points minus their leverage), so
  // only a factor of 2 is asked for; the pooled level is ~15 times too small.
  const double weighted = end_node_std("per_record");
  EXPECT_GT(weighted / static_sigma, 0.5);
  EXPECT_LT(weighted / static_sigma, 2.0);
  const double pooled = end_node_std("uniform");
  EXPECT_LT(pooled / static_sigma, 0.2);
}

TEST(LagFit, RejectsInputsItCannotFit) {
  const rom::ModelDefinition truth = truth_model();
  std::vector<datasets::Record> records = campaign_at(truth, 25.0, 1);
  LagFitOptions options;
  options.holdout = {"no_such_record"};
  EXPECT_THROW(fit_lag_model(records, truth.rig, options), std::invalid_argument);
  options = {};
  options.alphas = {10.0 * kDeg};
  EXPECT_THROW(fit_lag_model(records, truth.rig, options), std::invalid_argument);
  options = {};
  options.tau1_max = -1.0;
  EXPECT_THROW(fit_lag_model(records, truth.rig, options), std::invalid_argument);
  // No static records: Cl_st has nothing to start from.
  std::vector<datasets::Record> forced_only(records.begin() + 1, records.end());
  try {
    fit_lag_model(forced_only, truth.rig);
    FAIL() << "no exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("no static records"), std::string::npos) << e.what();
  }
  // A forced record without its Cl column.
  records[1].columns.pop_back();
  EXPECT_THROW(fit_lag_model(records, truth.rig), std::invalid_argument);
}

}  // namespace
}  // namespace wingrock::identification
