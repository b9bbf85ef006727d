// wingrock campaign, adaptive mode, end to end on the model executor: the cases are evaluated from the
// lag model of examples/models/delta80-lag.toml (the generating model of the synthetic campaign of
// examples/pipeline) with noise, so the loop runs in seconds. References:
//   - the model executor against the lag model's exact small-amplitude response
//     H(f) = S (1 - i w tau2) / (1 + i w tau1) + i w Clp b / (2V) and the static table's nodes;
//   - the loop's Hopf alpha against the generating model's exact Hopf alpha from the Routh-Hurwitz
//     condition of its linearisation at phi = 0 (computed here, not by wingrock): the rig
//     phi'' = K (Cl_v + c p), tau1 Cl_v' = -Cl_v + S (phi - tau2 p), K = q S_ref b / Ixx, c = Clp b / (2V),
//     has the characteristic polynomial tau1 s^3 + (1 - K c tau1) s^2 + K (S tau2 - c) s - K S, whose
//     complex pair crosses the imaginary axis where a2 a1 = a3 a0.
//   - resumption: a loop killed (kill -9) after its first decision and rerun gives the same round files,
//     the same numbers and the same store as an uninterrupted loop.

#include "wingrock/adaptive_campaign.hpp"

#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <complex>
#include <thread>

#include "cli_test_support.hpp"
#include "wingrock/campaign_plan.hpp"
#include "wingrock/case_executor.hpp"
#include "wingrock/datasets/campaign.hpp"

using namespace wingrock::cli;
using namespace wingrock::cli::testing;
namespace fs = std::filesystem;
namespace ds = wingrock::datasets;

namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kDeg = kPi / 180.0;

const char* kBase = R"([mesh]
generator = "channel"
cells = [12, 1, 4]

[flow]
mach = 0.5
)";

const char* kRollingBase = R"([mesh]
generator = "channel"
cells = [12, 1, 4]
motion = "wing"

[motion.wing]
law = "fixed"
origin_m = [1.5, 0.05, 0.5]

[flow]
mach = 0.4

[time]
steps = 4
time_step_s = 0.02
inner_iterations = 6
)";

std::string model_path() { return std::string(WINGROCK_SOURCE_DIR) + "/examples/models/delta80-lag.toml"; }

// Static sweeps and forced oscillations at 20, 25, 30 deg (the alpha nodes of the synthetic campaign).
std::string campaign_text(const std::string& adaptive) {
  return std::string(R"([campaign]
description = "adaptive trial on the delta80 lag model"
base_case = "base.toml"
directory = "out"

[set.sweep]
kind = "static"
theta_deg = [20.0, 25.0, 30.0]
phi_deg = [-40.0, -30.0, -20.0, -10.0, 0.0, 10.0, 20.0, 30.0, 40.0]

[set.osc]
kind = "forced"
base_case = "rolling.toml"
theta_deg = [20.0, 25.0, 30.0]
phi0_deg = [0.0]
amplitude_deg = [5.0, 10.0]
frequency_Hz = [0.5, 1.0, 2.0]
cycles = 2
steps_per_cycle = 100

[adaptive]
executor = "model"
model = ")") + model_path() + "\"\n" + adaptive;
}

// The loop of the convergence and resumption tests: 45 cases of its own, noise 1e-4 in Cl (about 1 % of
// the Cl range of a 5-deg forced oscillation, as the synthetic campaign's 1 % of each record's range).
const char* kLoop = R"(target_sigma_deg = 0.025
model_noise_cl = 1e-4
model_seed = 7
from_deg = 20.0
to_deg = 30.0
max_rounds = 5
)";

void write_inputs(const TempDir& dir, const std::string& sub, const std::string& adaptive) {
  fs::create_directories(dir.path() / sub);
  dir.write(sub + "/base.toml", kBase);
  dir.write(sub + "/rolling.toml", kRollingBase);
  dir.write(sub + "/c.toml", campaign_text(adaptive));
}

