// wingrock campaign: expansion of a campaign file (names, the rolled wing posed through the free stream by
// the rig's exact formulas), bad campaign files (FILE:LINE and the key), completion and skipping, kill -9 at
// several moments followed by a rerun (the store equals an uninterrupted run's, bit for bit), SIGTERM
// likewise (a clean stop, no case marked failed), a second process on a locked folder refused, stale
// records of replanned cases kept out of the store, and
// `mpirun -np 2` giving the same store as a serial run. The cases are small Euler channel solves (seconds);
// the reference of the crash and MPI checks is the serial uninterrupted run of the same campaign.

#include "wingrock/campaign_command.hpp"

#include <fcntl.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/file.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdlib>
#include <fstream>
#include <iterator>
#include <map>
#include <sstream>
#include <thread>

#include "cli_test_support.hpp"
#include "wingrock/campaign_plan.hpp"
#include "wingrock/campaign_runner.hpp"
#include "wingrock/datasets/campaign.hpp"
#include "wingrock/solve_case.hpp"

using namespace wingrock::cli;
using namespace wingrock::cli::testing;
namespace fs = std::filesystem;
namespace ds = wingrock::datasets;

namespace {

constexpr double kDeg = 3.14159265358979323846 / 180.0;

const char* kBase = R"([mesh]
generator = "channel"
cells = [12, 1, 4]

[flow]
mach = 0.5

[solver]
max_iterations = 80
cfl_start = 10.0

[output]
checkpoint_interval = 5
cgns = false
)";

std::string campaign_text(const std::string& directory = "out") {
  return "[campaign]\ndescription = \"channel trial\"\nbase_case = \"base.toml\"\ndirectory = \"" + directory +
         "\"\n\n[set.sweep]\nkind = \"static\"\ntheta_deg = [0.0, 4.0]\nphi_deg = [0.0, 30.0]\n";
}

// Every record: name, kind, conditions and columns equal, bit for bit.
void expect_same_store(const fs::path& a, const fs::path& b) {
  const ds::Campaign x = ds::read_campaign(a), y = ds::read_campaign(b);
  ASSERT_EQ(x.records.size(), y.records.size());
  for (std::size_t i = 0; i < x.records.size(); ++i) {
    const ds::Record &r = x.records[i], &s = y.records[i];
    EXPECT_EQ(r.name, s.name);
    EXPECT_EQ(r.kind, s.kind);
    EXPECT_EQ(r.conditions.alpha, s.conditions.alpha);
    ASSERT_EQ(r.columns.size(), s.columns.size()) << r.name;
    for (std::size_t k = 0; k < r.columns.size(); ++k) {
      EXPECT_EQ(r.columns[k].name, s.columns[k].name);
      EXPECT_EQ(r.columns[k].values, s.columns[k].values) << r.name << " column " << r.columns[k].name;
    }
    EXPECT_EQ(r.provenance.case_toml, s.provenance.case_toml) << r.name;
  }
}

// Runs the wingrock program in `cwd` with `args`; returns the child's pid (not waited for).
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

// Folders `names` under `root`, each with kBase and campaign_text() (the same campaign run two ways).
void write_campaign_folders(const fs::path& root, std::initializer_list<const char*> names) {
  for (const char* sub : names) {
    fs::create_directories(root / sub);
    std::ofstream(root / sub / "base.toml") << kBase;
    std::ofstream(root / sub / "c.toml") << campaign_text();
  }
}

int wait_exit(pid_t pid) {
  int status = 0;
  waitpid(pid, &status, 0);
  return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
}

// An unsteady base case: the channel of kBase rolling about x through its centre (law replaced by the sets).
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

[output]
checkpoint_interval = 2
cgns = false
)";

}  // namespace

