// Static curves: exact recovery of a polynomial pitchfork curve, zeros and slopes of tanh-shaped
// curves (the shape of seed 002 Fig. 5) against their analytic values, the pitchfork alpha across a
// family, coverage of the delta-method uncertainties under noise, and bad input.

#include "wingrock/identification/static_curve.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>
#include <stdexcept>
#include <vector>

namespace wid = wingrock::identification;

namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

std::vector<double> linspace(double a, double b, int n) {
  std::vector<double> x(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) x[static_cast<std::size_t>(i)] = a + (b - a) * i / (n - 1);
  return x;
}

// Cl = -k phi + c tanh(phi / w) with c = r k w: slope at 0 is k (r - 1); for r > 1 two more zeros at
// phi = +-w u, tanh(u) = u / r, slope there -k + (c / w) sech^2(u).
struct TanhCurve {
  double k = 0.05, w = 6.0 * kDeg, r = 1.0;
  double operator()(double phi) const { return -k * phi + r * k * w * std::tanh(phi / w); }
  double slope(double phi) const { return -k + r * k / std::pow(std::cosh(phi / w), 2); }
  double outer_zero() const {  // bisection of tanh(u) - u / r on (0, 3]
    double a = 1e-6, b = 3.0;
    for (int i = 0; i < 200; ++i) {
      const double m = 0.5 * (a + b);
      ((std::tanh(m) - m / r) > 0 ? a : b) = m;
    }
    return 0.5 * (a + b) * w;
  }
};

wid::StaticCurveFit fit_tanh(const TanhCurve& curve, double noise = 0.0, unsigned seed = 0) {
  const auto phi = linspace(-9 * kDeg, 9 * kDeg, 37);
  std::vector<double> cl;
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> n01(0.0, 1.0);
  for (double p : phi) cl.push_back(curve(p) + noise * n01(rng));
  wid::StaticCurveOptions options;
  options.odd = true;
  options.max_degree = 9;
  return wid::fit_static_curve(phi, cl, options);
}

}  // namespace

// Cl = 0.02 phi - 8 phi^3 + 0.001 phi^2 is a polynomial of degree 3: BIC must select degree 3 (exact fit,
// higher degrees only cost) and the zeros/slopes are those of the cubic, to rounding (1e-10).
TEST(StaticCurve, CubicIsRecoveredExactly) {
  const auto phi = linspace(-0.1, 0.1, 21);
  std::vector<double> cl;
  for (double p : phi) cl.push_back(0.02 * p + 0.001 * p * p - 8 * p * p * p);
  const wid::StaticCurveFit f = wid::fit_static_curve(phi, cl);
  EXPECT_EQ(f.degree, 3);
  // Roots of -8 p^2 + 0.001 p + 0.02 = 0 and p = 0.
  const double disc = std::sqrt(0.001 * 0.001 + 4 * 8 * 0.02);
  const double roots[3] = {(-0.001 + disc) / -16.0, 0.0, (-0.001 - disc) / -16.0};
  ASSERT_EQ(f.equilibria.size(), 3u);
  for (int i = 0; i < 3; ++i) {
    const double p = roots[i];
    EXPECT_NEAR(f.equilibria[i].phi.value, p, 1e-10) << i;
    EXPECT_NEAR(f.equilibria[i].slope.value, 0.02 + 0.002 * p - 24 * p * p, 1e-10) << i;
    EXPECT_EQ(f.equilibria[i].stable, i != 1);
  }
  EXPECT_NEAR(f.slope_at_zero.value, 0.02, 1e-10);
  EXPECT_LT(f.residual_rms, 1e-15);
}

// tanh curves on |phi| <= 1.5 w, odd polynomial degree 9 (selected by BIC among 1..9 on noise-free data).
// Reference errors of the same least-squares fit in numpy (lstsq), r = 0.8..1.3: slope at 0 within
// 4.0e-5, outer zeros within 0.0030 deg, slopes there within 4e-5. Tolerances 1e-4, 0.01 deg, 1e-4.
TEST(StaticCurve, TanhZerosAndSlopesMatchTheAnalyticCurve) {
  for (double r : {0.8, 0.9, 1.1, 1.2, 1.3}) {
    TanhCurve curve;
    curve.r = r;
    const wid::StaticCurveFit f = fit_tanh(curve);
    EXPECT_EQ(f.degree, 9) << r;
    EXPECT_NEAR(f.slope_at_zero.value, curve.k * (r - 1), 1e-4) << r;
    if (r < 1) {
      ASSERT_EQ(f.equilibria.size(), 1u) << r;
      EXPECT_NEAR(f.equilibria[0].phi.value, 0.0, 1e-12);
      EXPECT_TRUE(f.equilibria[0].stable);
    } else {
      ASSERT_EQ(f.equilibria.size(), 3u) << r;
      const double z = curve.outer_zero();
      EXPECT_NEAR(f.equilibria[0].phi.value, -z, 0.01 * kDeg) << r;
      EXPECT_NEAR(f.equilibria[2].phi.value, z, 0.01 * kDeg) << r;
      EXPECT_NEAR(f.equilibria[2].slope.value, curve.slope(z), 1e-4) << r;
      EXPECT_TRUE(f.equilibria[0].stable);
      EXPECT_FALSE(f.equilibria[1].stable);
      EXPECT_TRUE(f.equilibria[2].stable);
    }
  }
}

