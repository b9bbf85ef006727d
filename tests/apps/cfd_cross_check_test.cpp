// The pipeline's CFD cross-check on a store whose free records have known limit cycles: at alpha 25 deg
// releases of a scaled van der Pol oscillator (first-order averaging: the stable cycle at 2 x scale, period
// 2 pi / omega (1 + eps^2 / 16)), at alpha 15 deg an exactly damped linear oscillator released at rest
// (decays). The comparison with ROM predictions: relative errors against the tolerances, and the onset
// bracket for a ROM onset between and outside the CFD alphas.

#include "wingrock/cfd_cross_check.hpp"

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <numbers>

namespace ds = wingrock::datasets;
using nlohmann::json;
using wingrock::cli::cfd_limit_cycles;
using wingrock::cli::compare_with_rom;

namespace {

constexpr double kPi = std::numbers::pi, kDeg = kPi / 180.0;
constexpr double kOmega = 2.0 * kPi * 4.0, kEps = 0.05, kScale = 10.0 * kDeg;  // cycle: 20 deg at ~4 Hz

ds::Record free_record(const std::string& name, double alpha_deg, std::vector<double> t, std::vector<double> phi) {
  ds::Record r;
  r.name = name;
  r.kind = ds::RecordKind::free;
  r.conditions.alpha = alpha_deg * kDeg;
  const std::size_t n = t.size();
  r.columns = {{"t", std::move(t), "s"}, {"phi", std::move(phi), "rad"}, {"p", std::vector<double>(n, 0.0), "rad/s"},
               {"Cl", std::vector<double>(n, 0.0), "1"}};
  return r;
}

// x'' - eps (1 - x^2) x' + x = 0 in tau = omega t, from x0 at rest, phi = scale x; RK4, 100 steps per cycle.
ds::Record van_der_pol_release(double x0, double cycles) {
  const double h = 2.0 * kPi / 100.0;
  std::array<double, 2> y{x0, 0.0};
  auto f = [](const std::array<double, 2>& s) { return std::array<double, 2>{s[1], kEps * (1.0 - s[0] * s[0]) * s[1] - s[0]}; };
  std::vector<double> t{0.0}, phi{kScale * x0};
  for (int i = 1; i <= static_cast<int>(cycles * 100); ++i) {
    const auto k1 = f(y);
    const auto k2 = f({y[0] + 0.5 * h * k1[0], y[1] + 0.5 * h * k1[1]});
    const auto k3 = f({y[0] + 0.5 * h * k2[0], y[1] + 0.5 * h * k2[1]});
    const auto k4 = f({y[0] + h * k3[0], y[1] + h * k3[1]});
    for (int v = 0; v < 2; ++v) y[v] += h / 6.0 * (k1[v] + 2.0 * k2[v] + 2.0 * k3[v] + k4[v]);
    t.push_back(i * h / kOmega);
    phi.push_back(kScale * y[0]);
  }
  return free_record("free_a25_p" + std::to_string(static_cast<int>(x0 * 10)), 25.0, t, phi);
}

ds::Campaign store() {
  ds::Campaign c;
  c.records.push_back(van_der_pol_release(0.6, 6.0));
  c.records.push_back(van_der_pol_release(3.2, 6.0));
  // Damped, released from 5 deg at rest: phi = A e^{-z w t} (cos wd t + z / sqrt(1 - z^2) sin wd t).
  const double z = 0.01, wd = kOmega * std::sqrt(1.0 - z * z);
  std::vector<double> t, phi;
  for (int i = 0; i <= 400; ++i) {
    t.push_back(i * 0.0025);
    phi.push_back(5.0 * kDeg * std::exp(-z * kOmega * t.back()) * (std::cos(wd * t.back()) + z / std::sqrt(1.0 - z * z) * std::sin(wd * t.back())));
  }
  c.records.push_back(free_record("free_a15_p5", 15.0, t, phi));
  c.records.back().provenance.compute_seconds = 1800.0;  // 1 s simulated (401 samples of 2.5 ms)
  return c;
}

}  // namespace

TEST(CfdCrossCheck, LimitCyclesFromReleasesMatchTheExactOscillators) {
  const json cycles = cfd_limit_cycles(store());
  ASSERT_EQ(cycles.size(), 2u);
  const json& low = cycles[0];
  const json& high = cycles[1];
  EXPECT_NEAR(low["alpha_deg"].get<double>(), 15.0, 1e-9);
  EXPECT_EQ(low["verdict"], "decaying");
  EXPECT_EQ(low["equilibrium"], "decays");
  // Growth per cycle of the damped oscillator: -2 pi z / sqrt(1 - z^2), exactly, for every pair.
  for (const json& p : low["pairs"]) EXPECT_NEAR(p["growth_per_cycle"].get<double>(), -2.0 * kPi * 0.01 / std::sqrt(1 - 1e-4), 2e-4);
  EXPECT_NEAR(high["alpha_deg"].get<double>(), 25.0, 1e-9);
  EXPECT_EQ(high["verdict"], "limit_cycle");
  EXPECT_EQ(high["equilibrium"], "grows");
  EXPECT_EQ(high["records"].size(), 2u);
  // Averaging: 2 x 10 deg to O(eps^2); the period 2 pi / omega (1 + eps^2 / 16).
  EXPECT_NEAR(high["amplitude_deg"].get<double>(), 20.0, 0.1);
  EXPECT_NEAR(high["frequency_hz"].get<double>(), 4.0 / (1.0 + kEps * kEps / 16.0), 0.01);
  EXPECT_GT(high["amplitude_sigma_deg"].get<double>(), 0.0);
}

