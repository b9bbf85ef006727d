// Forced-oscillation Fourier analysis: exactness on analytic signals (any record length, higher
// harmonics, non-uniform sampling), transient removal, accuracy and error coverage with noise and
// buffet-like content, the honesty of the Newey-West errors under colored residuals, rotation sense.

#include "wingrock/identification/fourier_analysis.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <random>
#include <stdexcept>
#include <vector>

namespace wid = wingrock::identification;

namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kDeg = kPi / 180.0;

// Cl_beta sin(alpha) and Clp_eff are the truth; Cls and Clc follow from eqs. 9.
struct Truth {
  double cl0 = 0.004;
  double cl_beta = -0.12;  // 1/rad
  double clp_eff = 0.08;   // 1/rad
};

wid::ForcedOscillation motion_at(double frequency = 2.0, double speed = 10.0) {
  wid::ForcedOscillation m;
  m.alpha = 25.0 * kDeg;
  m.phi0 = 2.0 * kDeg;
  m.amplitude = 5.0 * kDeg;
  m.frequency = frequency;
  m.speed = speed;
  m.span = 0.3875;
  return m;
}

double true_cls(const Truth& truth, const wid::ForcedOscillation& m) {
  return truth.cl_beta * std::sin(m.alpha) * m.amplitude;
}
double true_clc(const Truth& truth, const wid::ForcedOscillation& m) {
  return truth.clp_eff * m.amplitude * kPi * m.frequency * m.span / m.speed;
}

// First harmonic from the truth, plus extra harmonics {k, sine, cosine}.
struct Extra {
  int k;
  double s, c;
};
std::vector<double> signal(const std::vector<double>& t, const Truth& truth, const wid::ForcedOscillation& m,
                           const std::vector<Extra>& extra = {}) {
  std::vector<double> y(t.size());
  const double cls = true_cls(truth, m), clc = true_clc(truth, m), w = 2 * kPi * m.frequency;
  for (std::size_t i = 0; i < t.size(); ++i) {
    y[i] = truth.cl0 + cls * std::sin(w * t[i]) + clc * std::cos(w * t[i]);
    for (const Extra& e : extra) y[i] += e.s * std::sin(e.k * w * t[i]) + e.c * std::cos(e.k * w * t[i]);
  }
  return y;
}

std::vector<double> uniform_times(double t0, double duration, double dt) {
  std::vector<double> t;
  for (std::size_t i = 0; t0 + i * dt <= t0 + duration + 1e-12; ++i) t.push_back(t0 + i * dt);
  return t;
}

}  // namespace

// Pure mean + first harmonic over whole periods: eqs. 9 are reproduced to rounding. 1e-10 absolute on
// derivatives of order 0.1 (QR least squares on a well-conditioned 3-column design: ~1e-15 expected).
TEST(FourierAnalysis, PureFirstHarmonicIsExact) {
  const Truth truth;
  const auto m = motion_at();
  const auto t = uniform_times(0.0, 4.0, 0.005);  // 8 periods at 2 Hz
  const auto y = signal(t, truth, m);
  const wid::ForcedDerivatives d = wid::forced_oscillation_derivatives(t, y, m);
  EXPECT_EQ(d.transient.periods_dropped, 0);  // periodic from the start: consecutive periods agree exactly
  EXPECT_TRUE(d.transient.periodic);
  EXPECT_NEAR(d.cl_beta.value, truth.cl_beta, 1e-10);
  EXPECT_NEAR(d.cl_beta_sin_alpha.value, truth.cl_beta * std::sin(m.alpha), 1e-10);
  EXPECT_NEAR(d.clp_eff.value, truth.clp_eff, 1e-10);
  EXPECT_NEAR(d.fit.mean.value, truth.cl0, 1e-12);
  EXPECT_LT(d.fit.residual_rms, 1e-14);
  EXPECT_LT(d.clp_eff.std, 1e-10);  // no residual, no uncertainty
}