TEST(CampaignPlan, ExpandsSetsIntoNamedCasesWithTheRolledWingPosedExactly) {
  TempDir dir("campaign_plan");
  dir.write("base.toml", kBase);
  const CampaignPlan plan = load_campaign(dir.write("c.toml", campaign_text()));
  ASSERT_EQ(plan.cases.size(), 4u);
  EXPECT_EQ(plan.cases[0].name, "static_sweep_a0_p0");
  EXPECT_EQ(plan.cases[3].name, "static_sweep_a4_p30");
  // docs/conventions.md: tan alpha = tan theta cos phi, sin beta = sin theta sin phi (exact, 1e-12 deg).
  const SolveCase c = load_solve_case_text(plan.cases[3].case_toml, "case", dir.path());
  EXPECT_NEAR(std::tan(c.free_stream.alpha), std::tan(4.0 * kDeg) * std::cos(30.0 * kDeg), 1e-14);
  EXPECT_NEAR(std::sin(c.free_stream.beta), std::sin(4.0 * kDeg) * std::sin(30.0 * kDeg), 1e-14);
  // The rest of the base case is kept.
  EXPECT_NEAR(c.free_stream.mach, 0.5, 1e-15);
}

TEST(CampaignCommand, ForcedAndFreeSetsRunTheUnsteadySolverIntoTheStore) {
  TempDir dir("campaign_unsteady");
  dir.write("rolling.toml", kRollingBase);
  const std::string file = dir.write("c.toml", R"([campaign]
base_case = "rolling.toml"

[set.osc]
kind = "forced"
theta_deg = [5.0]
phi0_deg = [0.0]
amplitude_deg = [10.0]
frequency_Hz = [5.0]
cycles = 0.5
steps_per_cycle = 8
settle_steps = 1          # the precursor (wing held, a static record) must load for a forced set too
settle_inner_iterations = 5

[set.release]
kind = "free"
theta_deg = [5.0]
phi0_deg = [10.0]
inertia_kg_m2 = 0.05
time_step_s = 0.02
duration_s = 0.08
)");
  const CampaignPlan plan = load_campaign(file);
  ASSERT_EQ(plan.cases.size(), 2u);
  EXPECT_EQ(plan.cases[0].name, "forced_osc_a5_p0_d10_f5");
  EXPECT_EQ(plan.cases[1].name, "free_release_a5_p10");
  const RunResult r = run({"--quiet", "campaign", file});
  ASSERT_EQ(r.code, 0) << r.err << r.out;
  const ds::Campaign store = ds::read_campaign(dir.path() / "campaign" / "campaign.h5");
  const ds::Record* forced = store.find("forced_osc_a5_p0_d10_f5");
  const ds::Record* free = store.find("free_release_a5_p10");
  ASSERT_TRUE(forced && free);
  EXPECT_EQ(forced->kind, ds::RecordKind::forced);
  ASSERT_TRUE(forced->forced.has_value());
  // The prescribed motion, exactly: phi(t) = 10 deg sin(2 pi 5 t) at t = n dt, dt = 1 / (5 * 8) s.
  ASSERT_EQ(forced->size(), 4u);
  for (std::size_t i = 0; i < forced->size(); ++i)
    EXPECT_NEAR(forced->column("phi")[i], 10.0 * kDeg * std::sin(2.0 * 3.14159265358979323846 * 5.0 * forced->column("t")[i]), 1e-12);
  EXPECT_NEAR(forced->conditions.alpha, 5.0 * kDeg, 1e-15);
  EXPECT_EQ(free->kind, ds::RecordKind::free);
  ASSERT_EQ(free->size(), 4u);  // duration 0.08 s / 0.02 s
  EXPECT_NEAR(free->conditions.inertia, 0.05, 1e-15);
}