TEST(CfdCrossCheck, ComparisonWithTheRomGivesErrorsAndTheOnsetBracket) {
  const json cycles = cfd_limit_cycles(store());
  const double cfd_amp = cycles[1]["amplitude_deg"].get<double>(), cfd_f = cycles[1]["frequency_hz"].get<double>();
  const json predictions = json::array({
      {{"alpha_deg", 25.0}, {"phi0_deg", 6.0}, {"amplitude_deg", 1.10 * cfd_amp}, {"frequency_hz", 0.95 * cfd_f}, {"attractor", "limit_cycle"}},
      {{"alpha_deg", 25.0}, {"phi0_deg", 32.0}, {"amplitude_deg", 3.0 * cfd_amp}, {"frequency_hz", cfd_f}, {"attractor", "limit_cycle"}},
      {{"alpha_deg", 15.0}, {"phi0_deg", 5.0}, {"amplitude_deg", 0.0}, {"frequency_hz", nullptr}, {"attractor", "equilibrium"},
       {"integration_s", 0.003}, {"duration_s", 60.0}},
  });
  const json cmp = compare_with_rom(cycles, predictions, 20.0);
  ASSERT_EQ(cmp["rows"].size(), 2u);
  const json& r = cmp["rows"][1];
  // The ROM cycle closest to the CFD's is chosen: 10 % and 5 % off, within 15 % and 10 %.
  EXPECT_NEAR(r["amplitude_error"].get<double>(), 0.10, 1e-12);
  EXPECT_NEAR(r["frequency_error"].get<double>(), 0.05, 1e-12);
  EXPECT_TRUE(r["amplitude_within"].get<bool>());
  EXPECT_TRUE(r["frequency_within"].get<bool>());
  EXPECT_FALSE(cmp["rows"][0].contains("amplitude_within"));  // no CFD cycle at 15 deg: nothing to compare
  EXPECT_TRUE(cmp["onset"]["bracketed"].get<bool>());
  // An onset above the growing CFD alpha, or below both, is not bracketed.
  EXPECT_FALSE(compare_with_rom(cycles, predictions, 27.0)["onset"]["bracketed"].get<bool>());
  EXPECT_FALSE(compare_with_rom(cycles, predictions, 10.0)["onset"]["bracketed"].get<bool>());
  // The cost of the ROM release against the CFD release (only the 15-deg record has compute_seconds):
  // (1800 s / 1.0025 s) / (0.003 s / 60 s) per simulated second.
  ASSERT_EQ(cmp["speed"].size(), 3u);  // every release with a ROM release at its condition
  for (const json& e : cmp["speed"]) {
    if (e["record"] != "free_a15_p5") {
      EXPECT_TRUE(e["ratio_per_simulated_second"].is_null()) << e;  // no compute_seconds, no ratio
      continue;
    }
    EXPECT_NEAR(e["ratio_per_simulated_second"].get<double>(), (1800.0 / 1.0025) / (0.003 / 60.0), 1e-6);
  }
  // A tighter tolerance flags the same ROM.
  const json tight = compare_with_rom(cycles, predictions, 20.0, {0.05, 0.02});
  EXPECT_FALSE(tight["rows"][1]["amplitude_within"].get<bool>());
  EXPECT_FALSE(tight["rows"][1]["frequency_within"].get<bool>());
}

// The release angle: a wingrock run's stored case names it (theta0_deg of its free-roll node), which the
// history, starting one step after the release, does not; other records give their first phi.
TEST(CfdCrossCheck, ReleaseAngleFromTheStoredCaseElseTheHistory) {
  ds::Record r = free_record("free_a20_p5", 20.0, {0.0055, 0.011}, {4.938104 * kDeg, 4.75 * kDeg});
  EXPECT_NEAR(wingrock::cli::release_angle_deg(r), 4.938104, 1e-9);
  r.provenance.case_toml = "[motion.wing]\nlaw = 'free_roll'\ntheta0_deg = 5.0\ninertia_kg_m2 = 0.044\n"
                           "[motion.flap]\nlaw = 'fixed'\ntheta0_deg = 2.0\n";
  EXPECT_EQ(wingrock::cli::release_angle_deg(r), 5.0);
  r.provenance.case_toml = "not [ toml";
  EXPECT_NEAR(wingrock::cli::release_angle_deg(r), 4.938104, 1e-9);
}