// r(alpha) = 1 + (alpha - 27 deg) / 10 deg: slope at 0 = k (r - 1) changes sign at exactly 27 deg and is
// linear in alpha, so interpolation adds nothing; the fit's slope errors (~3-4e-5, same sign at both
// brackets, see above) shift the crossing by ~0.006 deg. Tolerance 0.02 deg.
TEST(StaticCurve, PitchforkAlphaAndTheNewEquilibria) {
  std::vector<double> alpha;
  std::vector<wid::StaticCurveFit> curves;
  for (double a : {30.0, 24.0, 26.0, 28.0, 29.0}) {  // any order
    TanhCurve curve;
    curve.r = 1 + (a - 27.0) / 10.0;
    alpha.push_back(a * kDeg);
    curves.push_back(fit_tanh(curve));
  }
  const auto pf = wid::find_pitchfork(alpha, curves);
  ASSERT_TRUE(pf.has_value());
  EXPECT_NEAR(pf->alpha.value / kDeg, 27.0, 0.02);
  EXPECT_DOUBLE_EQ(pf->alpha_below, 26.0 * kDeg);
  EXPECT_DOUBLE_EQ(pf->alpha_above, 28.0 * kDeg);
  TanhCurve above;
  above.r = 1.1;
  ASSERT_EQ(pf->new_equilibria.size(), 2u);
  EXPECT_NEAR(pf->new_equilibria[1].phi.value, above.outer_zero(), 0.01 * kDeg);
  EXPECT_NEAR(pf->new_equilibria[0].phi.value, -above.outer_zero(), 0.01 * kDeg);
  for (const auto& e : pf->new_equilibria) EXPECT_TRUE(e.stable);
  // No sign change: no pitchfork.
  const std::vector<double> two{24 * kDeg, 26 * kDeg};
  const std::vector<wid::StaticCurveFit> stable_only{curves[1], curves[2]};
  EXPECT_FALSE(wid::find_pitchfork(two, stable_only).has_value());
}

// Noise 1e-5 (Cl of order 1e-3 in the data range) on the r = 1.3 curve, 20 seeds, degree 7 fixed (odd):
// the delta-method std must cover the error of the outer zero and of the slope at zero (3 std plus
// the noise-free approximation error of degree 7 from numpy: 0.0041 deg, 2.1e-4 in slope).
TEST(StaticCurve, DeltaMethodUncertaintiesCoverNoise) {
  TanhCurve curve;
  curve.r = 1.3;
  const double z = curve.outer_zero();
  for (unsigned seed = 1; seed <= 20; ++seed) {
    const auto phi = linspace(-9 * kDeg, 9 * kDeg, 37);
    std::vector<double> cl;
    std::mt19937_64 rng(seed);
    std::normal_distribution<double> n01(0.0, 1.0);
    for (double p : phi) cl.push_back(curve(p) + 1e-5 * n01(rng));
    wid::StaticCurveOptions options;
    options.odd = true;
    options.degree = 7;
    const wid::StaticCurveFit f = wid::fit_static_curve(phi, cl, options);
    ASSERT_EQ(f.equilibria.size(), 3u) << seed;
    const auto& outer = f.equilibria[2];
    EXPECT_GT(outer.phi.std, 0.0);
    EXPECT_LT(std::abs(outer.phi.value - z), 3 * outer.phi.std + 0.0041 * kDeg) << seed;
    EXPECT_LT(std::abs(f.slope_at_zero.value - curve.k * 0.3), 3 * f.slope_at_zero.std + 2.1e-4) << seed;
    // sigma_phi* = sigma_fit(phi*) / |slope| by definition.
    EXPECT_NEAR(outer.phi.std, f.value(outer.phi.value).std / std::abs(outer.slope.value), 1e-15);
  }
}

TEST(StaticCurve, RejectsBadInput) {
  const std::vector<double> phi{0.0, 0.1, 0.2}, cl{0.0, 0.01, 0.02};
  wid::StaticCurveOptions options;
  options.degree = 3;  // 4 coefficients from 3 distinct points
  EXPECT_THROW(wid::fit_static_curve(phi, cl, options), std::invalid_argument);
  options.degree = 2;
  options.odd = true;
  EXPECT_NE(options.validate().find("odd"), std::string::npos);
  const std::vector<double> nan_cl{0.0, std::nan(""), 0.02};
  EXPECT_THROW(wid::fit_static_curve(phi, nan_cl), std::invalid_argument);
  const std::vector<double> short_cl{0.0, 0.01};
  EXPECT_THROW(wid::fit_static_curve(phi, short_cl), std::invalid_argument);
}