// settle_steps: the case starts from the flow of a precursor with the wing held at the release angle.
// The campaign's record equals the two runs made by hand (`wingrock solve settle.toml --out settle`, then
// `wingrock solve case.toml`), bit for bit, and differs from the impulsive start's (the same case
// without settle_steps): the wiring, not the physics, is what this checks.
TEST(CampaignCommand, SettledCasesStartFromTheirHeldPrecursor) {
  TempDir dir("campaign_settle");
  dir.write("rolling.toml", kRollingBase);
  const std::string set = R"(
[set.release]
kind = "free"
theta_deg = [5.0]
phi0_deg = [10.0]
inertia_kg_m2 = 0.05
time_step_s = 0.02
duration_s = 0.08
)";
  const std::string file = dir.write("c.toml", "[campaign]\nbase_case = \"rolling.toml\"\n" + set +
                                                   "settle_steps = 2\nsettle_inner_iterations = 40\n");
  const CampaignPlan plan = load_campaign(file);
  ASSERT_EQ(plan.cases.size(), 1u);
  const CampaignCase& c = plan.cases[0];
  EXPECT_NE(c.case_toml.find("initial_state = 'settle/checkpoint.h5'"), std::string::npos) << c.case_toml;
  EXPECT_NE(c.settle_toml.find("law = 'fixed'"), std::string::npos) << c.settle_toml;
  EXPECT_NE(c.settle_toml.find("theta0_deg = 10.0"), std::string::npos) << c.settle_toml;
  EXPECT_NE(c.settle_toml.find("time_step_s = 20.0"), std::string::npos) << c.settle_toml;
  EXPECT_NE(c.settle_toml.find("inner_iterations = 40"), std::string::npos) << c.settle_toml;
  EXPECT_NE(c.settle_toml.find("record_kind = 'static'"), std::string::npos) << c.settle_toml;
  const RunResult r = run({"--quiet", "campaign", file});
  ASSERT_EQ(r.code, 0) << r.err << r.out;
  const fs::path case_dir = dir.path() / "campaign" / "cases" / c.name;
  ASSERT_TRUE(fs::exists(case_dir / "settle" / "checkpoint.h5"));

  // By hand, in a copy of the case folder's two files.
  const fs::path hand = dir.path() / "hand";
  fs::create_directories(hand);
  fs::copy_file(case_dir / "settle.toml", hand / "settle.toml");
  fs::copy_file(case_dir / "case.toml", hand / "case.toml");
  ASSERT_EQ(run({"--quiet", "solve", (hand / "settle.toml").string(), "--out", (hand / "settle").string()}).code, 0);
  ASSERT_EQ(run({"--quiet", "solve", (hand / "case.toml").string(), "--out", (hand / "solve").string()}).code, 0);
  const ds::Campaign store = ds::read_campaign(dir.path() / "campaign" / "campaign.h5");
  const ds::Record* campaign_record = store.find(c.name);
  const ds::Campaign by_hand = ds::read_campaign(hand / "solve" / "campaign.h5");
  ASSERT_TRUE(campaign_record && by_hand.find(c.name));
  EXPECT_EQ(campaign_record->column("Cl"), by_hand.find(c.name)->column("Cl"));
  EXPECT_EQ(campaign_record->column("phi"), by_hand.find(c.name)->column("phi"));

  const std::string impulsive = dir.write("i.toml", "[campaign]\nbase_case = \"rolling.toml\"\ndirectory = \"imp\"\n" + set);
  const RunResult shown = run({"campaign", impulsive});  // not quiet: the running case's first step line is shown
  ASSERT_EQ(shown.code, 0) << shown.err;
  EXPECT_NE(shown.err.find("campaign: " + c.name + ": step 1/4"), std::string::npos) << shown.err;
  const ds::Campaign impulsive_store = ds::read_campaign(dir.path() / "imp" / "campaign.h5");
  const ds::Record* started = impulsive_store.find(c.name);
  ASSERT_TRUE(started);
  EXPECT_NE(started->column("Cl")[0], campaign_record->column("Cl")[0]);
  // A rerun finds the case complete (the precursor's file is part of the plan).
  const RunResult again = run({"campaign", file});
  EXPECT_EQ(again.code, 0);
  EXPECT_EQ(again.err.find("starting"), std::string::npos) << again.err;
}

