// wingrock identify: campaigns written with write_campaign from synthetic records of known models
// (identification/synthetic_records.hpp); each family identified, the written model loaded with
// rom::load_model_file and run by `wingrock bifurcate` in-process, with the Hopf point of the identified
// model against the exact one of the truth; JSON shape, hold-outs, plots; bad inputs.

#include "wingrock/identify_command.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <numbers>

#include "cli_test_support.hpp"
#include "wingrock/datasets/campaign.hpp"
#include "wingrock/identification/synthetic_records.hpp"
#include "wingrock/rom/derivative_model.hpp"
#include "wingrock/rom/lag_model.hpp"
#include "wingrock/rom/model_file.hpp"
#include "wingrock/rom/polynomial_model.hpp"

using namespace wingrock::cli::testing;
using nlohmann::json;
namespace fs = std::filesystem;
namespace id = wingrock::identification;
namespace rom = wingrock::rom;
namespace ds = wingrock::datasets;

namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

// The rig of cli_test_support.hpp (p_hat = 0.01 s * p, q S b / Ixx = 480 s^-2).
rom::RigParameters test_rig() {
  rom::RigParameters r;
  r.inertia = 0.04;
  r.span = 0.4;
  r.area = 0.2;
  r.density = 1.2;
  r.speed = 20.0;
  return r;
}

// Forced records at 1 and 2 Hz (amplitudes 10 and 20 deg) and a static sweep at each alpha.
// Static points at `static_phi` (default -40 .. 40 deg by 5 deg).
std::vector<ds::Record> records_of(const rom::RollModel& truth, const rom::RigParameters& rig,
                                   const std::vector<double>& alphas_deg, const id::SyntheticNoise& noise = {},
                                   double sample_interval = 0.005, std::vector<double> static_phi = {}) {
  std::vector<ds::Record> out;
  std::vector<double> phi = static_phi;
  if (phi.empty())
    for (int k = -8; k <= 8; ++k) phi.push_back(5.0 * k * kDeg);
  for (double a : alphas_deg) {
    out.push_back(id::synthesize_static_record(truth, rig, a * kDeg, phi, noise));
    for (auto [f, amplitude] : {std::pair{1.0, 10.0}, std::pair{2.0, 20.0}, std::pair{1.0, 20.0}}) {
      id::ForcedRecordSpec spec;
      spec.alpha = a * kDeg;
      spec.amplitude = amplitude * kDeg;
      spec.frequency = f;
      spec.duration = 2.0;
      spec.sample_interval = sample_interval;
      out.push_back(id::synthesize_forced_record(truth, rig, spec, noise));
    }
  }
  return out;
}

std::string write_campaign_file(const TempDir& dir, const std::vector<ds::Record>& records,
                                const std::string& name = "campaign.h5") {
  ds::Campaign c;
  c.description = "synthetic campaign of the identify tests";
  c.records = records;
  ds::write_campaign(dir.path() / name, c);
  return dir / name;
}

// The alpha of the first special point of `type` in a bifurcate summary; NaN when there is none.
double first_alpha_of_type(const json& summary, const std::string& type) {
  for (const auto& sp : summary["special_points"])
    if (sp["type"] == type) return sp["alpha"].get<double>();
  return std::nan("");
}

std::string criticality_of_first(const json& summary, const std::string& type) {
  for (const auto& sp : summary["special_points"])
    if (sp["type"] == type) return sp["criticality"].get<std::string>();
  return "";
}

bool python_has_matplotlib() {
  const std::string command = std::string(WINGROCK_PYTHON) + " -c 'import matplotlib' >/dev/null 2>&1";
  return std::system(command.c_str()) == 0;
}

double json_value_at(const json& parameter, double alpha_deg) {
  for (const auto& e : parameter)
    if (std::abs(e["alpha_deg"].get<double>() - alpha_deg) < 1e-6) return e["value"].get<double>();
  return std::nan("");
}

}  // namespace

