// Identifiability of the lag model: at one forcing frequency and a small amplitude the forced response
// is nearly linear and gives two numbers (in-phase and out-of-phase parts at that frequency) for three
// parameters (tau1, tau2, Clp): the fit must say it cannot separate them. The same fit on three
// frequencies x three amplitudes must not raise that warning (so the check can fail both ways).

#include <gtest/gtest.h>

#include <cmath>
#include <iostream>
#include <numbers>
#include <string>
#include <vector>

#include "wingrock/identification/lag_fit.hpp"
#include "wingrock/identification/synthetic_records.hpp"
#include "wingrock/rom/model_file.hpp"

namespace wingrock::identification {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

struct Campaign {
  rom::ModelDefinition truth;
  std::vector<datasets::Record> records;
};

Campaign campaign(const std::vector<double>& frequencies, const std::vector<double>& amplitudes_deg) {
  Campaign c{rom::load_model_file(std::string(WINGROCK_SOURCE_DIR) + "/examples/models/delta80-lag.toml"), {}};
  const auto& lag = dynamic_cast<const rom::LagModel&>(*c.truth.model);
  const double alpha = 25.0 * kDeg;
  SyntheticNoise noise;
  noise.noise_fraction = 0.01;
  noise.seed = 5;
  c.records.push_back(synthesize_static_record(lag, c.truth.rig, alpha, lag.cl_static().phi_grid(), noise));
  for (double f : frequencies)
    for (double a : amplitudes_deg) {
      ForcedRecordSpec spec;
      spec.alpha = alpha;
      spec.amplitude = a * kDeg;
      spec.frequency = f;
      spec.duration = 3.0;
      spec.sample_interval = 0.005;
      c.records.push_back(synthesize_forced_record(lag, c.truth.rig, spec, noise));
    }
  return c;
}

// A warning that tau1, tau2 or Clp cannot be told apart (or that no covariance exists at all).
bool mentions_separability(const std::vector<std::string>& warnings) {
  for (const std::string& w : warnings) {
    if (w.find("covariance is unavailable") != std::string::npos) return true;
    if (w.find("not separable") == std::string::npos) continue;
    const auto names = w.substr(w.find("parameters"));
    const int dynamic = (names.find("tau1_s") != std::string::npos) + (names.find("tau2_s") != std::string::npos) +
                        (names.find("Clp") != std::string::npos);
    if (dynamic >= 1) return true;
  }
  return false;
}

void print(const LagFitResult& r) {
  const AlphaFit& g = r.report.groups.front();
  for (const ParameterEstimate& p : g.parameters) std::cout << p.name << " " << format_estimate(p.estimate) << "\n";
  if (g.correlation.size() > 0) std::cout << "correlation\n" << g.correlation << "\n";
  for (const std::string& w : g.warnings) std::cout << "warning: " << w << "\n";
}

TEST(LagIdentifiability, OneFrequencyAndOneSmallAmplitudeAreFlaggedAsInseparable) {
  const Campaign c = campaign({1.0}, {2.0});
  const LagFitResult r = fit_lag_model(c.records, c.truth.rig);
  print(r);
  ASSERT_EQ(r.report.groups.size(), 1u);
  EXPECT_TRUE(mentions_separability(r.report.groups.front().warnings));
  EXPECT_TRUE(mentions_separability(r.report.warnings));  // carried to the report level too
}

TEST(LagIdentifiability, ThreeFrequenciesAndThreeAmplitudesAreNotFlagged) {
  const Campaign c = campaign({0.5, 1.0, 2.0}, {5.0, 10.0, 20.0});
  const LagFitResult r = fit_lag_model(c.records, c.truth.rig);
  print(r);
  ASSERT_EQ(r.report.groups.size(), 1u);
  EXPECT_FALSE(mentions_separability(r.report.groups.front().warnings));
}

}  // namespace
}  // namespace wingrock::identification