TEST(CampaignPlan, HigherPrioritySetsStartFirstThenTheCostliest) {
  TempDir dir("campaign_priority");
  dir.write("base.toml", kBase);
  dir.write("rolling.toml", kRollingBase);
  // Without priorities the 4-step free cases (cost 4) start before the static points (cost 50 each)
  // only if costlier; with the static set's priority 1 every static point starts first.
  const std::string sets =
      "[set.free]\nkind = \"free\"\nbase_case = \"rolling.toml\"\ntheta_deg = [5.0]\nphi0_deg = [5.0, 10.0]\n"
      "inertia_kg_m2 = 1.0\nduration_s = 2.0\ntime_step_s = 0.02\n";
  const CampaignPlan plain = load_campaign(dir.write("plain.toml", campaign_text() + sets));
  const CampaignPlan ranked = load_campaign(dir.write("ranked.toml", campaign_text() + "priority = 1\n" + sets));
  auto names = [](const CampaignPlan& p) {
    std::vector<std::string> n;
    for (std::size_t i : start_order(p)) n.push_back(p.cases[i].name);
    return n;
  };
  // free: 100 steps each (cost 100) > static (50): costliest first; ties keep plan order.
  EXPECT_EQ(names(plain), (std::vector<std::string>{"free_free_a5_p5", "free_free_a5_p10", "static_sweep_a0_p0",
                                                    "static_sweep_a0_p30", "static_sweep_a4_p0", "static_sweep_a4_p30"}));
  EXPECT_EQ(names(ranked), (std::vector<std::string>{"static_sweep_a0_p0", "static_sweep_a0_p30", "static_sweep_a4_p0",
                                                     "static_sweep_a4_p30", "free_free_a5_p5", "free_free_a5_p10"}));
}

TEST(CampaignPlan, BadFilesNameTheKey) {
  TempDir dir("campaign_bad");
  dir.write("base.toml", kBase);
  auto error_of = [&](const std::string& text) {
    const RunResult r = run({"campaign", dir.write("c.toml", text)});
    EXPECT_EQ(r.code, 2) << r.err;
    return r.err;
  };
  const std::string typo = error_of(campaign_text() + "phi_dge = [1.0]\n");
  EXPECT_NE(typo.find("c.toml:10"), std::string::npos) << typo;
  EXPECT_NE(typo.find("did you mean 'set.sweep.phi_deg'"), std::string::npos) << typo;
  const std::string missing = error_of("[campaign]\nbase_case = \"nothere.toml\"\n[set.s]\nkind = \"static\"\ntheta_deg = [1.0]\nphi_deg = [0.0]\n");
  EXPECT_NE(missing.find("campaign.base_case"), std::string::npos) << missing;
  const std::string empty = error_of("[campaign]\nbase_case = \"base.toml\"\n[set.s]\nkind = \"static\"\ntheta_deg = []\nphi_deg = [0.0]\n");
  EXPECT_NE(empty.find("set.s.theta_deg"), std::string::npos) << empty;
  const std::string twice = error_of("[campaign]\nbase_case = \"base.toml\"\n[set.s]\nkind = \"static\"\ntheta_deg = [1.0]\nphi_deg = [2.0, 2.0]\n");
  EXPECT_NE(twice.find("listed twice"), std::string::npos) << twice;
  const std::string kind = error_of("[campaign]\nbase_case = \"base.toml\"\n[set.s]\nkind = \"statik\"\ntheta_deg = [1.0]\nphi_deg = [2.0]\n");
  EXPECT_NE(kind.find("set.s.kind"), std::string::npos) << kind;
  // A key of another kind, and an unsteady set on a steady base case.
  const std::string other = error_of("[campaign]\nbase_case = \"base.toml\"\n[set.s]\nkind = \"static\"\ntheta_deg = [1.0]\nphi_deg = [2.0]\nomega_hat = [0.05]\n");
  EXPECT_NE(other.find("c.toml:7: key 'set.s.omega_hat': not used by static sets"), std::string::npos) << other;
  const std::string steady = error_of("[campaign]\nbase_case = \"base.toml\"\n[set.s]\nkind = \"forced\"\ntheta_deg = [1.0]\nphi0_deg = [0.0]\namplitude_deg = [5.0]\nfrequency_Hz = [1.0]\n");
  EXPECT_NE(steady.find("needs an unsteady base case"), std::string::npos) << steady;
}

