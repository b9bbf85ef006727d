#include "wingrock/fullorder/convective_flux.hpp"

#include <cmath>

#include <gtest/gtest.h>

namespace wingrock::fullorder {
namespace {

constexpr double kGamma = 1.4;
const ConvectiveFluxOptions kOptions{};

Vec3 unit(double x, double y, double z) {
  const double r = std::sqrt(x * x + y * y + z * z);
  return {x / r, y / r, z / r};
}

void expect_near(const FlowVector& a, const FlowVector& b, double tol, const char* what) {
  for (int k = 0; k < kFlowVariables; ++k) EXPECT_NEAR(a[k], b[k], tol * (1.0 + std::abs(b[k]))) << what << " " << k;
}

class Schemes : public ::testing::TestWithParam<const char*> {};

// Consistency F(W, W, n) = physical flux, on a fixed and a moving face (reference: euler_flux, exact).
TEST_P(Schemes, ConsistentWithThePhysicalFlux) {
  const auto scheme = make_convective_flux(GetParam(), kOptions, kGamma);
  const FlowVector w{1.2, 25.0, -3.0, 4.0, 101325.0};
  const Vec3 n = unit(0.3, -0.8, 0.5);
  for (double vg : {0.0, 7.5}) expect_near(scheme->flux(w, w, n, vg), euler_flux(w, n, vg, kGamma), 1e-14, "consistency");
}

// Conservation: the flux leaving one cell enters the other, F(L, R, n) = -F(R, L, -n) (exact).
TEST_P(Schemes, Conservative) {
  const auto scheme = make_convective_flux(GetParam(), kOptions, kGamma);
  const FlowVector wl{1.2, 25.0, -3.0, 4.0, 101325.0}, wr{1.1, 20.0, 2.0, -1.0, 98000.0};
  const Vec3 n = unit(1.0, 0.4, -0.2), minus{-n[0], -n[1], -n[2]};
  const FlowVector f = scheme->flux(wl, wr, n, 3.0), g = scheme->flux(wr, wl, minus, -3.0);
  for (int k = 0; k < kFlowVariables; ++k) EXPECT_NEAR(f[k], -g[k], 1e-12 * (1.0 + std::abs(f[k]))) << k;
}

// Supersonic flow from left to right: the upwind flux is the left state's physical flux (exact for both).
TEST_P(Schemes, SupersonicUpwinding) {
  const auto scheme = make_convective_flux(GetParam(), kOptions, kGamma);
  const FlowVector wl{1.0, 800.0, 10.0, 0.0, 1.0e5}, wr{0.8, 700.0, -5.0, 3.0, 0.9e5};  // M ~ 2.1 and ~2.1
  const Vec3 n{1.0, 0.0, 0.0};
  expect_near(scheme->flux(wl, wr, n, 0.0), euler_flux(wl, n, 0.0, kGamma), 1e-12, "supersonic");
}

// A stationary contact (density jump, equal pressure, zero normal velocity) is resolved exactly: no mass
// flux, momentum flux p n (reference: the exact Riemann solution is the initial state).
TEST_P(Schemes, StationaryContactHasNoMassFlux) {
  const auto scheme = make_convective_flux(GetParam(), kOptions, kGamma);
  const FlowVector wl{1.2, 0.0, 5.0, 0.0, 1.0e5}, wr{0.6, 0.0, 5.0, 0.0, 1.0e5};
  const FlowVector f = scheme->flux(wl, wr, {1.0, 0.0, 0.0}, 0.0);
  EXPECT_NEAR(f[0], 0.0, 1e-12);
  EXPECT_NEAR(f[1], 1.0e5, 1e-7);
  EXPECT_NEAR(f[2], 0.0, 1e-9);
  EXPECT_NEAR(f[4], 0.0, 1e-7);
}

// Galilean consistency of the ALE form: a face moving with the flow sees the same mass flux as a fixed
// face in the flow minus the face speed (both sides shifted). Reference: the fixed-face flux, exact.
TEST_P(Schemes, MovingFaceEqualsShiftedFlowMassFlux) {
  const auto scheme = make_convective_flux(GetParam(), kOptions, kGamma);
  const FlowVector wl{1.2, 30.0, 0.0, 0.0, 101325.0}, wr{1.15, 26.0, 0.0, 0.0, 100000.0};
  const double vg = 10.0;
  const FlowVector sl{1.2, 20.0, 0.0, 0.0, 101325.0}, sr{1.15, 16.0, 0.0, 0.0, 100000.0};
  const Vec3 n{1.0, 0.0, 0.0};
  EXPECT_NEAR(scheme->flux(wl, wr, n, vg)[0], scheme->flux(sl, sr, n, 0.0)[0], 1e-9);
}

INSTANTIATE_TEST_SUITE_P(Registry, Schemes, ::testing::Values("roe", "ausm+up"),
                         [](const auto& info) { return std::string(info.param) == "roe" ? "roe" : "ausm_up"; });

TEST(ConvectiveFluxRegistry, UnknownNameListsTheAvailable) {
  try {
    make_convective_flux("hllc", kOptions, kGamma);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("roe, ausm+up"), std::string::npos) << e.what();
  }
}

// LM-Roe: at M = 0.07 the dissipation of a pure normal-velocity jump shrinks with M (Rieper 2011): the
// pressure part of the momentum dissipation is O(rho c M du) instead of O(rho c du).
TEST(RoeFlux, LowMachCorrectionScalesAcousticDissipation) {
  const FlowVector wl{1.225, 24.0, 0.0, 0.0, 101325.0}, wr{1.225, 26.0, 0.0, 0.0, 101325.0};
  ConvectiveFluxOptions plain;
  plain.low_mach = false;
  const Vec3 n{1.0, 0.0, 0.0};
  const double central = 0.5 * (euler_flux(wl, n, 0, kGamma)[1] + euler_flux(wr, n, 0, kGamma)[1]);
  const double d_plain = central - roe_flux(wl, wr, n, 0.0, kGamma, plain)[1];
  const double d_lm = central - roe_flux(wl, wr, n, 0.0, kGamma, kOptions)[1];
  const double mach = 25.0 / std::sqrt(kGamma * 101325.0 / 1.225);
  EXPECT_NEAR(d_lm / d_plain, mach, 0.15 * mach);  // the convective part of the dissipation is unscaled
}

}  // namespace
}  // namespace wingrock::fullorder
