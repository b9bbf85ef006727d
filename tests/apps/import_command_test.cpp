// wingrock import: a manifest with CSV files becomes a campaign file (read back through read_campaign),
// the summary table and JSON list every record; each kind of bad input exits 2 with
// "wingrock: error: FILE:LINE: message" and leaves an existing target untouched; the shipped synthetic
// example imports.

#include "wingrock/import_command.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <numbers>

#include "cli_test_support.hpp"
#include "wingrock/datasets/campaign.hpp"
#include "wingrock/rom/model_file.hpp"

using namespace wingrock::cli::testing;
namespace fs = std::filesystem;
namespace ds = wingrock::datasets;

namespace {

const char* const kManifest = R"([campaign]
description = "cli test"

[reference]
span = 0.3875
area = 0.211
density = 1.225
speed = 25.0
inertia = 0.04396848

[[record]]
kind = "forced"
file = "forced.csv"
alpha_deg = 25.0
phi0_deg = 0.0
amplitude_deg = 5.0
frequency_hz = 1.0

[[record]]
kind = "static"
file = "static.csv"
alpha_deg = 20.0
)";

const char* const kForcedCsv = "t,phi,Cl,Cm\n0,0,0,0.1\n0.25,0.0872664626,-0.005,0.1\n0.5,0,0,0.1\n0.75,-0.0872664626,0.005,0.1\n";
const char* const kStaticCsv = "phi,Cl\n-0.2,0.01\n0,0\n0.2,-0.01\n";

void write_inputs(const TempDir& dir, const std::string& manifest = kManifest, const std::string& forced = kForcedCsv,
                  const std::string& statics = kStaticCsv) {
  dir.write("manifest.toml", manifest);
  dir.write("forced.csv", forced);
  dir.write("static.csv", statics);
}

std::string file_bytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream out;
  out << in.rdbuf();
  return out.str();
}

std::string replaced(std::string text, const std::string& from, const std::string& to) {
  const auto at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  if (at != std::string::npos) text.replace(at, from.size(), to);
  return text;
}

}  // namespace

TEST(Import, WritesTheCampaignAndTheSummary) {
  TempDir dir("import_ok");
  write_inputs(dir);
  const RunResult r = run({"import", dir / "manifest.toml", "--out", dir / "c.h5", "--json", dir / "c.json", "-q"});
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(r.err, "");
  EXPECT_NE(r.out.find("forced  forced"), std::string::npos) << r.out;  // name, kind columns of the table
  EXPECT_NE(r.out.find("static  static"), std::string::npos) << r.out;

  const ds::Campaign c = ds::read_campaign(dir / "c.h5");
  EXPECT_EQ(c.description, "cli test");
  EXPECT_EQ(c.created_by.rfind("wingrock ", 0), 0u) << c.created_by;
  ASSERT_EQ(c.records.size(), 2u);
  EXPECT_EQ(c.records[0].name, "forced");
  EXPECT_EQ(c.records[0].column("Cl")[1], -0.005);  // parsed exactly as strtod
  EXPECT_EQ(c.records[0].column("Cm").size(), 4u);
  EXPECT_NE(c.manifest_toml.find("frequency_hz = 1"), std::string::npos) << c.manifest_toml;

  const auto j = read_json(dir / "c.json");
  EXPECT_EQ(j["campaign"], dir / "c.h5");
  ASSERT_EQ(j["records"].size(), 2u);
  const auto& f = j["records"][0];
  EXPECT_EQ(f["name"], "forced");
  EXPECT_EQ(f["kind"], "forced");
  EXPECT_NEAR(f["alpha_deg"].get<double>(), 25.0, 1e-12);  // deg -> rad -> deg, a few ulp
  EXPECT_EQ(f["samples"], 4);
  EXPECT_EQ(f["columns"], nlohmann::json::array({"t", "phi", "Cl", "Cm"}));
  EXPECT_EQ(j["records"][1]["samples"], 3);
  EXPECT_EQ(dir.entries(), 5u);  // manifest, 2 CSV, c.h5, c.json: no temporary file left
}