TEST(CampaignCommand, RunsSkipsCompleteCasesAndJoinsStaticSweeps) {
  TempDir dir("campaign_run");
  dir.write("base.toml", kBase);
  const std::string file = dir.write("c.toml", campaign_text());
  const RunResult first = run({"--quiet", "campaign", file, "--json", dir / "first.json"});
  ASSERT_EQ(first.code, 0) << first.err;
  const auto j = nlohmann::json::parse(std::ifstream(dir / "first.json"));
  EXPECT_EQ(j["ran"], 4);
  const ds::Campaign store = ds::read_campaign(dir.path() / "out" / "campaign.h5");
  ASSERT_EQ(store.records.size(), 2u);  // one phi sweep per theta
  EXPECT_EQ(store.records[0].name, "static_sweep_a0");
  EXPECT_EQ(store.records[1].column("phi"), (std::vector<double>{0.0, 30.0 * kDeg}));
  EXPECT_NEAR(store.records[1].conditions.alpha, 4.0 * kDeg, 1e-15);
  // Each point is the steady solve of its own case file: the same numbers as `wingrock solve` on it.
  const RunResult alone = run({"--quiet", "solve", (dir.path() / "out/cases/static_sweep_a4_p30/case.toml").string(),
                               "--out", dir / "alone", "--json", dir / "alone.json"});
  ASSERT_EQ(alone.code, 0) << alone.err;
  const auto a = nlohmann::json::parse(std::ifstream(dir / "alone.json"));
  EXPECT_EQ(store.records[1].column("Cl")[1], a["coefficients"]["Cl"].get<double>());
  EXPECT_EQ(store.records[1].column("CL")[1], a["coefficients"]["CL"].get<double>());
  // A rerun finds every case complete.
  const RunResult again = run({"--quiet", "campaign", file, "--json", dir / "again.json"});
  ASSERT_EQ(again.code, 0) << again.err;
  const auto k = nlohmann::json::parse(std::ifstream(dir / "again.json"));
  EXPECT_EQ(k["ran"], 0);
  EXPECT_EQ(k["already_complete"], 4);
}

TEST(CampaignCommand, KillNineAtAnyMomentThenRerunGivesTheUninterruptedStore) {
  TempDir dir("campaign_kill");
  write_campaign_folders(dir.path(), {"reference", "killed"});
  ASSERT_EQ(wait_exit(spawn(dir.path() / "reference", {WINGROCK_EXECUTABLE, "--quiet", "campaign", "c.toml"})), 0);
  // Kill at growing delays (inside the first case, between cases, late), each time rerunning the rest
  // partially, then finish: the store must equal the reference and read back at every stage.
  for (int delay_ms : {150, 600, 1500, 3000}) {
    const pid_t pid = spawn(dir.path() / "killed", {WINGROCK_EXECUTABLE, "--quiet", "campaign", "c.toml"});
    std::this_thread::sleep_for(std::chrono::milliseconds(delay_ms));
    kill(pid, SIGKILL);
    wait_exit(pid);
    const fs::path store = dir.path() / "killed" / "out" / "campaign.h5";
    if (fs::exists(store)) EXPECT_NO_THROW(ds::read_campaign(store)) << "after kill at " << delay_ms << " ms";
  }
  ASSERT_EQ(wait_exit(spawn(dir.path() / "killed", {WINGROCK_EXECUTABLE, "--quiet", "campaign", "c.toml"})), 0);
  expect_same_store(dir.path() / "reference" / "out" / "campaign.h5", dir.path() / "killed" / "out" / "campaign.h5");
}

