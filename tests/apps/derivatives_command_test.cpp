// wingrock derivatives: a small campaign written with write_campaign (analytic forced responses, cubic
// static curves through a pitchfork, a linear rotary record) gives the exact derivatives, equilibria,
// pitchfork alpha and rotary slope in the JSON; the output folder holds JSON, CSV tables and plots;
// bad campaign files and options exit 2 naming the file or option.

#include "wingrock/derivatives_command.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <numbers>

#include "cli_test_support.hpp"
#include "wingrock/datasets/campaign.hpp"

using namespace wingrock::cli::testing;
namespace fs = std::filesystem;
namespace ds = wingrock::datasets;

namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kDeg = kPi / 180.0;
constexpr double kSpan = 0.3875, kSpeed = 25.0;

ds::RecordConditions conditions(double alpha_deg) {
  ds::RecordConditions c;
  c.alpha = alpha_deg * kDeg;
  c.speed = kSpeed;
  c.density = 1.225;
  c.span = kSpan;
  c.area = 0.211;
  return c;
}

// Truth of the forced records: Cl_beta(alpha) = -0.1 - 0.002 (alpha - 20), Clp_eff = 0.004 (alpha - 20).
double cl_beta(double alpha_deg) { return -0.1 - 0.002 * (alpha_deg - 20); }
double clp_eff(double alpha_deg) { return 0.004 * (alpha_deg - 20); }

// Exact first harmonic + a 3rd harmonic + an optional start-up transient 0.02 (1 - t f / 2)^3 that ends
// exactly after 2 periods: periods 2, 3, ... agree exactly, so the automatic check must drop exactly 2
// and the derivatives are then exact.
ds::Record forced(const std::string& name, double alpha_deg, double f, bool transient) {
  ds::Record r;
  r.name = name;
  r.kind = ds::RecordKind::forced;
  r.conditions = conditions(alpha_deg);
  r.forced = ds::ForcedMotion{1.0 * kDeg, 4.0 * kDeg, f};
  const double dphi = r.forced->amplitude;
  const double cls = cl_beta(alpha_deg) * std::sin(r.conditions.alpha) * dphi;
  const double clc = clp_eff(alpha_deg) * dphi * kPi * f * kSpan / kSpeed;
  std::vector<double> t, phi, cl;
  const double dt = 1.0 / (f * 80);  // 80 samples per period, 8 periods
  for (int i = 0; i <= 8 * 80; ++i) {
    const double ti = i * dt, w = 2 * kPi * f * ti;
    t.push_back(ti);
    phi.push_back(r.forced->phi0 + dphi * std::sin(w));
    cl.push_back(0.002 + cls * std::sin(w) + clc * std::cos(w) + 0.1 * cls * std::sin(3 * w) +
                 (transient && ti * f < 2 ? 0.02 * std::pow(1 - ti * f / 2, 3) : 0.0));
  }
  r.columns = {{"t", t, "s"}, {"phi", phi, "rad"}, {"Cl", cl, "1"}};
  r.provenance.source = "synthetic";
  return r;
}

// Static curve Cl = a phi - 8 phi^3, a = 0.004 (alpha - 22.5): pitchfork at exactly 22.5 deg (slope at 0
// linear in alpha), new zeros at +-sqrt(a / 8) with slope -2a.
ds::Record static_sweep(const std::string& name, double alpha_deg) {
  ds::Record r;
  r.name = name;
  r.kind = ds::RecordKind::static_points;
  r.conditions = conditions(alpha_deg);
  const double a = 0.004 * (alpha_deg - 22.5);
  std::vector<double> phi, cl;
  for (int i = -10; i <= 10; ++i) {
    phi.push_back(0.01 * i);
    cl.push_back(a * phi.back() - 8 * std::pow(phi.back(), 3));
  }
  r.columns = {{"phi", phi, "rad"}, {"Cl", cl, "1"}};
  return r;
}

