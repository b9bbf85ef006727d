// Growth per cycle and limit cycles from free-to-roll histories: exact on an exponentially growing or
// decaying sinusoid (g = 2 pi sigma / omega, whatever the centre and phase), and on the van der Pol
// oscillator against first-order averaging (Bogoliubov-Mitropolsky: d a / d t = (eps / 2) a (1 - a^2 / 4),
// so g(a) = pi eps (1 - a^2 / 4), the stable limit cycle at a = 2 with period 2 pi (1 + eps^2 / 16));
// bad input.

#include "wingrock/identification/free_roll_growth.hpp"

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <vector>

namespace wid = wingrock::identification;

namespace {

constexpr double kPi = std::numbers::pi;

// phi'' - eps (1 - phi^2) phi' + phi = 0 from phi0 at rest, RK4 with `per_period` steps per 2 pi.
void van_der_pol(double eps, double phi0, double cycles, int per_period, std::vector<double>& t, std::vector<double>& phi) {
  const double h = 2.0 * kPi / per_period;
  std::array<double, 2> y{phi0, 0.0};
  auto f = [eps](const std::array<double, 2>& s) {
    return std::array<double, 2>{s[1], eps * (1.0 - s[0] * s[0]) * s[1] - s[0]};
  };
  t.assign(1, 0.0);
  phi.assign(1, phi0);
  const int steps = static_cast<int>(cycles * per_period);
  for (int i = 1; i <= steps; ++i) {
    const auto k1 = f(y);
    const auto k2 = f({y[0] + 0.5 * h * k1[0], y[1] + 0.5 * h * k1[1]});
    const auto k3 = f({y[0] + 0.5 * h * k2[0], y[1] + 0.5 * h * k2[1]});
    const auto k4 = f({y[0] + h * k3[0], y[1] + h * k3[1]});
    for (int v = 0; v < 2; ++v) y[v] += h / 6.0 * (k1[v] + 2.0 * k2[v] + 2.0 * k3[v] + k4[v]);
    t.push_back(i * h);
    phi.push_back(y[0]);
  }
}

}  // namespace

TEST(FreeRollGrowth, ExactOnAnExponentialSinusoidWhateverTheCentreAndPhase) {
  const double omega = 2.0 * kPi * 4.28, centre = 3.0, amplitude = 10.0;
  for (const double sigma : {0.9, -0.6}) {
    const double period = 2.0 * kPi / omega, dt = period / 60.0;  // 60 samples per period, as coarse CFD
    std::vector<double> t, phi;
    for (int i = 0; i <= 6 * 60; ++i) {
      t.push_back(0.013 + i * dt);
      phi.push_back(centre + amplitude * std::exp(sigma * t.back()) * std::cos(omega * t.back() + 0.4));
    }
    const wid::FreeRollGrowth g = wid::free_roll_growth(t, phi, false);
    ASSERT_GE(g.pairs.size(), 9u);
    const double exact = 2.0 * kPi * sigma / omega;  // 0.021 and -0.014 per cycle
    for (const wid::GrowthPair& p : g.pairs) {
      // Parabolic extrema at 60 samples per period: growth to 2e-5 absolute, period to 1e-4 of itself.
      EXPECT_NEAR(p.growth, exact, 2e-5) << "sigma " << sigma << " at t " << p.t;
      EXPECT_NEAR(p.period, period, 1e-4 * period);
      EXPECT_NEAR(p.amplitude, amplitude * std::exp(sigma * p.t), 2e-3 * amplitude * std::exp(sigma * p.t));
    }
    const wid::LimitCycleEstimate e = wid::estimate_limit_cycle(g.pairs);
    EXPECT_TRUE(e.crossings.empty());
    EXPECT_EQ(e.verdict, sigma > 0 ? "growing" : "decaying");
  }
}

TEST(FreeRollGrowth, VanDerPolGrowthAndLimitCycleMatchAveraging) {
  const double eps = 0.05;
  std::vector<wid::GrowthPair> pooled;
  for (const double phi0 : {0.6, 1.3, 3.2}) {  // releases at rest below and above the cycle
    std::vector<double> t, phi;
    van_der_pol(eps, phi0, 6.0, 200, t, phi);
    const wid::FreeRollGrowth g = wid::free_roll_growth(t, phi);
    EXPECT_EQ(g.extrema.front().t, 0.0);  // the release is the first extremum
    ASSERT_GE(g.pairs.size(), 10u);
    for (const wid::GrowthPair& p : g.pairs) {
      // Averaging is first order in eps: its g differs from the true one by O(eps^2) ~ 2.5e-3 per cycle.
      EXPECT_NEAR(p.growth, kPi * eps * (1.0 - p.amplitude * p.amplitude / 4.0), 3e-3) << "a " << p.amplitude;
      pooled.push_back(p);
    }
  }
  const wid::LimitCycleEstimate e = wid::estimate_limit_cycle(pooled);
  EXPECT_EQ(e.degree, 2);
  ASSERT_EQ(e.crossings.size(), 1u);
  EXPECT_EQ(e.verdict, "limit_cycle");
  EXPECT_TRUE(e.crossings[0].stable);
  // The cycle amplitude 2 + O(eps^2); its period 2 pi (1 + eps^2 / 16) = 6.28400.
  EXPECT_NEAR(e.crossings[0].amplitude.value, 2.0, 0.01);
  EXPECT_NEAR(e.crossings[0].period.value, 2.0 * kPi * (1.0 + eps * eps / 16.0), 0.01);
  EXPECT_GT(e.crossings[0].amplitude.std, 0.0);
  EXPECT_LT(e.crossings[0].amplitude.std, 0.05);
}

TEST(FreeRollGrowth, BadInputIsRefused) {
  const std::vector<double> t{0.0, 0.1, 0.2}, phi{1.0, 0.0, -1.0};
  EXPECT_THROW(wid::free_roll_growth(t, std::vector<double>{1.0, 0.0}), std::invalid_argument);
  EXPECT_THROW(wid::free_roll_growth(std::vector<double>{0.0, 0.1}, std::vector<double>{1.0, 0.0}), std::invalid_argument);
  EXPECT_THROW(wid::free_roll_growth(std::vector<double>{0.0, 0.2, 0.1}, phi), std::invalid_argument);
  EXPECT_THROW(wid::free_roll_growth(t, std::vector<double>{1.0, NAN, 0.0}), std::invalid_argument);
  const std::vector<wid::GrowthPair> one{{0.0, 1.0, 0.1, 1.0}};
  EXPECT_THROW(wid::estimate_limit_cycle(one), std::invalid_argument);
  const std::vector<wid::GrowthPair> two{{0.0, 1.0, 0.1, 1.0}, {1.0, 2.0, -0.1, 1.0}};
  EXPECT_THROW(wid::estimate_limit_cycle(two, 4), std::invalid_argument);
  EXPECT_NEAR(wid::estimate_limit_cycle(two).crossings.at(0).amplitude.value, 1.5, 1e-12);
}
