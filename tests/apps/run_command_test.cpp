// wingrock run: the pipeline on the synthetic 80-deg campaign (examples/campaigns/delta80-synthetic, made
// from examples/models/delta80-lag.toml by scripts/synthetic_campaign.py: that model is the independent
// reference), stage caching, bad pipeline files naming the key, every figure embedded in report.html, the
// generated docs/pipeline-file.md, the linearised sigma against a Monte-Carlo sample, and a parameter on
// its bound kept inside its search box.

#include <cmath>
#include <filesystem>
#include <fstream>
#include <algorithm>
#include <sstream>

#include <gtest/gtest.h>
#include <toml++/toml.h>

#include "cli_test_support.hpp"
#include "wingrock/pipeline_file.hpp"
#include "wingrock/pipeline_uncertainty.hpp"

namespace {

namespace fs = std::filesystem;
using namespace wingrock::cli::testing;

std::string file_text(const fs::path& p) {
  std::ifstream in(p);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

const std::string kSource = WINGROCK_SOURCE_DIR;

std::string import_store(const TempDir& dir) {
  const std::string store = dir / "synthetic.h5";
  const RunResult r = run({"import", kSource + "/examples/campaigns/delta80-synthetic/manifest.toml", "--out", store});
  EXPECT_EQ(r.code, 0) << r.err;
  return store;
}

std::string pipeline_text(const std::string& store, double duration) {
  return "[input]\nstore = \"" + store + "\"\n[bifurcate]\nfrom = 20.0\nto = 30.0\namplitude_alpha = 30.0\n"
         "[predict]\nalpha = [28.0]\nphi0 = [5.0]\nduration = " + std::to_string(duration) + "\n"
         "[basins]\nalpha = [27.0]\ngrid = 3\nduration = 20.0\n"
         "[reference]\nfile = \"" + kSource + "/datasets/reference/seed-values.toml\"\n[report]\ndir = \"out\"\n";
}

TEST(RunCommand, PipelineFileReferenceIsGenerated) {
  EXPECT_EQ(file_text(kSource + "/docs/pipeline-file.md"), wingrock::cli::pipeline_options_markdown())
      << "docs/pipeline-file.md is stale: regenerate it with  wingrock run --list-options > docs/pipeline-file.md";
}

TEST(RunCommand, BadPipelineFilesNameTheKey) {
  TempDir dir("run_bad");
  struct Case {
    std::string text, expected;
  };
  const std::vector<Case> cases = {
      {"[input]\nstore = \"x.h5\"\n[bifurcate]\nfrom = 20\ntoo = 30\n", "p.toml:5: unknown key 'bifurcate.too' (did you mean 'bifurcate.to'?)"},
      {"[input]\nstore = \"x.h5\"\n[identify]\nfamily = \"lagg\"\n", "p.toml:4: key 'identify.family'"},
      {"[input]\nstore = \"x.h5\"\n[bifurcate]\nfrom = 30\nto = 20\n", "key 'bifurcate.to': expected > bifurcate.from"},
      {"[input]\nstore = \"x.h5\"\n[predict]\nalpha = [20, 25]\nphi0 = [5]\n", "key 'predict.phi0': expected one value per predict.alpha"},
      {"[report]\ndir = \"r\"\n", "give exactly one of 'input.store' and 'input.campaign'"},
      {"[input]\nstore = \"missing.h5\"\n", "key 'input.store': file"},
  };
  for (const auto& c : cases) {
    const std::string path = dir.write("p.toml", c.text);
    const RunResult r = run({"run", path});
    EXPECT_EQ(r.code, 2) << c.text;
    EXPECT_NE(r.err.find(c.expected), std::string::npos) << "expected '" << c.expected << "' in: " << r.err;
  }
}

// --campaign replaces the file's input by input.campaign (absolute, from the working directory), in the
// settings and in the resolved pipeline that every output stores; the rest of the file is kept.
TEST(RunCommand, CampaignFlagReplacesTheFilesInput) {
  TempDir dir("run_campaign_flag");
  const std::string path = dir.write("p.toml", pipeline_text("store.h5", 30.0));
  const std::string campaign = dir / "c.toml";
  const wingrock::cli::PipelineSettings plain = wingrock::cli::load_pipeline_file(path);
  EXPECT_EQ(fs::path(plain.store).filename(), "store.h5");
  EXPECT_TRUE(plain.campaign.empty());
  const wingrock::cli::PipelineSettings cfd = wingrock::cli::load_pipeline_file(path, campaign);
  EXPECT_TRUE(cfd.store.empty());
  EXPECT_EQ(fs::path(cfd.campaign), fs::absolute(campaign).lexically_normal());
  EXPECT_NE(cfd.resolved_toml.find("campaign = \"" + fs::absolute(campaign).lexically_normal().string() + "\""),
            std::string::npos) << cfd.resolved_toml;
  EXPECT_EQ(cfd.resolved_toml.find("store ="), std::string::npos) << cfd.resolved_toml;
  EXPECT_EQ(cfd.predict_alpha_deg, plain.predict_alpha_deg);
  EXPECT_EQ(cfd.report_dir, plain.report_dir);
  // The command line: a missing campaign file is named.
  const RunResult r = run({"run", path, "--campaign", dir / "missing.toml"});
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("key 'input.campaign': file"), std::string::npos) << r.err;
}

// The whole pipeline, then caching: a rerun skips every stage; a changed prediction reruns only that stage.
TEST(RunCommand, SyntheticCampaignEndToEnd) {
  TempDir dir("run_e2e");
  const std::string store = import_store(dir);
  const std::string pipeline = dir.write("pipeline.toml", pipeline_text(store, 30.0));
  RunResult r = run({"run", pipeline, "--json", dir / "s.json", "-q"});
  ASSERT_EQ(r.code, 0) << r.err;
  nlohmann::json s = read_json(dir / "s.json");
  for (const auto& st : s["stages"]) EXPECT_EQ(st["status"], "ran") << st;

  // The nominal Hopf alpha of the pipeline's own search equals `wingrock bifurcate`'s on the same model
  // (independent algorithm: arclength continuation with test functions) to 1e-4 deg.
  const double hopf = s["hopf_alpha_deg"].get<double>(), sigma = s["hopf_sigma_deg"].get<double>();
  ASSERT_FALSE(s["hopf_points"].empty());
  EXPECT_NEAR(hopf, s["hopf_points"][0]["alpha"].get<double>(), 1e-4);
  EXPECT_GT(sigma, 0.0);
  EXPECT_LT(sigma, 0.2);

  // Reference: the model the data were generated from (its Hopf point by wingrock bifurcate, 26.03 deg).
  r = run({"bifurcate", kSource + "/examples/models/delta80-lag.toml", "--from", "20", "--to", "30", "--no-cycles",
           "--json", dir / "truth.json", "-q"});
  ASSERT_EQ(r.code, 0) << r.err;
  const double truth = read_json(dir / "truth.json")["special_points"][0]["alpha"].get<double>();
  EXPECT_NEAR(truth, 26.0276, 1e-3);
  // MEASURED: identified 25.226 +- 0.018 deg vs 26.028: 0.80 deg = 45 sigma. The parameters' covariance
  // does not cover the model-form error: the identified static table has nodes every 5 deg (the static
  // sweep's points) and its PCHIP slope at phi = 0 is 0.0584/rad, the generating table's (10-deg nodes)
  // 0.0562/rad. The test bounds the bias (1 deg) instead of asserting "within sigma" (not met, reported).
  EXPECT_NEAR(hopf, truth, 1.0);
  EXPECT_LT(hopf, truth);  // steeper identified slope -> earlier onset, the sign the bias explanation predicts

  // The cycle amplitude at alpha 30: the reference model's 24.4 deg (its model-file comment), within 1 deg.
  EXPECT_NEAR(s["amplitude_deg"].get<double>(), 24.4, 1.0);
  EXPECT_GT(s["amplitude_sigma_deg"].get<double>(), 0.0);

  // Every figure embedded as a non-empty PNG data URI.
  const std::string html = file_text(dir.path() / "out" / "report.html");
  // (a plain scan: std::regex recurses per character and overflows the stack on 100 kB URIs)
  int images = 0;
  const std::string marker = "src=\"data:image/png;base64,";
  for (std::size_t at = html.find(marker); at != std::string::npos; at = html.find(marker, at + 1)) {
    const std::size_t begin = at + marker.size(), end = html.find('"', begin);
    ASSERT_NE(end, std::string::npos);
    EXPECT_GT(end - begin, 1000u) << "figure " << images;
    EXPECT_EQ(html.substr(begin, 8), "iVBORw0K");  // base64 of the PNG signature
    ++images;
  }
  int img_tags = 0;
  for (std::size_t at = html.find("<img"); at != std::string::npos; at = html.find("<img", at + 1)) ++img_tags;
  EXPECT_EQ(img_tags, images);  // every <img> is a PNG data URI
  // static, derivatives, loops, diagram, band; one prediction; the store's free releases' growth; one basin map
  const int expected = 5 + 1 + 1 + 1;
  EXPECT_EQ(images, expected);
  EXPECT_EQ(s["figures_missing"].get<int>(), 0);
  EXPECT_NE(html.find("Limit cycles: ROM vs the coupled-CFD releases"), std::string::npos);
  EXPECT_NE(html.find("not computed by wingrock"), std::string::npos);
  EXPECT_NE(html.find("[bifurcate]"), std::string::npos);  // the resolved pipeline file

  r = run({"run", pipeline, "--json", dir / "s2.json", "-q"});
  ASSERT_EQ(r.code, 0) << r.err;
  const nlohmann::json s2 = read_json(dir / "s2.json");
  for (const auto& st : s2["stages"]) EXPECT_EQ(st["status"], "cached") << st;
  EXPECT_EQ(read_json(dir / "s2.json")["hopf_alpha_deg"], s["hopf_alpha_deg"]);

  dir.write("pipeline.toml", pipeline_text(store, 20.0));
  r = run({"run", pipeline, "--json", dir / "s3.json", "-q"});
  ASSERT_EQ(r.code, 0) << r.err;
  std::map<std::string, std::string> status;
  const nlohmann::json s3 = read_json(dir / "s3.json");
  for (const auto& st : s3["stages"]) status[st["name"].get<std::string>()] = st["status"].get<std::string>();
  EXPECT_EQ(status["derivatives"], "cached");
  EXPECT_EQ(status["identify"], "cached");
  EXPECT_EQ(status["bifurcate"], "cached");
  EXPECT_EQ(status["predict"], "ran");
}

// The cross-check against the store's free-to-roll releases (scripts/synthetic_campaign.py: the generating
// model released at rest for 8 s, integrated independently in numpy): conditions from the store, the
// releases' growth per cycle vs amplitude reduced to the limit cycle, against the ROM's settled releases.
TEST(RunCommand, CrossCheckAgainstTheStoresFreeReleases) {
  TempDir dir("run_cross");
  const std::string store = import_store(dir);
  const std::string pipeline = dir.write(
      "pipeline.toml", "[input]\nstore = \"" + store + "\"\n[bifurcate]\nfrom = 20.0\nto = 30.0\namplitude_alpha = 30.0\n"
                       "[predict]\nduration = 60.0\n[report]\ndir = \"out\"\n");
  const RunResult r = run({"run", pipeline, "--json", dir / "s.json", "-q"});
  ASSERT_EQ(r.code, 0) << r.err;
  const nlohmann::json s = read_json(dir / "s.json");
  EXPECT_EQ(s["predictions"].size(), 4u);  // one ROM release per store release
  const nlohmann::json& cycles = s["cfd_limit_cycles"];
  ASSERT_EQ(cycles.size(), 2u);
  EXPECT_EQ(cycles[0]["verdict"], "decaying");  // alpha 20, below the generating model's Hopf (26.03 deg)
  EXPECT_EQ(cycles[1]["verdict"], "limit_cycle");
  // The generating model's cycle at alpha 30 is 24.4 deg at about 0.90 Hz (its model-file comment, from
  // `wingrock bifurcate`); the releases, 7 cycles from 5, 15 and 35 deg, give it to 2 %. MEASURED: 24.60 deg
  // (+- 0.05: the fit's sigma does not hold the quadratic g(a)'s model-form bias) and 0.902 Hz.
  EXPECT_NEAR(cycles[1]["amplitude_deg"].get<double>(), 24.4, 0.02 * 24.4);
  EXPECT_NEAR(cycles[1]["frequency_hz"].get<double>(), 0.90, 0.02 * 0.90);
  const nlohmann::json& rows = s["cfd_cross_check"]["rows"];
  ASSERT_EQ(rows.size(), 2u);
  // The identified ROM against the releases: the 15 % / 10 %, and the onset between 20 and 30 deg.
  EXPECT_TRUE(rows[1]["amplitude_within"].get<bool>()) << rows[1];
  EXPECT_TRUE(rows[1]["frequency_within"].get<bool>()) << rows[1];
  EXPECT_LT(rows[1]["amplitude_error"].get<double>(), 0.03);  // MEASURED 0.8 %
  EXPECT_TRUE(s["cfd_cross_check"]["onset"]["bracketed"].get<bool>());
  EXPECT_TRUE(fs::exists(dir.path() / "out" / "cfd_growth.png"));
  // The releases are the check, not the data: held out of the fit by default, and evaluated with the model.
  const nlohmann::json fit = read_json(dir.path() / "out" / "stages" / "identify" / "identify.json");
  int free_records = 0;
  for (const auto& rec : fit["records"])
    if (rec["kind"] == "free") {
      ++free_records;
      EXPECT_TRUE(rec["holdout"].get<bool>()) << rec;
    }
  EXPECT_EQ(free_records, 4);
  EXPECT_TRUE(fit["holdout_nrmse"].is_number());
  EXPECT_NE(file_text(dir.path() / "out" / "report.html").find("held out of the identification"), std::string::npos);
  // The terminal headline: the onset bracket, and no speed ratio (the generated releases carry no cost).
  EXPECT_NE(r.out.find("-> bracketed"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("speed: no ratio"), std::string::npos) << r.out;
}

// The main job on the committed coarse CFD campaign (the README's first command): the ROM fitted to the
// static and forced CFD records against the campaign's coupled CFD free-to-roll releases, which were not
// fitted. The acceptance: limit-cycle amplitude within 15 %, frequency within 10 % at every alpha
// where the CFD rocks, and the onset bracketed. MEASURED (docs/verification/coarse-campaign.md): alpha 25
// +5.1 % / +0.7 %, alpha 30 +5.1 % / +1.2 %; ROM Hopf 21.34 deg between the CFD's decaying 20 and growing 25.
TEST(RunCommand, CoarseCfdCampaignMeetsTheCrossCheck) {
  TempDir dir("run_coarse");
  std::string text = file_text(kSource + "/examples/pipeline/delta80-coarse-euler.toml");
  auto replace = [&](const std::string& from, const std::string& to) {
    const auto at = text.find(from);
    ASSERT_NE(at, std::string::npos) << from;
    text.replace(at, from.size(), to);
  };
  replace("\"../../datasets/campaigns", "\"" + kSource + "/datasets/campaigns");
  replace("\"../../datasets/reference", "\"" + kSource + "/datasets/reference");
  replace("\"../../results/delta80-coarse-euler\"", "\"out\"");
  replace("monte_carlo = 40", "monte_carlo = 0");  // the Monte-Carlo check is not what this test asserts
  const std::string pipeline = dir.write("pipeline.toml", text);
  const RunResult r = run({"run", pipeline, "--json", dir / "s.json", "-q"});
  ASSERT_EQ(r.code, 0) << r.err;
  const nlohmann::json s = read_json(dir / "s.json");
  const nlohmann::json& cmp = s["cfd_cross_check"];
  int rocking = 0;
  for (const auto& row : cmp["rows"]) {
    if (!row.contains("amplitude_within")) continue;  // no CFD cycle at this alpha (15, 20 deg: decay)
    ++rocking;
    EXPECT_TRUE(row["amplitude_within"].get<bool>()) << row;
    EXPECT_TRUE(row["frequency_within"].get<bool>()) << row;
  }
  EXPECT_EQ(rocking, 2);  // alpha 25 and 30
  EXPECT_TRUE(cmp["onset"]["bracketed"].get<bool>()) << cmp["onset"];
  for (const auto& sp : cmp["speed"]) EXPECT_GT(sp["ratio_per_simulated_second"].get<double>(), 1e5) << sp;
  EXPECT_EQ(cmp["speed"].size(), 8u);
}

// Linearised sigma (central differences, g^T Sigma g) against a Monte-Carlo sample of the covariance.
TEST(PipelineUncertainty, LinearisedSigmaMatchesMonteCarlo) {
  TempDir dir("run_mc");
  const std::string store = import_store(dir);
  RunResult r = run({"identify", store, "--model", "lag", "--out", dir / "lag.toml", "-q"});
  ASSERT_EQ(r.code, 0) << r.err;
  wingrock::cli::UncertaintyOptions o;
  o.from_deg = 20.0;
  o.to_deg = 30.0;
  o.amplitude_alpha_deg = std::nan("");  // no cycle amplitude (Hopf only keeps this test short)
  o.monte_carlo = 80;
  o.seed = 7;
  const auto u = wingrock::cli::propagate_uncertainty(file_text(dir / "lag.toml"), dir / "lag.toml", o);
  ASSERT_TRUE(std::isfinite(u.hopf_sigma_deg));
  // 80 samples: the sample std has a relative standard error 1/sqrt(2 x 79) = 8 %; 35 % is > 4 of those,
  // leaving room for the curvature the linearisation ignores. Mean within 3 sigma/sqrt(80) + the same.
  EXPECT_NEAR(u.mc_hopf_std / u.hopf_sigma_deg, 1.0, 0.35);
  EXPECT_NEAR(u.mc_hopf_mean, u.hopf_deg, 3 * u.hopf_sigma_deg / std::sqrt(80.0) + 0.35 * u.hopf_sigma_deg);
}

// A parameter fitted onto its bound (the coarse CFD campaign's alpha-30 lag time tau2 = 0): every perturbed
// set stays in the search box (the model reader refuses a negative lag time), the central difference turns
// one-sided there, and a sample centred on the bound projects about half its draws onto it.
TEST(PipelineUncertainty, ParameterOnItsBoundStaysInTheBox) {
  TempDir dir("run_mc_bound");
  const std::string store = import_store(dir);
  RunResult r = run({"identify", store, "--model", "lag", "--out", dir / "lag.toml", "-q"});
  ASSERT_EQ(r.code, 0) << r.err;
  const std::string fitted = file_text(dir / "lag.toml");
  const auto cov = wingrock::cli::read_fit_covariance(fitted, dir / "lag.toml");
  std::size_t k = 0;
  while (k < cov.parameters.size() && !(cov.parameters[k].group == 0 && cov.parameters[k].name == "tau2_s")) ++k;
  ASSERT_LT(k, cov.parameters.size());
  ASSERT_EQ(cov.parameters[k].lower, 0.0);
  Eigen::VectorXd theta(static_cast<Eigen::Index>(cov.parameters.size()));
  for (std::size_t i = 0; i < cov.parameters.size(); ++i) theta[static_cast<Eigen::Index>(i)] = cov.parameters[i].value;
  theta[static_cast<Eigen::Index>(k)] = 0.0;
  toml::table t = toml::parse(wingrock::cli::model_with_parameters(fitted, cov, theta));
  *t["fit"]["groups"][0]["value"][k].as_floating_point() = 0.0;  // group 0's parameters come first
  std::ostringstream on_bound;
  on_bound << t;
  wingrock::cli::UncertaintyOptions o;
  o.from_deg = 20.0;
  o.to_deg = 30.0;
  o.amplitude_alpha_deg = std::nan("");
  o.monte_carlo = 40;
  o.seed = 3;
  const auto u = wingrock::cli::propagate_uncertainty(on_bound.str(), "on_bound.toml", o);
  EXPECT_TRUE(std::isfinite(u.hopf_deg));
  EXPECT_TRUE(std::isfinite(u.hopf_sigma_deg));
  EXPECT_TRUE(std::isfinite(u.hopf_gradient[k]));
  // Binomial(40, 1/2) for the one parameter on its bound (the others lie many sigma inside their boxes):
  // 20 +- 3.2; 8..32 is +-3.8 standard deviations.
  EXPECT_GE(u.mc_projected, 8);
  EXPECT_LE(u.mc_projected, 32);
  EXPECT_EQ(std::count_if(u.mc_hopf.begin(), u.mc_hopf.end(), [](double h) { return std::isfinite(h); }), 40);
}

}  // namespace