ds::Record rotary(const std::string& name, double alpha_deg) {
  ds::Record r;
  r.name = name;
  r.kind = ds::RecordKind::rotary;
  r.conditions = conditions(alpha_deg);
  std::vector<double> omega, cl;
  for (int i = -4; i <= 4; ++i) {
    omega.push_back(2.0 * i);  // rad/s
    cl.push_back(0.001 + 0.05 * omega.back() * kSpan / (2 * kSpeed));
  }
  r.columns = {{"omega", omega, "rad/s"}, {"Cl", cl, "1"}};
  return r;
}

bool python_has_matplotlib() {
  const std::string command = std::string(WINGROCK_PYTHON) + " -c 'import matplotlib' >/dev/null 2>&1";
  return std::system(command.c_str()) == 0;
}

std::string write_test_campaign(const TempDir& dir) {
  ds::Campaign c;
  c.description = "derivatives command test";
  c.created_by = "wingrock test";
  c.records = {forced("f15", 15, 1.0, true), forced("f25", 25, 2.0, false), forced("f30", 30, 1.5, true),
               static_sweep("s20", 20), static_sweep("s30", 30), static_sweep("s25", 25), rotary("r25", 25)};
  const std::string path = dir / "campaign.h5";
  ds::write_campaign(path, c);
  return path;
}

}  // namespace