// Harmonics 2 and 3 present, K = 3, a non-integer number of periods (4.37) with transient removal off:
// the regressors are not orthogonal over such a window, least squares is still exact. 1e-10 as above.
TEST(FourierAnalysis, HigherHarmonicsAndNonIntegerPeriodsAreExact) {
  const Truth truth;
  const auto m = motion_at();
  const auto t = uniform_times(0.13, 4.37 / m.frequency, 0.0037);
  const auto y = signal(t, truth, m, {{2, 0.003, -0.002}, {3, -0.0015, 0.001}});
  wid::ForcedAnalysisOptions options;
  options.fit.harmonics = 3;
  options.transient.periods = 0;
  const wid::ForcedDerivatives d = wid::forced_oscillation_derivatives(t, y, m, options);
  EXPECT_NEAR(d.cl_beta.value, truth.cl_beta, 1e-10);
  EXPECT_NEAR(d.clp_eff.value, truth.clp_eff, 1e-10);
  ASSERT_EQ(d.fit.sine.size(), 3u);
  EXPECT_NEAR(d.fit.sine[1].value, 0.003, 1e-12);
  EXPECT_NEAR(d.fit.cosine[1].value, -0.002, 1e-12);
  EXPECT_NEAR(d.fit.sine[2].value, -0.0015, 1e-12);
  EXPECT_NEAR(d.fit.cosine[2].value, 0.001, 1e-12);
  EXPECT_NEAR(d.fit.periods, 4.37, 0.0037 * m.frequency);
}

// Randomly jittered (non-uniform) sample times, 2.6 periods, K = 2 covering the content: exact.
TEST(FourierAnalysis, NonUniformSamplingIsExact) {
  const Truth truth;
  const auto m = motion_at(1.3, 12.0);
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> jitter(0.2, 1.8);
  std::vector<double> t{0.0};
  while (t.back() < 2.6 / m.frequency) t.push_back(t.back() + 0.004 * jitter(rng));
  const auto y = signal(t, truth, m, {{2, 0.002, 0.001}});
  wid::ForcedAnalysisOptions options;
  options.fit.harmonics = 2;
  const wid::ForcedDerivatives d = wid::forced_oscillation_derivatives(t, y, m, options);
  EXPECT_NEAR(d.cl_beta.value, truth.cl_beta, 1e-10);
  EXPECT_NEAR(d.clp_eff.value, truth.clp_eff, 1e-10);
}

// A decaying start-up transient 0.01 e^{-t/0.15 s} (2.1 times the first-harmonic amplitude A = 0.0047 at
// t = 0): the periodicity check must drop the periods where it is visible. At 2 Hz the transient falls
// by e^{-0.5/0.15} = 0.036 per period, so the mismatch of periods (i, i+1) relative to A falls from ~1 by
// that factor per period (measured 0.90, 0.032, 0.0012, 4e-5, ...). Noise-free, the residual-based
// criterion is strict, and the 1e-3 relative floor decides: 3 periods dropped (2 would be acceptable);
// what remains (< 1.5e-5 absolute after 2 periods, decaying) moves the derivatives by < 1e-3 relative.
TEST(FourierAnalysis, AutomaticTransientRemovalDropsTheStartUp) {
  const Truth truth;
  const auto m = motion_at();
  const auto t = uniform_times(0.0, 6.0, 0.005);
  auto y = signal(t, truth, m);
  for (std::size_t i = 0; i < t.size(); ++i) y[i] += 0.01 * std::exp(-t[i] / 0.15);
  const wid::ForcedDerivatives d = wid::forced_oscillation_derivatives(t, y, m);
  EXPECT_TRUE(d.transient.periodic);
  EXPECT_GE(d.transient.periods_dropped, 2);
  EXPECT_LE(d.transient.periods_dropped, 3);
  EXPECT_NEAR(d.transient.start_time, d.transient.periods_dropped / m.frequency, 1e-12);
  EXPECT_NEAR(d.clp_eff.value, truth.clp_eff, 1e-3 * truth.clp_eff);
  EXPECT_NEAR(d.cl_beta.value, truth.cl_beta, 1e-3 * std::abs(truth.cl_beta));

  // Keeping everything (user-set 0) is visibly biased: the transient leaks into the first harmonic.
  wid::ForcedAnalysisOptions keep_all;
  keep_all.transient.periods = 0;
  const wid::ForcedDerivatives biased = wid::forced_oscillation_derivatives(t, y, m, keep_all);
  EXPECT_GT(std::abs(biased.clp_eff.value - truth.clp_eff), 0.05 * truth.clp_eff);
  // A user-set count is honoured as given.
  wid::ForcedAnalysisOptions drop5;
  drop5.transient.periods = 5;
  EXPECT_EQ(wid::forced_oscillation_derivatives(t, y, m, drop5).fit.samples,
            static_cast<std::size_t>(std::count_if(t.begin(), t.end(), [](double v) { return v >= 2.5 - 1e-9; })));
}