// The generating model's Hopf alpha (deg) from Routh-Hurwitz; between its table nodes 25 and 30 deg
// tau1 = tau2 = 0.020 + 0.001 (alpha - 25) s and Clp = -0.30; S is the PCHIP slope of the static table at
// phi = 0, equal to the secant over the symmetric nodes +-10 deg (equal neighbouring secants).
double exact_hopf_deg() {
  const double rho = 1.225, v = 25.0, area = 0.211, b = 0.3875, ixx = 0.04396848;
  const double k = 0.5 * rho * v * v * area * b / ixx;
  const double c = -0.30 * b / (2.0 * v);
  const double s = -0.009814 / (10.0 * kDeg);
  auto margin = [&](double alpha) {
    const double tau = 0.020 + 0.001 * (alpha - 25.0);
    const double a3 = tau, a2 = 1.0 - k * c * tau, a1 = k * (s * tau - c), a0 = -k * s;
    return a2 * a1 - a3 * a0;  // > 0 stable
  };
  double lo = 25.0, hi = 30.0;
  for (int i = 0; i < 100; ++i) (margin(0.5 * (lo + hi)) > 0.0 ? lo : hi) = 0.5 * (lo + hi);
  return 0.5 * (lo + hi);
}

pid_t spawn(const fs::path& cwd, const std::vector<std::string>& args) {
  const pid_t pid = fork();
  if (pid == 0) {
    if (chdir(cwd.c_str()) != 0) _exit(126);
    std::vector<char*> argv;
    for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
    argv.push_back(nullptr);
    execvp(argv[0], argv.data());
    _exit(127);
  }
  return pid;
}

int wait_exit(pid_t pid) {
  int status = 0;
  waitpid(pid, &status, 0);
  return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
}

std::string text_of(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

}  // namespace

TEST(ModelExecutor, StaticPointsAreTheTableAndForcedCyclesHaveTheExactLinearResponse) {
  TempDir dir("adaptive_executor");
  write_inputs(dir, "a", "target_sigma_deg = 0.1\n");
  // A small-amplitude forced case (0.5 deg at 1 Hz, 4 cycles) added as a further set.
  const CampaignPlan plan = load_campaign(dir / "a/c.toml",
                                          "[set.small]\nkind = \"forced\"\nbase_case = \"rolling.toml\"\ntheta_deg = [25.0]\n"
                                          "phi0_deg = [0.0]\namplitude_deg = [0.5]\nfrequency_Hz = [1.0]\ncycles = 4\n"
                                          "steps_per_cycle = 200\n");
  ModelExecutorOptions o;
  o.model_file = model_path();
  const CaseRunner run = model_case_runner(o);
  for (const CampaignCase& c : plan.cases) {
    if (c.kind == "static" && std::abs(c.theta - 25.0 * kDeg) < 1e-12 && std::abs(c.phi - 10.0 * kDeg) < 1e-12) {
      const auto r = run(c, dir.path(), false);
      EXPECT_EQ(r.at(0).provenance.source, "model");
      EXPECT_NEAR(r.at(0).column("Cl")[0], -0.009814, 1e-15);  // the table's node value, exactly
    }
    if (c.set != "small") continue;
    const ds::Record r = run(c, dir.path(), false).at(0);
    ASSERT_EQ(r.kind, ds::RecordKind::forced);
    ASSERT_EQ(r.size(), 800u);
    // Fundamental Fourier coefficients over the last cycle against H(1 Hz) at alpha = 25 deg. Tolerance
    // 1 %: the PCHIP table is cubic, not linear, within +-0.5 deg (its odd cubic term changes the
    // first harmonic by < 0.1 %), and the start transient decays as exp(-t / 0.02 s) over 3 cycles.
    const auto& t = r.column("t");
    const auto& cl = r.column("Cl");
    const double w = 2.0 * kPi, amplitude = 0.5 * kDeg;
    double cs = 0.0, cc = 0.0;
    for (std::size_t i = 600; i < 800; ++i) {
      cs += cl[i] * std::sin(w * t[i]) * 2.0 / 200.0;
      cc += cl[i] * std::cos(w * t[i]) * 2.0 / 200.0;
    }
    const double s = -0.009814 / (10.0 * kDeg), tau = 0.020, c = -0.30 * 0.3875 / 50.0;
    const std::complex<double> i(0.0, 1.0);
    const std::complex<double> h = s * (1.0 - i * w * tau) / (1.0 + i * w * tau) + i * w * c;
    EXPECT_NEAR(cs / amplitude, h.real(), 0.01 * std::abs(h));
    EXPECT_NEAR(cc / amplitude, h.imag(), 0.01 * std::abs(h));
  }
}

TEST(ModelExecutor, RefusesFreeCasesNamingTheCase) {
  ModelExecutorOptions o;
  o.model_file = model_path();
  CampaignCase c;
  c.name = "free_x_a25_p5";
  c.kind = "free";
  try {
    model_case_runner(o)(c, fs::temp_directory_path(), false);
    FAIL() << "no exception";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("free_x_a25_p5"), std::string::npos) << e.what();
  }
}

