#include "wingrock/identification/synthetic_records.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <complex>
#include <numbers>
#include <string>
#include <vector>

#include "wingrock/rom/lag_model.hpp"
#include "wingrock/rom/model_file.hpp"

namespace wingrock::identification {
namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kDeg = kPi / 180.0;

rom::RigParameters rig() {
  rom::RigParameters r;
  r.inertia = 0.04396848;
  r.span = 0.3875;
  r.area = 0.211;
  r.density = 1.225;
  r.speed = 25.0;
  return r;
}

// Lag model with a linear static moment Cl_st = k phi (a 2-node PCHIP row is the straight line, continued
// linearly), so the forced response has a closed form.
constexpr double kSlope = -0.06, kTau1 = 0.02, kTau2 = 0.015, kClp = -0.3;
rom::LagModel linear_lag_model() {
  rom::StaticTable table({0.0, 1.0}, {-1.0, 1.0}, {{-kSlope, kSlope}, {-kSlope, kSlope}}, rom::Interpolation::linear);
  return rom::LagModel(std::move(table), rom::AlphaCoefficient::scalar(kClp), rom::AlphaCoefficient::scalar(kTau1),
                       rom::AlphaCoefficient::scalar(kTau2));
}

// Periodic response of tau1 x' + x = k (phi - tau2 p) to phi = A sin(w t):
//   x = Im[k A (1 - i w tau2) / (1 + i w tau1) e^{i w t}],  Cl = x + Clp p b / (2 V).
double periodic_cl_v(double t, double amplitude, double omega) {
  const std::complex<double> i(0.0, 1.0);
  const std::complex<double> gain = kSlope * amplitude * (1.0 - i * omega * kTau2) / (1.0 + i * omega * kTau1);
  return std::imag(gain * std::exp(i * omega * t));
}

TEST(SyntheticForcedRecord, MatchesThePeriodicAnalyticResponseAfterSettling) {
  const rom::LagModel model = linear_lag_model();
  ForcedRecordSpec spec;
  spec.alpha = 25.0 * kDeg;
  spec.amplitude = 10.0 * kDeg;
  spec.frequency = 1.5;
  spec.duration = 2.0;
  spec.sample_interval = 0.01;
  spec.settle_periods = 5.0;  // transient exp(-5 / (f tau1)) ~ e^-167: gone
  const datasets::Record r = synthesize_forced_record(model, rig(), spec);
  EXPECT_EQ(r.validate(), "");
  EXPECT_EQ(r.name, "forced_a25_f1.5_A10");
  ASSERT_EQ(r.size(), 201u);
  ASSERT_TRUE(r.forced.has_value());
  const double omega = 2.0 * kPi * spec.frequency, k_phat = rig().span / (2.0 * rig().speed);
  const auto &t = r.column("t"), &phi = r.column("phi"), &p = r.column("p"), &cl = r.column("Cl");
  for (std::size_t k = 0; k < r.size(); ++k) {
    EXPECT_DOUBLE_EQ(t[k], 0.01 * static_cast<double>(k));
    EXPECT_NEAR(phi[k], spec.amplitude * std::sin(omega * t[k]), 1e-15);
    EXPECT_NEAR(p[k], spec.amplitude * omega * std::cos(omega * t[k]), 1e-14);
    const double exact = periodic_cl_v(t[k], spec.amplitude, omega) + kClp * k_phat * p[k];
    EXPECT_NEAR(cl[k], exact, 1e-10) << "k = " << k;  // RK4 with h <= 2e-4 s, h / tau1 = 0.01: ~1e-12
  }
}

TEST(SyntheticForcedRecord, WithoutSettlingStartsFromTheSteadyStateAtTimeZero) {
  const rom::LagModel model = linear_lag_model();
  ForcedRecordSpec spec;
  spec.alpha = 25.0 * kDeg;
  spec.amplitude = 5.0 * kDeg;
  spec.frequency = 2.0;
  spec.duration = 0.2;
  spec.sample_interval = 0.002;
  spec.settle_periods = 0.0;
  spec.include_p = false;
  const datasets::Record r = synthesize_forced_record(model, rig(), spec);
  EXPECT_FALSE(r.has_column("p"));
  const double omega = 2.0 * kPi * spec.frequency, k_phat = rig().span / (2.0 * rig().speed);
  const auto &t = r.column("t"), &cl = r.column("Cl");
  // x(0) = k phi(0) = 0; x = x_periodic + (0 - x_periodic(0)) exp(-t / tau1).
  const double x_periodic0 = periodic_cl_v(0.0, spec.amplitude, omega);
  for (std::size_t k = 0; k < r.size(); ++k) {
    const double p = spec.amplitude * omega * std::cos(omega * t[k]);
    const double exact =
        periodic_cl_v(t[k], spec.amplitude, omega) - x_periodic0 * std::exp(-t[k] / kTau1) + kClp * k_phat * p;
    EXPECT_NEAR(cl[k], exact, 1e-10) << "k = " << k;
  }
}

TEST(SyntheticStaticRecord, GivesTheStaticTableAtItsNodes) {
  const rom::ModelDefinition def =
      rom::load_model_file(std::string(WINGROCK_SOURCE_DIR) + "/examples/models/delta80-lag.toml");
  const auto& lag = dynamic_cast<const rom::LagModel&>(*def.model);
  const std::vector<double>& phi = lag.cl_static().phi_grid();
  const datasets::Record r = synthesize_static_record(lag, def.rig, 25.0 * kDeg, phi);
  EXPECT_EQ(r.validate(), "");
  EXPECT_EQ(r.name, "static_a25");
  // The numbers of examples/models/delta80-lag.toml, row alpha = 25 deg (phi = -80 .. 80 step 10 deg).
  const std::vector<double> file{0.031451,  0.029685,  0.027884,  0.025989,  0.023845,  0.021063,
                                 0.016799,  0.009814,  0.0,       -0.009814, -0.016799, -0.021063,
                                 -0.023845, -0.025989, -0.027884, -0.029685, -0.031451};
  ASSERT_EQ(r.size(), file.size());
  for (std::size_t j = 0; j < file.size(); ++j) EXPECT_NEAR(r.column("Cl")[j], file[j], 1e-15);
}

TEST(SyntheticFreeRecord, MatchesTheDampedOscillatorOfALinearDerivativeModel) {
  // phi'' = (q S b / I) (cl_phi phi + cl_p b / (2 V) p): a damped linear oscillator.
  const rom::ModelDefinition def = rom::parse_model(R"(kind = "derivative"
[rig]
inertia = 0.04396848
span = 0.3875
area = 0.211
density = 1.225
speed = 25.0
[coefficients]
cl_phi = -0.05
cl_p = -0.2
)");
  FreeRecordSpec spec;
  spec.alpha = 20.0 * kDeg;
  spec.phi0 = 15.0 * kDeg;
  spec.duration = 3.0;
  spec.sample_interval = 0.01;
  const datasets::Record r = synthesize_free_record(*def.model, def.rig, spec);
  EXPECT_EQ(r.validate(), "");
  EXPECT_EQ(r.kind, datasets::RecordKind::free);
  ASSERT_EQ(r.size(), 301u);
  const double g = def.rig.dynamic_pressure() * def.rig.area * def.rig.span / def.rig.inertia;
  const double c1 = g * -0.05, c2 = g * -0.2 * def.rig.span / (2.0 * def.rig.speed);
  const double zeta_w = -c2 / 2.0, wd = std::sqrt(-c1 - zeta_w * zeta_w);
  for (std::size_t k = 0; k < r.size(); ++k) {
    const double t = r.column("t")[k];
    const double exact = spec.phi0 * std::exp(-zeta_w * t) * (std::cos(wd * t) + zeta_w / wd * std::sin(wd * t));
    EXPECT_NEAR(r.column("phi")[k], exact, 1e-7) << "t = " << t;  // CVODE rtol 1e-10
    EXPECT_NEAR(r.column("Cl")[k], -0.05 * r.column("phi")[k] - 0.2 * def.rig.span / (2 * def.rig.speed) * r.column("p")[k],
                1e-14);
  }
}

TEST(SyntheticNoise, HasTheRequestedStandardDeviationAndIsReproducible) {
  const rom::LagModel model = linear_lag_model();
  ForcedRecordSpec spec;
  spec.alpha = 25.0 * kDeg;
  spec.amplitude = 10.0 * kDeg;
  spec.frequency = 1.0;
  spec.duration = 20.0;
  spec.sample_interval = 0.001;  // 20001 samples
  spec.max_substep = 1e-3;
  spec.substeps_per_sample = 1;
  const datasets::Record clean = synthesize_forced_record(model, rig(), spec);
  SyntheticNoise noise;
  noise.noise_std = 1e-4;
  noise.noise_fraction = 0.02;
  noise.seed = 42;
  const datasets::Record noisy = synthesize_forced_record(model, rig(), spec, noise);
  const datasets::Record again = synthesize_forced_record(model, rig(), spec, noise);
  noise.seed = 43;
  const datasets::Record other = synthesize_forced_record(model, rig(), spec, noise);

  const auto &c = clean.column("Cl"), &n = noisy.column("Cl");
  const auto [lo, hi] = std::minmax_element(c.begin(), c.end());
  const double sigma = 1e-4 + 0.02 * (*hi - *lo);
  double mean = 0.0, squares = 0.0;
  for (std::size_t k = 0; k < c.size(); ++k) mean += n[k] - c[k];
  mean /= static_cast<double>(c.size());
  for (std::size_t k = 0; k < c.size(); ++k) squares += (n[k] - c[k] - mean) * (n[k] - c[k] - mean);
  const double sample_std = std::sqrt(squares / static_cast<double>(c.size() - 1));
  // Sample std of N = 20001 normal draws: relative standard error 1/sqrt(2N) = 0.5 %; 3 % is 6 of them.
  EXPECT_NEAR(sample_std / sigma, 1.0, 0.03);
  // Mean: standard error sigma / sqrt(N); 5 of them.
  EXPECT_LT(std::abs(mean), 5.0 * sigma / std::sqrt(static_cast<double>(c.size())));
  EXPECT_EQ(noisy.column("Cl"), again.column("Cl"));
  EXPECT_NE(noisy.column("Cl"), other.column("Cl"));
  EXPECT_EQ(noisy.column("phi"), clean.column("phi"));  // noise on Cl only
}

TEST(SyntheticRecords, RejectInvalidSpecsNamingTheConstraint) {
  const rom::LagModel model = linear_lag_model();
  ForcedRecordSpec spec;
  spec.amplitude = 0.0;
  spec.frequency = 1.0;
  spec.duration = 1.0;
  spec.sample_interval = 0.01;
  try {
    synthesize_forced_record(model, rig(), spec);
    FAIL() << "no exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("amplitude"), std::string::npos) << e.what();
  }
  SyntheticNoise noise;
  noise.noise_std = -1.0;
  EXPECT_THROW(synthesize_static_record(model, rig(), 0.0, {0.0}, noise), std::invalid_argument);
  EXPECT_THROW(synthesize_static_record(model, rig(), 0.0, {}), std::invalid_argument);
  EXPECT_THROW(synthesize_static_record(model, rig(), 0.0, {0.0}, {}, "", Eigen::VectorXd::Zero(2)),
               std::invalid_argument);  // the lag model has 4 parameters
}

}  // namespace
}  // namespace wingrock::identification