namespace {

// Noise of 2 % of the first-harmonic amplitude (Gaussian, white) plus buffet: 4 sinusoids at random
// frequencies in [7 f, 20 f] (not harmonics, so they leak slightly into any finite window), each 3 % of
// the amplitude, random phases.
std::vector<double> buffeted(const std::vector<double>& t, const Truth& truth, const wid::ForcedOscillation& m,
                             unsigned seed) {
  auto y = signal(t, truth, m);
  const double amplitude = std::hypot(true_cls(truth, m), true_clc(truth, m));
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> noise(0.0, 0.02 * amplitude);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  struct Tone {
    double f, a, phase;
  };
  std::vector<Tone> tones;
  for (int j = 0; j < 4; ++j) tones.push_back({m.frequency * (7 + 13 * unit(rng)), 0.03 * amplitude, 2 * kPi * unit(rng)});
  for (std::size_t i = 0; i < t.size(); ++i) {
    y[i] += noise(rng);
    for (const Tone& tone : tones) y[i] += tone.a * std::sin(2 * kPi * tone.f * t[i] + tone.phase);
  }
  return y;
}

}  // namespace

// Acceptance: within 1 % of the true derivatives, and |error| < 3 stated std, for 10 fixed seeds.
// Reduced frequency k = pi f b / V = 0.24 (2 Hz, 10 m/s): Clc = 0.36 A (A the first-harmonic amplitude).
// 10 periods x 100 samples: expected std of Clp_eff ~ 0.02 A sqrt(2/n) / Clc = 0.25 % of Clp_eff, so 1 %
// is 4 sigma. (Monte Carlo over 300 other seeds: rms of error/std = 1.03 for Cl_beta, 1.07 for Clp_eff.)
TEST(FourierAnalysis, NoiseAndBuffetStayWithinOnePercentAndInsideTheStatedError) {
  const Truth truth;
  const auto m = motion_at();
  const auto t = uniform_times(0.0, 5.0, 0.005);
  double worst_rel = 0, worst_z = 0;
  for (unsigned seed = 1; seed <= 10; ++seed) {
    const auto y = buffeted(t, truth, m, seed);
    const wid::ForcedDerivatives d = wid::forced_oscillation_derivatives(t, y, m);
    const double e_beta = d.cl_beta.value - truth.cl_beta, e_p = d.clp_eff.value - truth.clp_eff;
    worst_rel = std::max({worst_rel, std::abs(e_beta / truth.cl_beta), std::abs(e_p / truth.clp_eff)});
    worst_z = std::max({worst_z, std::abs(e_beta) / d.cl_beta.std, std::abs(e_p) / d.clp_eff.std});
    EXPECT_LT(std::abs(e_beta), 0.01 * std::abs(truth.cl_beta)) << "seed " << seed;
    EXPECT_LT(std::abs(e_p), 0.01 * truth.clp_eff) << "seed " << seed;
    EXPECT_LT(std::abs(e_beta), 3 * d.cl_beta.std) << "seed " << seed;
    EXPECT_LT(std::abs(e_p), 3 * d.clp_eff.std) << "seed " << seed;
    EXPECT_LE(d.transient.periods_dropped, 1) << "seed " << seed;  // periodic from the start: noise must not fail the check
  }
  std::printf("noise + buffet, k = 0.24: worst relative error %.3g, worst |error| / std %.3g\n", worst_rel, worst_z);
}

