// Rotary slopes: exact on linear data, the standard error equal to the textbook simple-regression
// formula s / sqrt(Sxx), the reduced rate Omega b / (2 V), and bad input.

#include "wingrock/identification/rotary_slope.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <stdexcept>
#include <vector>

namespace wid = wingrock::identification;

TEST(RotarySlope, ReducedRateAndExactLine) {
  const std::vector<double> omega{-6.0, -3.0, 0.0, 2.0, 5.0, 9.0};  // rad/s
  const auto hat = wid::reduced_rotation_rate(omega, 0.3875, 25.0);
  ASSERT_EQ(hat.size(), omega.size());
  for (std::size_t i = 0; i < omega.size(); ++i) EXPECT_DOUBLE_EQ(hat[i], omega[i] * 0.3875 / 50.0);
  std::vector<double> cl;
  for (double h : hat) cl.push_back(-0.003 + 0.041 * h);
  const wid::RotarySlope s = wid::fit_rotary_slope(hat, cl);
  EXPECT_NEAR(s.slope.value, 0.041, 1e-12);  // exact line: rounding only
  EXPECT_NEAR(s.intercept.value, -0.003, 1e-14);
  EXPECT_LT(s.slope.std, 1e-12);
  EXPECT_TRUE(s.propelling());
  EXPECT_EQ(s.samples, 6u);
}

// Noisy line: slope and std against the closed-form simple linear regression
//   b = Sxy / Sxx, s^2 = SSR / (n - 2), std(b) = s / sqrt(Sxx), std(a) = s sqrt(1/n + xbar^2 / Sxx).
TEST(RotarySlope, StandardErrorsMatchTheTextbookFormula) {
  std::mt19937_64 rng(5);
  std::normal_distribution<double> noise(0.0, 2e-4);
  std::vector<double> x, y;
  for (int i = 0; i < 15; ++i) {
    x.push_back(-0.05 + 0.1 * i / 14.0 + 0.01);
    y.push_back(0.002 - 0.03 * x.back() + noise(rng));
  }
  const double n = static_cast<double>(x.size());
  double xbar = 0, ybar = 0;
  for (std::size_t i = 0; i < x.size(); ++i) xbar += x[i] / n, ybar += y[i] / n;
  double sxx = 0, sxy = 0;
  for (std::size_t i = 0; i < x.size(); ++i) sxx += (x[i] - xbar) * (x[i] - xbar), sxy += (x[i] - xbar) * (y[i] - ybar);
  const double b = sxy / sxx, a = ybar - b * xbar;
  double ssr = 0;
  for (std::size_t i = 0; i < x.size(); ++i) ssr += std::pow(y[i] - a - b * x[i], 2);
  const double s = std::sqrt(ssr / (n - 2));
  const wid::RotarySlope fit = wid::fit_rotary_slope(x, y);
  EXPECT_NEAR(fit.slope.value, b, 1e-12);
  EXPECT_NEAR(fit.intercept.value, a, 1e-14);
  EXPECT_NEAR(fit.slope.std, s / std::sqrt(sxx), 1e-9 * s / std::sqrt(sxx));
  EXPECT_NEAR(fit.intercept.std, s * std::sqrt(1 / n + xbar * xbar / sxx), 1e-9 * s);
  EXPECT_FALSE(fit.propelling());
}

TEST(RotarySlope, RejectsBadInput) {
  const std::vector<double> same{0.1, 0.1, 0.1}, cl{0.0, 0.1, 0.2};
  EXPECT_THROW(wid::fit_rotary_slope(same, cl), std::invalid_argument);
  const std::vector<double> two{0.1, 0.2};
  EXPECT_THROW(wid::fit_rotary_slope(two, cl), std::invalid_argument);
  EXPECT_THROW(wid::reduced_rotation_rate(two, 0.0, 25.0), std::invalid_argument);
  const std::vector<double> nan_cl{0.0, std::nan(""), 0.2}, x{0.0, 0.1, 0.2};
  EXPECT_THROW(wid::fit_rotary_slope(x, nan_cl), std::invalid_argument);
}