TEST(AdaptiveCampaign, ConvergesToTheGeneratingHopfAlphaWithShrinkingSigma) {
  TempDir dir("adaptive_loop");
  write_inputs(dir, "a", kLoop);
  const RunResult r = run({"--quiet", "campaign", dir / "a/c.toml", "--json", dir / "a/s.json"});
  ASSERT_EQ(r.code, 0) << r.err << r.out;
  const nlohmann::json log = read_json(dir / "a/out/adaptive/log.json");
  const auto& rounds = log["rounds"];
  ASSERT_GE(rounds.size(), 2u);
  EXPECT_EQ(log["stop_reason"], "target_reached") << log.dump(1);
  const double exact = exact_hopf_deg();
  EXPECT_NEAR(exact, 26.03, 0.01);  // the model file's stated value (wingrock bifurcate)
  for (std::size_t k = 0; k < rounds.size(); ++k) {
    const double h = rounds[k]["hopf_alpha_deg"], s = rounds[k]["hopf_sigma_deg"];
    std::printf("round %zu: %d cases, Hopf alpha %.4f +- %.4f deg (exact %.4f; error %.2f sigma) -> %s\n", k,
                rounds[k]["cases"].get<int>(), h, s, exact, (h - exact) / s, rounds[k]["decision"].get<std::string>().c_str());
    if (k > 0) EXPECT_GT(rounds[k]["cases"].get<int>(), rounds[k - 1]["cases"].get<int>());
    EXPECT_TRUE(fs::exists(dir.path() / "a/out/adaptive" / ("eval-" + std::to_string(k)) / "model.toml"));
  }
  // sigma is not monotone round by round (when alpha_H moves onto a node, all of sigma^2 rests on that
  // node's fit); stated and asserted: it ends below the target and below 0.8 of round 0's (0.65 measured).
  EXPECT_LT(rounds.back()["hopf_sigma_deg"].get<double>(), 0.8 * rounds[0]["hopf_sigma_deg"].get<double>());
  const double h = rounds.back()["hopf_alpha_deg"], s = rounds.back()["hopf_sigma_deg"];
  EXPECT_LE(s, 0.025);
  EXPECT_LE(std::abs(h - exact), 2.0 * s);  // within 2 reported sigma of the exact generating value (95 %)
  EXPECT_LE(std::abs(h - exact), 0.03);     // and within 0.03 deg
  // The store says where its records come from: the model, never CFD.
  const ds::Campaign store = ds::read_campaign(dir / "a/out/campaign.h5");
  EXPECT_EQ(store.source, "model");
  EXPECT_NE(store.description.find("not CFD"), std::string::npos);
  for (const ds::Record& rec : store.records) EXPECT_EQ(rec.provenance.source, "model") << rec.name;
  // Each decided round is a file with the reason of every set.
  for (std::size_t k = 1; k < rounds.size(); ++k) {
    const std::string round = text_of(dir.path() / "a/out/adaptive" / ("round-" + std::to_string(k) + ".toml"));
    EXPECT_NE(round.find("# rule ("), std::string::npos) << round;
  }
}

TEST(AdaptiveCampaign, StopsCleanlyAtTheCaseBudget) {
  TempDir dir("adaptive_budget");
  write_inputs(dir, "a", std::string(kLoop) + "max_cases = 50\n");
  const RunResult r = run({"--quiet", "campaign", dir / "a/c.toml"});
  ASSERT_EQ(r.code, 0) << r.err << r.out;
  const nlohmann::json log = read_json(dir / "a/out/adaptive/log.json");
  EXPECT_EQ(log["stop_reason"], "case_budget");
  ASSERT_EQ(log["rounds"].size(), 1u);
  EXPECT_EQ(log["rounds"][0]["cases"], 45);
  EXPECT_FALSE(fs::exists(dir.path() / "a/out/adaptive/round-1.toml"));
}