TEST(Identify, DerivativeModelFromNoiselessDataRunsInBifurcate) {
  // Truth: Cl = Cl_phi(alpha) phi + Clp(alpha) p_hat, linear in alpha between 15 and 25 deg. The rig's
  // damping 480 * 0.01 * Clp vanishes where Clp = 0: alpha_H = 15 + 10 * 0.3 / 0.45 = 21.6667 deg.
  TempDir dir("identify_derivative");
  const auto table = [](double a, double b) {
    return rom::AlphaCoefficient::table(rom::Table1D({15 * kDeg, 25 * kDeg}, {a, b}, rom::Interpolation::linear,
                                                     rom::OutOfRange::clamp));
  };
  const rom::DerivativeModel truth(rom::AlphaCoefficient::scalar(0.0), table(-0.05, -0.02), table(-0.3, 0.15));
  const std::string campaign = write_campaign_file(dir, records_of(truth, test_rig(), {15.0, 25.0}));
  const RunResult r = run({"identify", campaign, "--model", "derivative", "--out", dir / "m.toml", "--json",
                           dir / "j.json", "-q"});
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("Clp = "), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("model written to"), std::string::npos) << r.out;

  const rom::ModelDefinition m = rom::load_model_file(dir / "m.toml");
  ASSERT_EQ(m.model->kind(), "derivative");
  EXPECT_EQ(m.rig.inertia, 0.04);
  EXPECT_EQ(m.rig.speed, 20.0);
  const auto& d = dynamic_cast<const rom::DerivativeModel&>(*m.model);
  ASSERT_TRUE(d.cl_p().is_table());
  // Equation error on exact data of the same form: coefficients to 1e-9 (p exact; round-off level).
  EXPECT_NEAR(d.cl_p().tabulated()->values()[0], -0.3, 1e-9);
  EXPECT_NEAR(d.cl_p().tabulated()->values()[1], 0.15, 1e-9);
  EXPECT_NEAR(d.cl_phi().tabulated()->values()[1], -0.02, 1e-9);
  EXPECT_NE(m.resolved_toml.find("[fit]"), std::string::npos);  // the report travels with the model

  const json j = read_json(dir / "j.json");
  EXPECT_EQ(j["model"], "derivative");
  for (const char* key : {"parameters", "correlations", "nrmse", "holdout_nrmse", "aic", "bic", "records", "warnings"})
    EXPECT_TRUE(j.contains(key)) << key;
  ASSERT_EQ(j["parameters"]["Clp"].size(), 2u);
  EXPECT_NEAR(json_value_at(j["parameters"]["Clp"], 15.0), -0.3, 1e-9);
  EXPECT_TRUE(j["parameters"]["Clp"][0].contains("std"));
  EXPECT_EQ(j["records"].size(), 8u);
  EXPECT_TRUE(j["records"][0].contains("nrmse"));
  EXPECT_FALSE(j["records"][0]["holdout"].get<bool>());
  EXPECT_TRUE(j["holdout_nrmse"].is_null());  // nothing held out
  EXPECT_EQ(j["correlations"][0]["matrix"].size(), 3u);

  const RunResult b = run({"bifurcate", dir / "m.toml", "--from", "15", "--to", "25", "--no-cycles", "--json",
                           dir / "b.json", "-q"});
  ASSERT_EQ(b.code, 0) << b.err;
  // Exact Hopf of the truth 21.6667 deg; the identified coefficients match to 1e-9, so 1e-4 deg.
  EXPECT_NEAR(first_alpha_of_type(read_json(dir / "b.json"), "hopf"), 15.0 + 10.0 * 0.3 / 0.45, 1e-4) << b.out;
}

TEST(Identify, PolynomialModelKeepsTheHopfPointAndValidatesOnHeldOutRecords) {
  // Truth: hopf_model() of cli_test_support.hpp, Cl = -0.1 phi + 0.01 (alpha_deg - 20) p_hat - phi^2 p_hat:
  // supercritical Hopf exactly at 20 deg.
  TempDir dir("identify_polynomial");
  const rom::ModelDefinition truth = rom::parse_model(hopf_model());
  const std::string campaign = write_campaign_file(dir, records_of(*truth.model, truth.rig, {15.0, 20.0, 25.0}));
  const RunResult r = run({"identify", campaign, "--model", "polynomial", "--terms", "c_1_0", "c_0_1", "c_2_1",
                           "--holdout", "every=3", "--out", dir / "m.toml", "--json", dir / "j.json", "-q"});
  ASSERT_EQ(r.code, 0) << r.err;
  const rom::ModelDefinition m = rom::load_model_file(dir / "m.toml");
  ASSERT_EQ(m.model->kind(), "polynomial");
  EXPECT_EQ(m.model->parameter_names(), (std::vector<std::string>{"c_1_0.scale", "c_0_1.scale", "c_2_1.scale"}));
  const json j = read_json(dir / "j.json");
  EXPECT_NEAR(json_value_at(j["parameters"]["c_0_1"], 25.0), 0.05, 1e-9);
  EXPECT_NEAR(json_value_at(j["parameters"]["c_2_1"], 15.0), -1.0, 1e-8);
  // every=3: the third forced record of each group is held out, and the exact model fits it too.
  int held = 0;
  for (const auto& rec : j["records"]) held += rec["holdout"].get<bool>();
  EXPECT_EQ(held, 3);
  ASSERT_TRUE(j["holdout_nrmse"].is_number());
  EXPECT_LT(j["holdout_nrmse"].get<double>(), 1e-9);

  const RunResult b = run({"bifurcate", dir / "m.toml", "--from", "15", "--to", "25", "--no-cycles", "--json",
                           dir / "b.json", "-q"});
  ASSERT_EQ(b.code, 0) << b.err;
  const json bj = read_json(dir / "b.json");
  EXPECT_NEAR(first_alpha_of_type(bj, "hopf"), 20.0, 1e-4) << b.out;  // exact 20 deg; coefficients to 1e-9
  EXPECT_EQ(criticality_of_first(bj, "hopf"), "supercritical");
}