TEST(CampaignCommand, SigtermAtAnyMomentStopsCleanlyAndTheRerunGivesTheUninterruptedStore) {
  TempDir dir("campaign_term");
  write_campaign_folders(dir.path(), {"reference", "stopped"});
  ASSERT_EQ(wait_exit(spawn(dir.path() / "reference", {WINGROCK_EXECUTABLE, "--quiet", "campaign", "c.toml"})), 0);
  // SIGTERM inside a case or between cases: the run stops with exit 1 (or had finished: 0), names the
  // stop, marks no case failed (a stopped case is resumed, not skipped as failed), and the rerun finishes.
  // The delay doubles until a run finishes before its signal, so signals land at start-up, inside cases
  // and between them whatever the machine's speed.
  int stopped_cleanly = 0, code = 1;
  for (int delay_ms = 10; code != 0 && delay_ms < 60000; delay_ms *= 2) {
    const std::string err = (dir.path() / ("err" + std::to_string(delay_ms) + ".txt")).string();
    const pid_t pid = spawn(dir.path() / "stopped",
                            {"sh", "-c", std::string("exec ") + WINGROCK_EXECUTABLE + " --quiet campaign c.toml 2> " + err});
    std::this_thread::sleep_for(std::chrono::milliseconds(delay_ms));
    kill(pid, SIGTERM);
    code = wait_exit(pid);
    EXPECT_TRUE(code == 0 || code == 1 || code == 128 + SIGTERM) << "exit " << code << " after SIGTERM at " << delay_ms << " ms";
    if (code == 1) {
      ++stopped_cleanly;
      std::ifstream in(err);
      const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
      EXPECT_NE(text.find("campaign stopped"), std::string::npos) << text;
    }
    for (const auto& entry : fs::recursive_directory_iterator(dir.path() / "stopped"))
      EXPECT_NE(entry.path().filename(), "failed.txt") << entry.path() << " after SIGTERM at " << delay_ms << " ms";
  }
  EXPECT_GE(stopped_cleanly, 1) << "no SIGTERM reached a running campaign";
  ASSERT_EQ(wait_exit(spawn(dir.path() / "stopped", {WINGROCK_EXECUTABLE, "--quiet", "campaign", "c.toml"})), 0);
  expect_same_store(dir.path() / "reference" / "out" / "campaign.h5", dir.path() / "stopped" / "out" / "campaign.h5");
}

TEST(CampaignRunner, ACaseThatFailsAfterASignalStopsTheCampaignAndIsNotMarkedFailed) {
  TempDir dir("campaign_term_fail");
  dir.write("base.toml", kBase);
  const CampaignPlan plan = load_campaign(dir.write("c.toml", campaign_text()));
  // The first case gets a SIGTERM and then fails for another reason (as a solver cut short can): the
  // campaign must stop (not go on to the next case), and the case must stay resumable (no failed.txt).
  int calls = 0;
  const CaseRunner runner = [&](const CampaignCase&, const fs::path&, bool) -> std::vector<ds::Record> {
    ++calls;
    std::raise(SIGTERM);
    throw std::runtime_error("the solve exited with code 2 (diverged)");
  };
  MpiSession serial;
  std::ostringstream out, err;
  const CommandContext context{out, err, true, "test"};
  EXPECT_THROW(run_campaign(plan, dir.path() / "out", runner, serial, context), std::runtime_error);
  EXPECT_EQ(calls, 1);
  for (const auto& entry : fs::recursive_directory_iterator(dir.path() / "out"))
    EXPECT_NE(entry.path().filename(), "failed.txt") << entry.path();
}

// A case that failed is skipped by a rerun of the same plan (failed.txt says why) and run again once its
// plan changes, the precursor (settle.toml) included: a fixed precursor is a new case, not an old failure.
TEST(CampaignRunner, AFailedCaseIsRetriedWhenItsPlanChanges) {
  TempDir dir("campaign_failed_retry");
  dir.write("base.toml", kBase);
  CampaignPlan plan = load_campaign(dir.write("c.toml", campaign_text()));
  const std::string victim = plan.cases[0].name;
  std::map<std::string, int> calls;
  bool fail = true;
  std::ostringstream out, err;
  const CommandContext context{out, err, true, "test"};
  const CaseRunner solve = solve_case_runner(context);
  const CaseRunner runner = [&](const CampaignCase& c, const fs::path& case_dir, bool resume) {
    ++calls[c.name];
    if (c.name == victim && fail) throw std::runtime_error("bad precursor");
    CampaignCase without_precursor = c;  // the test's "precursor" is only a changed text: not run
    without_precursor.settle_toml.clear();
    return solve(without_precursor, case_dir, resume);
  };
  auto run_once = [&] {
    try {
      MpiSession serial;  // one per run: its case counter starts at 0
      return run_campaign(plan, dir.path() / "out", runner, serial, context).failed;
    } catch (const std::exception&) {
      return -1;  // the campaign reports its failures by throwing
    }
  };
  run_once();
  ASSERT_EQ(calls[victim], 1);
  ASSERT_TRUE(fs::exists(dir.path() / "out" / "cases" / victim / "failed.txt"));
  fail = false;
  run_once();
  EXPECT_EQ(calls[victim], 1) << "the same plan: the failure stands";
  plan.cases[0].settle_toml = "# a corrected precursor\n";
  run_once();
  EXPECT_EQ(calls[victim], 2) << "a changed precursor: the case runs again";
  EXPECT_FALSE(fs::exists(dir.path() / "out" / "cases" / victim / "failed.txt"));
}