TEST(Import, BadInputExitsTwoNamingFileAndLineAndWritesNothing) {
  struct Case {
    std::string name, manifest, forced, statics, message;
  };
  const std::string m = kManifest;
  const std::vector<Case> cases = {
      {"missing_column", m, "t,phi\n0,0\n1,0\n2,0\n", kStaticCsv,
       "forced.csv:1: missing column 'Cl' (a forced record needs t, phi, Cl; the header has t, phi)"},
      {"nan", m, "t,phi,Cl\n0,0,0\n1,0,NaN\n2,0,0\n", kStaticCsv, "forced.csv:3: column 'Cl': cell 'NaN' is not finite"},
      {"empty_record", m, kForcedCsv, "phi,Cl\n", "static.csv:1: empty record: no data rows after the header"},
      {"non_monotone", m, "t,phi,Cl\n0,0,0\n2,0,0\n1,0,0\n", kStaticCsv,
       "forced.csv:4: column 't' is not strictly increasing (1 after 2 on line 3)"},
      {"amplitude_on_static", replaced(m, "alpha_deg = 20.0", "alpha_deg = 20.0\namplitude_deg = 5.0"), kForcedCsv,
       kStaticCsv, "manifest.toml:23: key 'amplitude_deg' is only for forced records (this record is static)"},
      {"forced_without_frequency", replaced(m, "frequency_hz = 1.0\n", ""), kForcedCsv, kStaticCsv,
       "manifest.toml:11: forced record: missing key 'frequency_hz' (number in Hz)"},
      {"unknown_kind", replaced(m, "kind = \"static\"", "kind = \"rotating\""), kForcedCsv, kStaticCsv,
       "manifest.toml:20: unknown record kind 'rotating' (expected one of: static, forced, rotary, free)"},
  };
  for (const auto& c : cases) {
    TempDir dir("import_bad_" + c.name);
    write_inputs(dir, c.manifest, c.forced, c.statics);
    const std::string before = "not an HDF5 file, must survive";
    dir.write("c.h5", before);
    const RunResult r = run({"import", dir / "manifest.toml", "--out", dir / "c.h5", "--json", dir / "c.json", "-q"});
    EXPECT_EQ(r.code, 2) << c.name << ": " << r.err;
    EXPECT_EQ(r.err.rfind("wingrock: error: ", 0), 0u) << c.name << ": " << r.err;
    EXPECT_NE(r.err.find(c.message), std::string::npos) << c.name << ": " << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << c.name << ": one line";
    EXPECT_EQ(file_bytes(dir / "c.h5"), before) << c.name;  // target untouched
    EXPECT_FALSE(fs::exists(dir / "c.json")) << c.name;
    EXPECT_EQ(dir.entries(), 4u) << c.name;  // manifest, 2 CSV, c.h5: no temporary file
  }
}

TEST(Import, WarnsWhenTheDataDisagreeWithTheDeclaredAmplitude) {
  TempDir dir("import_amplitude");
  write_inputs(dir, replaced(kManifest, "amplitude_deg = 5.0", "amplitude_deg = 10.0"));
  const RunResult r = run({"import", dir / "manifest.toml", "--out", dir / "c.h5", "-q"});
  EXPECT_EQ(r.code, 0) << r.err;  // a warning, not an error: the user may know better
  EXPECT_NE(r.err.find("wingrock: warning: record 'forced': the phi data swing by +-5 deg, the declared amplitude is 10 deg"),
            std::string::npos)
      << r.err;
  EXPECT_TRUE(fs::exists(dir / "c.h5"));
}

TEST(Import, MissingArgumentsAndFiles) {
  TempDir dir("import_args");
  write_inputs(dir);
  EXPECT_EQ(run({"import", dir / "manifest.toml"}).code, 2);  // --out is required
  const RunResult missing = run({"import", dir / "none.toml", "--out", dir / "c.h5"});
  EXPECT_EQ(missing.code, 2);
  EXPECT_NE(missing.err.find("none.toml: cannot read the manifest"), std::string::npos) << missing.err;
  const RunResult bad_out = run({"import", dir / "manifest.toml", "--out", dir / "no_such_dir/c.h5"});
  EXPECT_EQ(bad_out.code, 2);
  EXPECT_NE(bad_out.err.find("--out"), std::string::npos) << bad_out.err;
}

TEST(Import, ShippedSyntheticCampaign) {
  TempDir dir("import_example");
  const std::string manifest =
      (fs::path(WINGROCK_SOURCE_DIR) / "examples/campaigns/delta80-synthetic/manifest.toml").string();
  const RunResult r = run({"import", manifest, "--out", dir / "c.h5", "-q"});
  ASSERT_EQ(r.code, 0) << r.err;
  const auto summaries = ds::list_records(dir / "c.h5");
  // 3 alpha x (1 static sweep + 3 frequencies x 3 amplitudes), and 4 free-to-roll releases.
  ASSERT_EQ(summaries.size(), 34u);
  std::size_t forced = 0, free = 0;
  for (const auto& s : summaries) {
    if (s.kind == ds::RecordKind::free) {
      EXPECT_EQ(s.samples, 1601u) << s.name;  // 8 s at 200 samples per second
      ++free;
      continue;
    }
    if (s.kind != ds::RecordKind::forced) {
      EXPECT_EQ(s.samples, 17u) << s.name;  // -40 .. 40 deg every 5 deg
      continue;
    }
    ++forced;
    EXPECT_EQ(s.samples, 2000u) << s.name;  // 4 periods x 500 samples
    ASSERT_TRUE(s.forced.has_value());
    EXPECT_EQ(s.conditions.speed, 25.0);
  }
  EXPECT_EQ(forced, 27u);
  EXPECT_EQ(free, 4u);
  const ds::Campaign c = ds::read_campaign(dir / "c.h5");
  EXPECT_EQ(c.source, "synthetic");
  // The forced motion in the data is the one the manifest declares: phi = A sin(2 pi f t) to the
  // 1e-9 rad printing precision of the CSV.
  const ds::Record* r25 = c.find("forced_a25_f1_A10");
  ASSERT_NE(r25, nullptr);
  const auto& t = r25->column("t");
  const auto& phi = r25->column("phi");
  for (std::size_t i = 0; i < t.size(); i += 97)
    EXPECT_NEAR(phi[i], r25->forced->amplitude * std::sin(2 * std::numbers::pi * r25->forced->frequency * t[i]), 2e-9);
}