// Seed-002-like low reduced frequency (k = pi f b / V = 0.049: 1 Hz, 25 m/s): the out-of-phase term is
// 20 times smaller than the in-phase one, the same noise is a larger fraction of it. The relative
// accuracy then is what the data allow; the stated error must still cover the true error (3 std).
TEST(FourierAnalysis, LowReducedFrequencyErrorsAreCovered) {
  Truth truth;
  truth.clp_eff = 0.035;
  const auto m = motion_at(1.0, 25.0);
  const auto t = uniform_times(0.0, 10.0, 0.005);
  double worst_beta = 0, worst_p = 0, worst_z = 0;
  for (unsigned seed = 11; seed <= 20; ++seed) {
    const auto y = buffeted(t, truth, m, seed);
    const wid::ForcedDerivatives d = wid::forced_oscillation_derivatives(t, y, m);
    worst_beta = std::max(worst_beta, std::abs(d.cl_beta.value / truth.cl_beta - 1));
    worst_p = std::max(worst_p, std::abs(d.clp_eff.value / truth.clp_eff - 1));
    worst_z = std::max({worst_z, std::abs(d.cl_beta.value - truth.cl_beta) / d.cl_beta.std,
                        std::abs(d.clp_eff.value - truth.clp_eff) / d.clp_eff.std});
    EXPECT_LT(std::abs(d.clp_eff.value - truth.clp_eff), 3 * d.clp_eff.std) << "seed " << seed;
    EXPECT_LT(std::abs(d.cl_beta.value - truth.cl_beta), 3 * d.cl_beta.std) << "seed " << seed;
  }
  std::printf("noise + buffet, k = 0.049: worst relative error Cl_beta %.3g, Clp_eff %.3g, worst |error| / std %.3g\n",
              worst_beta, worst_p, worst_z);
}

// Colored (AR(1), correlation time T/4) residuals: white-noise errors are optimistic, Newey-West errors
// are not. Reference: the empirical scatter of the estimates over 300 Monte Carlo records (its own
// relative sampling error ~ 1/sqrt(2 * 300) = 4 %).
TEST(FourierAnalysis, NeweyWestErrorsFollowColoredResiduals) {
  const Truth truth;
  const auto m = motion_at();
  const double dt = 0.01;  // 50 samples per period, 8 periods
  const auto t = uniform_times(0.0, 4.0, dt);
  const double amplitude = std::hypot(true_cls(truth, m), true_clc(truth, m));
  const double rho = std::exp(-dt / (0.25 / m.frequency));
  std::mt19937_64 rng(2024);
  std::normal_distribution<double> unit(0.0, 1.0);
  wid::ForcedAnalysisOptions options;
  options.transient.periods = 0;
  wid::ForcedAnalysisOptions white = options;
  white.fit.residual_model = wid::ResidualModel::white;
  const int runs = 300;
  double sum = 0, sum2 = 0, nw_var = 0, white_var = 0;
  for (int r = 0; r < runs; ++r) {
    auto y = signal(t, truth, m);
    double e = 0;
    for (double& v : y) {
      e = rho * e + std::sqrt(1 - rho * rho) * 0.05 * amplitude * unit(rng);
      v += e;
    }
    const auto d = wid::forced_oscillation_derivatives(t, y, m, options);
    const auto w = wid::forced_oscillation_derivatives(t, y, m, white);
    sum += d.clp_eff.value;
    sum2 += d.clp_eff.value * d.clp_eff.value;
    nw_var += d.clp_eff.std * d.clp_eff.std;
    white_var += w.clp_eff.std * w.clp_eff.std;
  }
  const double mean = sum / runs;
  const double empirical = std::sqrt((sum2 - runs * mean * mean) / (runs - 1));
  const double nw = std::sqrt(nw_var / runs), wh = std::sqrt(white_var / runs);
  RecordProperty("empirical_std", std::to_string(empirical));
  RecordProperty("newey_west_std", std::to_string(nw));
  RecordProperty("white_std", std::to_string(wh));
  std::printf("Clp_eff std: empirical %.4g  Newey-West %.4g  white %.4g\n", empirical, nw, wh);
  EXPECT_LT(wh, 0.6 * empirical);  // white errors optimistic by a factor ~ 2 here
  EXPECT_GT(nw, 0.75 * empirical);
  EXPECT_LT(nw, 1.25 * empirical);
}

// Sense of the loop: the shoelace (signed) area of the ellipse polygon, an independent computation,
// is -pi dphi Clc (to O(1/N^2) of the polygon), negative = clockwise for Clp_eff > 0.
TEST(FourierAnalysis, EllipseRotationSense) {
  for (double clp : {0.08, -0.05}) {
    Truth truth;
    truth.clp_eff = clp;
    const auto m = motion_at();
    const auto t = uniform_times(0.0, 2.0, 0.005);
    const auto d = wid::forced_oscillation_derivatives(t, signal(t, truth, m), m);
    const wid::FourierEllipse e = wid::fourier_ellipse(d, m, 2001);
    double area = 0;
    for (std::size_t i = 0; i + 1 < e.phi.size(); ++i) area += 0.5 * (e.phi[i] * e.cl[i + 1] - e.phi[i + 1] * e.cl[i]);
    const double exact = -kPi * m.amplitude * true_clc(truth, m);
    EXPECT_NEAR(area, exact, 1e-5 * std::abs(exact));  // polygon of 2000 sides: relative error (2 pi / 2000)^2 / 6 ~ 2e-6
    EXPECT_NEAR(d.cycle_work, -exact, 1e-12);
    EXPECT_EQ(d.sense, clp > 0 ? wid::RotationSense::clockwise : wid::RotationSense::counterclockwise);
  }
}