TEST(Identify, LagModelFromNoisyData) {
  // Truth: examples/models/delta80-lag.toml; 0.5 % noise. The lag fit itself is verified in
  // tests/identification/lag_fit_test.cpp; here the command's plumbing: the written model reproduces
  // tau1 within 10 % and `bifurcate --from 20 --to 30` finds the first Hopf point of the truth model
  // file (26.03 deg) on the identified one within 0.2 deg (the acceptance; measured 0.04).
  TempDir dir("identify_lag");
  const rom::ModelDefinition truth = rom::load_model_file(std::string(WINGROCK_SOURCE_DIR) + "/examples/models/delta80-lag.toml");
  id::SyntheticNoise noise;
  noise.noise_fraction = 0.005;
  const std::string campaign = write_campaign_file(dir, records_of(*truth.model, truth.rig, {20.0, 25.0, 30.0}, noise, 0.01,
                     dynamic_cast<const rom::LagModel&>(*truth.model).cl_static().phi_grid()));
  const RunResult r = run({"identify", campaign, "--model", "lag", "--out", dir / "m.toml", "--json", dir / "j.json",
                           "--holdout", "forced_a25_f1_A20", "-q"});
  ASSERT_EQ(r.code, 0) << r.err;
  const rom::ModelDefinition m = rom::load_model_file(dir / "m.toml");
  ASSERT_EQ(m.model->kind(), "lag");
  const auto& lag = dynamic_cast<const rom::LagModel&>(*m.model);
  const auto& truth_lag = dynamic_cast<const rom::LagModel&>(*truth.model);
  for (double a : {20.0, 25.0, 30.0}) {
    const double t = truth_lag.tau1().evaluate(a * kDeg, 1.0).value;
    EXPECT_NEAR(lag.tau1().evaluate(a * kDeg, 1.0).value, t, 0.1 * t) << a;
  }
  const json j = read_json(dir / "j.json");
  EXPECT_EQ(j["model"], "lag");
  EXPECT_EQ(j["parameters"]["tau1_s"].size(), 3u);

  auto hopf_of = [&](const std::string& model, const std::string& tag) {
    const RunResult b = run({"bifurcate", model, "--from", "20", "--to", "30", "--no-cycles", "--json",
                             dir / (tag + ".json"), "-q"});
    EXPECT_EQ(b.code, 0) << b.err;
    return first_alpha_of_type(read_json(dir / (tag + ".json")), "hopf");
  };
  const double truth_hopf = hopf_of(std::string(WINGROCK_SOURCE_DIR) + "/examples/models/delta80-lag.toml", "bt");
  const double fit_hopf = hopf_of(dir / "m.toml", "bf");
  ASSERT_TRUE(std::isfinite(truth_hopf));
  std::printf("first Hopf alpha: truth %.4f deg, identified lag model %.4f deg\n", truth_hopf, fit_hopf);
  EXPECT_NEAR(fit_hopf, truth_hopf, 0.2);
  // The held-out record is simulated with the fitted model: its NRMSE is about the noise level
  // (0.5 % of the range; below 1 %).
  for (const auto& rec : j["records"])
    if (rec["name"] == "forced_a25_f1_A20") {
      EXPECT_TRUE(rec["holdout"].get<bool>());
      EXPECT_LT(rec["nrmse"].get<double>(), 0.01);
    }
}

