#include "wingrock/identification/lag_fit.hpp"

#include <gtest/gtest.h>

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

}  // namespace
}  // namespace wingrock::identification