TEST(Derivatives, ExactDerivativesEquilibriaPitchforkAndRotarySlope) {
  TempDir dir("derivatives_exact");
  const std::string campaign = write_test_campaign(dir);
  const RunResult r = run({"derivatives", campaign, "--json", dir / "d.json", "--harmonics", "3", "--quiet"});
  ASSERT_EQ(r.code, 0) << r.err;
  const auto j = read_json(dir / "d.json");
  ASSERT_EQ(j["records"].size(), 3u);
  for (const auto& rec : j["records"]) {
    for (const char* key : {"name", "alpha_deg", "frequency_hz", "amplitude_deg", "phi0_deg", "Cl_beta", "Cl_beta_std",
                            "Clp_eff", "Clp_eff_std"})
      EXPECT_TRUE(rec.contains(key)) << key;
    const double alpha = rec["alpha_deg"].get<double>();
    // Exact periodic signals once the transient is dropped: eq. 9 to rounding (1e-10 absolute).
    EXPECT_NEAR(rec["Cl_beta"].get<double>(), cl_beta(alpha), 1e-10) << rec["name"];
    EXPECT_NEAR(rec["Clp_eff"].get<double>(), clp_eff(alpha), 1e-10) << rec["name"];
    EXPECT_NEAR(rec["Cl_beta_sin_alpha"].get<double>(), cl_beta(alpha) * std::sin(alpha * kDeg), 1e-10);
    EXPECT_NEAR(rec["amplitude_deg"].get<double>(), 4.0, 1e-12);
    EXPECT_EQ(rec["periods_dropped"].get<int>(), rec["name"] == "f25" ? 0 : 2) << rec["name"];
    EXPECT_TRUE(rec["periodic"].get<bool>());
  }
  EXPECT_EQ(j["records"][1]["rotation_sense"], "clockwise");  // Clp_eff > 0 at 25 deg
  EXPECT_EQ(j["records"][0]["rotation_sense"], "counterclockwise");

  ASSERT_EQ(j["static"].size(), 3u);
  EXPECT_DOUBLE_EQ(j["static"][0]["alpha_deg"].get<double>(), 20.0);  // sorted by alpha
  const auto& s25 = j["static"][1];
  EXPECT_EQ(s25["degree"], 3);
  ASSERT_EQ(s25["equilibria"].size(), 3u);
  const double z = std::sqrt(0.01 / 8) / kDeg;  // a = 0.01 at 25 deg
  EXPECT_NEAR(s25["equilibria"][2]["phi_deg"].get<double>(), z, 1e-8);
  EXPECT_NEAR(s25["equilibria"][2]["slope"].get<double>(), -0.02, 1e-10);
  EXPECT_TRUE(s25["equilibria"][2]["stable"].get<bool>());
  EXPECT_FALSE(s25["equilibria"][1]["stable"].get<bool>());
  EXPECT_NEAR(s25["slope_at_zero"].get<double>(), 0.01, 1e-10);
  ASSERT_TRUE(j["pitchfork"].is_object());
  EXPECT_NEAR(j["pitchfork"]["alpha_deg"].get<double>(), 22.5, 1e-8);
  ASSERT_EQ(j["pitchfork"]["new_equilibria"].size(), 2u);

  ASSERT_EQ(j["rotary"].size(), 1u);
  EXPECT_NEAR(j["rotary"][0]["Cl_Omega"].get<double>(), 0.05, 1e-12);
  EXPECT_TRUE(j["rotary"][0]["propelling"].get<bool>());

  EXPECT_NE(r.out.find("f25"), std::string::npos);
  EXPECT_NE(r.out.find("pitchfork: alpha = 22.5"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("propelling"), std::string::npos);
}

TEST(Derivatives, OutputFolderHoldsTablesAndPlots) {
  TempDir dir("derivatives_out");
  const std::string campaign = write_test_campaign(dir);
  const std::string out = dir / "run";
  const RunResult r = run({"derivatives", campaign, "--out", out, "--transient-periods", "4"});
  ASSERT_EQ(r.code, 0) << r.err;
  for (const char* name : {"derivatives.json", "derivatives.csv", "forced_loops.csv", "forced_ellipses.csv",
                           "static_points.csv", "static_curves.csv", "rotary_points.csv"})
    EXPECT_TRUE(fs::exists(fs::path(out) / name)) << name;
  const auto j = read_json(out + "/derivatives.json");
  EXPECT_EQ(j["records"][0]["periods_dropped"], 4);  // user-set count honoured
  EXPECT_EQ(j["provenance"]["command"], "derivatives");
  std::size_t staged = 0;
  for (const auto& e : fs::directory_iterator(dir.path())) staged += e.path().filename().string().find(".tmp-") != std::string::npos;
  EXPECT_EQ(staged, 0u);
  if (!python_has_matplotlib()) GTEST_SKIP() << WINGROCK_PYTHON << " has no matplotlib: plots not checked";
  EXPECT_EQ(r.err.find("warning"), std::string::npos) << r.err;  // every plot script ran
  for (const char* name : {"forced_loops", "derivatives_vs_alpha", "static_curves", "rotary_slopes"})
    for (const char* ext : {".png", ".svg"})
      EXPECT_GT(fs::file_size(fs::path(out) / (std::string(name) + ext)), 1000u) << name << ext;
}

TEST(Derivatives, BadInputExitsTwoNamingTheFileOrOption) {
  TempDir dir("derivatives_bad");
  const std::string junk = dir.write("junk.h5", "not an hdf5 file\n");
  RunResult r = run({"derivatives", junk});
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("junk.h5"), std::string::npos) << r.err;
  r = run({"derivatives", dir / "missing.h5"});
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("missing.h5"), std::string::npos) << r.err;

  const std::string campaign = write_test_campaign(dir);
  r = run({"derivatives", campaign, "--harmonics", "0"});
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("--harmonics"), std::string::npos) << r.err;
  r = run({"derivatives", campaign, "--transient-periods", "1.5"});
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("--transient-periods"), std::string::npos) << r.err;
  r = run({"derivatives", campaign, "--errors", "robust"});
  EXPECT_EQ(r.code, 2);
  r = run({"derivatives", campaign, "--transient-periods", "8"});  // 8-period records: nothing left
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("record 'f15'"), std::string::npos) << r.err;
  EXPECT_EQ(r.err.find('\n'), r.err.size() - 1);  // one line
}