TEST(CampaignCommand, ASecondProcessOnTheSameFolderIsRefused) {
  TempDir dir("campaign_lock");
  dir.write("base.toml", kBase);
  const std::string file = dir.write("c.toml", campaign_text());
  // Hold the folder's lock as a running campaign would (flock on out/campaign.lock).
  fs::create_directories(dir.path() / "out");
  const std::string lock_file = (dir.path() / "out" / "campaign.lock").string();
  const int fd = ::open(lock_file.c_str(), O_RDWR | O_CREAT, 0644);
  ASSERT_GE(fd, 0);
  ASSERT_EQ(::flock(fd, LOCK_EX | LOCK_NB), 0);
  ASSERT_EQ(::write(fd, "4242\n", 5), 5);
  const RunResult refused = run({"--quiet", "campaign", file});
  EXPECT_EQ(refused.code, 1);
  EXPECT_NE(refused.err.find("in use by another wingrock campaign (process 4242"), std::string::npos) << refused.err;
  EXPECT_FALSE(fs::exists(dir.path() / "out" / "campaign.h5"));
  EXPECT_TRUE(fs::is_empty(dir.path() / "out" / "cases"));
  ::close(fd);  // the other process ends: the folder is free again
  const RunResult after = run({"--quiet", "campaign", file});
  EXPECT_EQ(after.code, 0) << after.err;
}

TEST(CampaignCommand, TheStoreHoldsOnlyCasesCompleteUnderThePlan) {
  TempDir dir("campaign_stale");
  dir.write("base.toml", kBase);
  const std::string file = dir.write("c.toml", campaign_text());
  ASSERT_EQ(run({"--quiet", "campaign", file}).code, 0);
  // A case whose plan changed (here: edited by hand) keeps its old record.h5 until it is rerun; the store
  // must not count that record as the case's result.
  const fs::path planned = dir.path() / "out" / "cases" / "static_sweep_a4_p30" / "case.toml";
  std::ofstream(planned, std::ios::app) << "\n# edited\n";
  wingrock::cli::write_campaign_store(load_campaign(file), dir.path() / "out");
  const ds::Campaign store = ds::read_campaign(dir.path() / "out" / "campaign.h5");
  ASSERT_EQ(store.records.size(), 2u);
  EXPECT_EQ(store.records[1].name, "static_sweep_a4");
  EXPECT_EQ(store.records[1].column("phi"), (std::vector<double>{0.0}));  // the edited 30-deg point left out
}

TEST(CampaignCommand, MpirunWithTwoRanksGivesTheSerialStore) {
  if (std::system("command -v mpirun > /dev/null 2>&1") != 0) GTEST_SKIP() << "mpirun not installed (openmpi-bin)";
  TempDir dir("campaign_mpi");
  write_campaign_folders(dir.path(), {"serial", "mpi"});
  ASSERT_EQ(wait_exit(spawn(dir.path() / "serial", {WINGROCK_EXECUTABLE, "--quiet", "campaign", "c.toml"})), 0);
  // Open MPI refuses root without these; --oversubscribe: CI machines may report fewer slots than 2.
  setenv("OMPI_ALLOW_RUN_AS_ROOT", "1", 1);
  setenv("OMPI_ALLOW_RUN_AS_ROOT_CONFIRM", "1", 1);
  ASSERT_EQ(wait_exit(spawn(dir.path() / "mpi", {"mpirun", "--oversubscribe", "-np", "2", WINGROCK_EXECUTABLE,
                                                 "--quiet", "campaign", "c.toml", "--json", "mpi.json"})),
            0);
  const auto j = nlohmann::json::parse(std::ifstream(dir.path() / "mpi" / "mpi.json"));
  EXPECT_EQ(j["ranks"], 2);
  EXPECT_EQ(j["ran"], 4);
  expect_same_store(dir.path() / "serial" / "out" / "campaign.h5", dir.path() / "mpi" / "out" / "campaign.h5");
}