TEST(FourierAnalysis, RejectsBadInput) {
  const auto m = motion_at();
  const auto t = uniform_times(0.0, 1.0, 0.25);  // exactly 2 samples per period at 2 Hz: sine column is 0
  std::vector<double> y(t.size(), 1.0);
  wid::ForcedAnalysisOptions options;
  options.transient.periods = 0;
  EXPECT_THROW(wid::forced_oscillation_derivatives(t, y, m, options), std::invalid_argument);
  const std::vector<double> short_t{0.0, 0.1, 0.2}, short_y{0, 0, 0};
  EXPECT_THROW(wid::fit_harmonics(short_t, short_y, 2.0), std::invalid_argument);
  auto bad = m;
  bad.amplitude = 0;
  EXPECT_THROW(wid::forced_oscillation_derivatives(uniform_times(0, 2, 0.01), std::vector<double>(201, 0.0), bad),
               std::invalid_argument);
  wid::HarmonicFitOptions zero;
  zero.harmonics = 0;
  EXPECT_NE(zero.validate().find("harmonics"), std::string::npos);
  wid::ForcedAnalysisOptions too_many;
  too_many.transient.periods = 4;  // 2 s record at 2 Hz: nothing left
  EXPECT_THROW(wid::forced_oscillation_derivatives(uniform_times(0, 2, 0.01), std::vector<double>(201, 0.0), m, too_many),
               std::invalid_argument);
}

// A record that never becomes periodic (a linear drift of 5 % of A per period): no pair of consecutive
// periods agrees, so the check keeps the last min_periods_kept (2) whole periods and says so.
TEST(FourierAnalysis, NonPeriodicRecordIsFlagged) {
  const Truth truth;
  const auto m = motion_at();
  const auto t = uniform_times(0.0, 3.0, 0.005);  // 6 periods
  auto y = signal(t, truth, m);
  const double amplitude = std::hypot(true_cls(truth, m), true_clc(truth, m));
  for (std::size_t i = 0; i < t.size(); ++i) y[i] += 0.05 * amplitude * t[i] * m.frequency;
  const wid::TransientRemoval tr = wid::find_transient(t, y, m.frequency, 1);
  EXPECT_FALSE(tr.periodic);
  EXPECT_EQ(tr.periods_dropped, 4);
  ASSERT_EQ(tr.period_mismatch.size(), 5u);
  for (double v : tr.period_mismatch) EXPECT_NEAR(v, 0.05, 0.005);  // the drift of the mean per period
}

// White residuals: the Newey-West std agrees with the white one within its own sampling scatter
// (relative ~ sqrt(L / n) = sqrt(100 / 20000) = 7 % for the variance, 3.5 % for the std; 15 % is 4 sigma).
TEST(FourierAnalysis, NeweyWestAgreesWithWhiteOnWhiteNoise) {
  const Truth truth;
  const auto m = motion_at();
  const auto t = uniform_times(0.0, 100.0, 0.005);
  auto y = signal(t, truth, m);
  std::mt19937_64 rng(99);
  std::normal_distribution<double> noise(0.0, 1e-3);
  for (double& v : y) v += noise(rng);
  const wid::HarmonicFit fit = wid::fit_harmonics(t, y, m.frequency);
  for (int i = 0; i < 3; ++i) {
    const double ratio = std::sqrt(fit.covariance(i, i) / fit.white_covariance(i, i));
    EXPECT_GT(ratio, 0.85) << i;
    EXPECT_LT(ratio, 1.15) << i;
  }
  // And the white std is the textbook sigma sqrt(2 / n) for a sinusoid coefficient (sigma = 1e-3), 5 %.
  EXPECT_NEAR(std::sqrt(fit.white_covariance(1, 1)), 1e-3 * std::sqrt(2.0 / t.size()), 0.05 * 1e-3 * std::sqrt(2.0 / t.size()));
}