TEST(Identify, PlotsModelAgainstDataPerRecord) {
  if (!python_has_matplotlib()) GTEST_SKIP() << "python3-matplotlib missing";
  TempDir dir("identify_plots");
  const rom::ModelDefinition truth = rom::parse_model(hopf_model());
  id::SyntheticNoise noise;
  noise.noise_fraction = 0.01;
  // Two records at 25 deg (a forced one held out, the static sweep fitted) and one at 15 deg, not
  // selected: two figures (plots cost about a second of CPU each).
  const std::vector<ds::Record> all = records_of(*truth.model, truth.rig, {15.0, 25.0}, noise, 0.01);
  std::vector<ds::Record> few;
  for (const auto& rec : all)
    if (rec.name == "static_a15" || rec.name == "static_a25" || rec.name == "forced_a25_f2_A20") few.push_back(rec);
  const std::string campaign = write_campaign_file(dir, few);
  const RunResult r = run({"identify", campaign, "--model", "derivative", "--alpha", "25", "--holdout",
                           "forced_a25_f2_A20", "--out", dir / "m.toml", "--plots", dir / "plots", "-q"});
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(r.err.find("plot"), std::string::npos) << r.err;  // no plot warning
  const fs::path plots = dir.path() / "plots";
  EXPECT_TRUE(fs::exists(plots / "model_vs_data.csv"));
  EXPECT_TRUE(fs::exists(plots / "identify.json"));
  for (const char* name : {"forced_a25_f2_A20", "static_a25"}) {
    EXPECT_TRUE(fs::exists(plots / ("model_vs_data_" + std::string(name) + ".png"))) << name;
    EXPECT_TRUE(fs::exists(plots / ("model_vs_data_" + std::string(name) + ".svg"))) << name;
  }
  EXPECT_FALSE(fs::exists(plots / "model_vs_data_static_a15.png"));  // not selected
}

TEST(Identify, BadInputsExitTwoAndWriteNothing) {
  TempDir dir("identify_bad");
  const rom::ModelDefinition truth = rom::parse_model(hopf_model());
  std::vector<ds::Record> records = records_of(*truth.model, truth.rig, {15.0, 25.0});
  const std::string campaign = write_campaign_file(dir, records);
  const std::string out = dir / "m.toml";
  auto expect_bad = [&](std::vector<std::string> args, const std::string& fragment) {
    args.push_back("-q");
    const RunResult r = run(args);
    EXPECT_EQ(r.code, 2) << r.err;
    EXPECT_NE(r.err.find(fragment), std::string::npos) << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;  // one line
    EXPECT_FALSE(fs::exists(out));
  };
  expect_bad({"identify", campaign, "--model", "x", "--out", out},
             "unknown model family 'x' (expected lag, derivative or polynomial)");
  expect_bad({"identify", campaign, "--model", "derivative", "--alpha", "22", "--out", out},
             "--alpha 22: no record at this alpha (the campaign has alpha_deg = 15, 25)");
  expect_bad({"identify", campaign, "--model", "derivative", "--holdout", "speed=2", "--out", out},
             "unknown hold-out specification 'speed=2'");
  expect_bad({"identify", campaign, "--model", "derivative", "--holdout", "frequency_hz=3", "--out", out},
             "frequency_hz = 1, 2");
  expect_bad({"identify", campaign, "--model", "polynomial", "--terms", "phi3", "--out", out}, "--terms: 'phi3'");
  expect_bad({"identify", campaign, "--model", "derivative", "--loss", "tukey", "--out", out}, "--loss");
  expect_bad({"identify", dir / "missing.h5", "--model", "derivative", "--out", out}, "missing.h5");
  expect_bad({"identify", campaign, "--model", "derivative", "--out", dir / "no/such/dir/m.toml"}, "--out");
  // Records of two rigs.
  records[3].conditions.speed = 25.0;
  const std::string two_rigs = write_campaign_file(dir, records, "two_rigs.h5");
  expect_bad({"identify", two_rigs, "--model", "derivative", "--out", out}, "different rigs: speed = 25");
  // A lag fit needs static records in every group.
  std::vector<ds::Record> dynamic_only;
  for (const auto& rec : records_of(*truth.model, truth.rig, {15.0}))
    if (rec.kind != ds::RecordKind::static_points) dynamic_only.push_back(rec);
  const std::string no_static = write_campaign_file(dir, dynamic_only, "no_static.h5");
  expect_bad({"identify", no_static, "--model", "lag", "--out", out}, "static");
}