TEST(AdaptiveCampaign, KilledLoopResumesWithTheSameRounds) {
  TempDir dir("adaptive_resume");
  // One generated round (max_rounds = 1, so the loop stops at the round limit): a short loop for the test.
  std::string loop(kLoop);
  loop.replace(loop.find("max_rounds = 5"), 14, "max_rounds = 1");
  write_inputs(dir, "reference", loop);
  write_inputs(dir, "killed", loop);
  ASSERT_EQ(wait_exit(spawn(dir.path() / "reference", {WINGROCK_EXECUTABLE, "--quiet", "campaign", "c.toml"})), 0);
  // Kill -9 once round 1 is decided (its cases are then being run), then rerun to the end.
  const pid_t pid = spawn(dir.path() / "killed", {WINGROCK_EXECUTABLE, "--quiet", "campaign", "c.toml"});
  const fs::path marker = dir.path() / "killed/out/adaptive/round-1.toml";
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(50);
  while (!fs::exists(marker) && std::chrono::steady_clock::now() < deadline)
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  kill(pid, SIGKILL);
  EXPECT_EQ(wait_exit(pid), 128 + SIGKILL);
  ASSERT_TRUE(fs::exists(marker));
  ASSERT_EQ(wait_exit(spawn(dir.path() / "killed", {WINGROCK_EXECUTABLE, "--quiet", "campaign", "c.toml"})), 0);
  const nlohmann::json a = read_json(dir / "reference/out/adaptive/log.json"), b = read_json(dir / "killed/out/adaptive/log.json");
  ASSERT_EQ(a["rounds"].size(), 2u);
  ASSERT_EQ(b["rounds"].size(), 2u);
  EXPECT_EQ(a["stop_reason"], "round_limit");
  EXPECT_EQ(b["stop_reason"], "round_limit");
  for (std::size_t k = 0; k < a["rounds"].size(); ++k) {
    // Equal to round-off: two processes' fits differ in the last digits (1e-14 relative measured in sigma,
    // likely a threaded reduction); the decisions are the round files, compared exactly below.
    EXPECT_NEAR(a["rounds"][k]["hopf_alpha_deg"].get<double>(), b["rounds"][k]["hopf_alpha_deg"].get<double>(), 1e-9)
        << "round " << k;
    EXPECT_NEAR(a["rounds"][k]["hopf_sigma_deg"].get<double>(), b["rounds"][k]["hopf_sigma_deg"].get<double>(),
                1e-10 * a["rounds"][k]["hopf_sigma_deg"].get<double>())
        << "round " << k;
    if (k > 0) {
      const std::string name = "round-" + std::to_string(k) + ".toml";
      EXPECT_EQ(text_of(dir.path() / "reference/out/adaptive" / name), text_of(dir.path() / "killed/out/adaptive" / name));
    }
  }
  EXPECT_TRUE(b["rounds"][0]["next_round_read_from_file"].get<bool>());  // round 1 was not decided again
  const ds::Campaign x = ds::read_campaign(dir / "reference/out/campaign.h5"), y = ds::read_campaign(dir / "killed/out/campaign.h5");
  ASSERT_EQ(x.records.size(), y.records.size());
  for (std::size_t i = 0; i < x.records.size(); ++i) {
    EXPECT_EQ(x.records[i].name, y.records[i].name);
    EXPECT_EQ(x.records[i].column("Cl"), y.records[i].column("Cl")) << x.records[i].name;
  }
}

TEST(AdaptiveCampaign, BadAdaptiveTablesNameTheKey) {
  TempDir dir("adaptive_bad");
  write_inputs(dir, "a", "target_sigma_deg = 0.1\n");
  // adaptive keys without the target: refused, naming the key (the mode is on only with a target).
  std::string text = campaign_text("max_rounds = 3\n");
  dir.write("a/c.toml", text);
  RunResult r = run({"--quiet", "campaign", dir / "a/c.toml"});
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("adaptive.executor"), std::string::npos) << r.err;
  // the model executor without a model file
  dir.write("a/d.toml", std::string(R"([campaign]
base_case = "base.toml"
[set.sweep]
kind = "static"
theta_deg = [20.0]
phi_deg = [0.0, 10.0]
[adaptive]
target_sigma_deg = 0.1
executor = "model"
)"));
  r = run({"--quiet", "campaign", dir / "a/d.toml"});
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("adaptive.model"), std::string::npos) << r.err;
  // a campaign without a forced set
  dir.write("a/e.toml", std::string(R"([campaign]
base_case = "base.toml"
[set.sweep]
kind = "static"
theta_deg = [20.0]
phi_deg = [0.0, 10.0]
[adaptive]
target_sigma_deg = 0.1
executor = "model"
model = ")") + model_path() + "\"\n");
  r = run({"--quiet", "campaign", dir / "a/e.toml"});
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("forced set"), std::string::npos) << r.err;
}