// The example's generator (numpy) against wingrock's own lag model (rom::LagModel): Cl_v integrated by
// RK4 through the declared motion with rom's model evaluation; the difference from the CSV Cl must be
// the added noise only: standard deviation 1 % of the record's Cl range (within 6 %: the estimate from
// 2000 samples has a relative standard error of 1.6 %) and mean zero (within 4 standard errors). A model
// mismatch (e.g. tau2 off by 10 %) would add about 5e-4 of structured residual to a 3e-4 noise.
TEST(Import, SyntheticExampleMatchesTheRomLagModel) {
  TempDir dir("import_example_model");
  const fs::path root(WINGROCK_SOURCE_DIR);
  ASSERT_EQ(run({"import", (root / "examples/campaigns/delta80-synthetic/manifest.toml").string(), "--out",
                 dir / "c.h5", "-q"})
                .code,
            0);
  const ds::Campaign c = ds::read_campaign(dir / "c.h5");
  const auto definition = wingrock::rom::load_model_file(root / "examples/models/delta80-lag.toml");
  const wingrock::rom::RollModel& model = *definition.model;
  const Eigen::VectorXd default_params = model.default_parameters();
  const std::span<const double> params(default_params.data(), static_cast<std::size_t>(default_params.size()));
  for (const char* name : {"forced_a20_f0p5_A5", "forced_a25_f2_A20", "forced_a30_f1_A10"}) {
    const ds::Record* r = c.find(name);
    ASSERT_NE(r, nullptr) << name;
    const wingrock::rom::AeroCondition condition{r->conditions.alpha, r->conditions.speed, r->conditions.density,
                                                 r->conditions.span};
    const double w = 2 * std::numbers::pi * r->forced->frequency, a = r->forced->amplitude, phi0 = r->forced->phi0;
    wingrock::rom::ModelEvaluation e;
    e.resize(1, static_cast<int>(params.size()));
    auto evaluate = [&](double t, double clv, bool want_cl) {
      const double state[1] = {clv};
      model.evaluate(condition, {phi0 + a * std::sin(w * t), a * w * std::cos(w * t), state}, params, false, e);
      return want_cl ? e.cl : e.internal_rate[0];
    };
    const auto& t = r->column("t");
    const auto& cl = r->column("Cl");
    double clv = 0.0;
    model.steady_internal_state(condition, phi0, params, std::span<double>(&clv, 1));
    const int substeps = 8;
    std::vector<double> residual(t.size());
    double lo = 1e9, hi = -1e9;
    for (std::size_t i = 0; i < t.size(); ++i) {
      if (i > 0) {
        const double h = (t[i] - t[i - 1]) / substeps;
        for (int s = 0; s < substeps; ++s) {
          const double ts = t[i - 1] + s * h;
          const double k1 = evaluate(ts, clv, false), k2 = evaluate(ts + h / 2, clv + h / 2 * k1, false);
          const double k3 = evaluate(ts + h / 2, clv + h / 2 * k2, false), k4 = evaluate(ts + h, clv + h * k3, false);
          clv += h / 6 * (k1 + 2 * k2 + 2 * k3 + k4);
        }
      }
      const double clean = evaluate(t[i], clv, true);
      lo = std::min(lo, clean), hi = std::max(hi, clean);
      residual[i] = cl[i] - clean;
    }
    double mean = 0.0, square = 0.0;
    for (double v : residual) mean += v;
    mean /= static_cast<double>(residual.size());
    for (double v : residual) square += (v - mean) * (v - mean);
    const double sigma = std::sqrt(square / static_cast<double>(residual.size() - 1));
    const double expected = 0.01 * (hi - lo);
    EXPECT_NEAR(sigma / expected, 1.0, 0.06) << name << ": sigma " << sigma << " expected " << expected;
    EXPECT_LT(std::abs(mean), 4 * expected / std::sqrt(static_cast<double>(residual.size()))) << name;
  }
}
