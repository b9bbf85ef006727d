// wingrock solve on unsteady cases ([time], [motion.<node>], [component.<name>]):
//   - bad input exits 2 with one line naming the file, line and key: a component outside the background,
//     a loop in the motion tree, free motion without inertia, a time step given twice, a law parameter of
//     another law, unsteady tables in a steady case;
//   - a rolling channel (walls, so a rolling moment) runs: history.csv with one row per step whose phi is
//     the prescribed law, summary.json with time_steps / overset / history, a `forced` campaign record
//     with the conditions, that `wingrock derivatives` reads;
//   - stopped after some steps and resumed with --resume, the history equals the uninterrupted run's;
//   - an overset pair of boxes keeps a uniform stream with zero orphans and writes the OversetRole field;
//   - every shipped unsteady example loads (running them takes minutes per step: DISABLED_ test below).

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <numbers>

#include "cli_test_support.hpp"
#include "wingrock/datasets/campaign.hpp"
#include "wingrock/fullorder/cgns_io.hpp"
#include "wingrock/solve_case.hpp"

using namespace wingrock::cli;
using namespace wingrock::cli::testing;
namespace fs = std::filesystem;
namespace ds = wingrock::datasets;

namespace {

constexpr double kPi = std::numbers::pi;

// A 3 m x 0.1 m x 1 m channel with a bump, 12 x 1 x 4 cells, rolling 10 deg sin(2 pi 5 t) about x through
// its centre, alpha = 5 deg (rolled walls see a sideslip: a rolling moment); 8 steps per period.
std::string rolling_channel(int steps, const std::string& extra = "") {
  return R"([mesh]
generator = "channel"
cells = [12, 1, 4]
motion = "wing"

[motion.wing]
law = "fourier"
frequency_Hz = 5.0
amplitude_deg = 10.0
origin_m = [1.5, 0.05, 0.5]

[flow]
mach = 0.4
alpha_deg = 5.0

[time]
steps = )" + std::to_string(steps) +
         R"(
steps_per_period = 8
inner_iterations = 8

[output]
checkpoint_interval = 3
)" + extra;
}

// A uniform stream through a 6^3 background box with a 4^3 box turning inside it.
std::string overset_boxes(const std::string& inner_lower = "-0.6", const std::string& inner_upper = "0.6") {
  return R"([component.background]
generator = "box"
cells = [6, 6, 6]
lower_m = [-2.0, -2.0, -2.0]
upper_m = [2.0, 2.0, 2.0]

[component.inner]
generator = "box"
cells = [8, 8, 8]
lower_m = [)" + inner_lower + ", " + inner_lower + ", " + inner_lower + R"(]
upper_m = [)" + inner_upper + ", " + inner_upper + ", " + inner_upper + R"(]
motion = "turn"

[motion.turn]
law = "constant_rate"
rate_deg_s = 200.0

[flow]
mach = 0.3
alpha_deg = 5.0

[time]
steps = 3
time_step_s = 0.01
inner_iterations = 5
inner_residual_floor = 1e-13

[output]
snapshot_interval = 1
)";
}

RunResult solve(const TempDir& dir, const std::string& text, const std::vector<std::string>& more = {}) {
  const std::string path = dir.write("case.toml", text);
  std::vector<std::string> args = {"solve", path, "--out", dir / "out", "--quiet"};
  args.insert(args.end(), more.begin(), more.end());
  return run(args);
}

std::vector<std::vector<std::string>> csv_rows(const fs::path& path) {
  std::vector<std::vector<std::string>> rows;
  std::ifstream in(path);
  for (std::string line; std::getline(in, line);) {
    if (line.empty() || line[0] == '#' || line.rfind("step,", 0) == 0) continue;
    std::vector<std::string> cells;
    std::stringstream s(line);
    for (std::string c; std::getline(s, c, ',');) cells.push_back(c);
    rows.push_back(cells);
  }
  return rows;
}

std::string replaced(std::string text, const std::string& from, const std::string& to) {
  const auto at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  if (at != std::string::npos) text.replace(at, from.size(), to);
  return text;
}

void expect_error(const RunResult& r, const std::string& fragment) {
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_NE(r.err.find(fragment), std::string::npos) << r.err;
}

}  // namespace

TEST(UnsteadyCase, BadInputNamesTheKey) {
  TempDir dir("unsteady_bad");
  // A component partly outside the background.
  expect_error(solve(dir, overset_boxes("1.5", "2.5")), "case.toml:8: [component.inner]: overset assembly: ");
  // A loop in the motion tree.
  std::string text = replaced(rolling_channel(2), "[motion.wing]\n",
                              "[motion.a]\nparent = \"wing\"\nlaw = \"fixed\"\n\n[motion.wing]\nparent = \"a\"\n");
  expect_error(solve(dir, text), "the motion tree has a loop");
  // Free motion without inertia.
  text = replaced(rolling_channel(2), "law = \"fourier\"\nfrequency_Hz = 5.0\namplitude_deg = 10.0\n", "law = \"free_roll\"\n");
  text = replaced(text, "steps_per_period = 8", "time_step_s = 0.01");
  expect_error(solve(dir, text), "case.toml:7: key 'motion.wing.law': free_roll needs motion.wing.inertia_kg_m2");
  // Both time steps.
  text = replaced(rolling_channel(2), "steps_per_period = 8", "steps_per_period = 8\ntime_step_s = 0.01");
  expect_error(solve(dir, text), "key 'time.steps': give exactly one of time.time_step_s and time.steps_per_period");
  // A parameter of another law.
  text = replaced(rolling_channel(2), "amplitude_deg = 10.0", "amplitude_deg = 10.0\ntheta_end_deg = 4.0");
  expect_error(solve(dir, text), "case.toml:10: key 'motion.wing.theta_end_deg': not used by law \"fourier\"");
  // An unknown motion node.
  text = replaced(rolling_channel(2), "motion = \"wing\"", "motion = \"wnig\"");
  expect_error(solve(dir, text), "case.toml:4: key 'mesh.motion': no motion node 'wnig' (nodes: wing)");
  // Unsteady tables in a steady case.
  expect_error(solve(dir, "[mesh]\ngenerator = \"channel\"\n[flow]\nmach = 0.5\n[motion.wing]\nlaw = \"fixed\"\n"),
               "case.toml:6: key 'motion.wing.law': used only by unsteady cases: add time.steps");
  EXPECT_FALSE(fs::exists(dir / "out/history.csv"));
}

TEST(UnsteadyCase, RollingChannelWritesHistoryCampaignAndSummary) {
  TempDir dir("unsteady_channel");
  const RunResult r = solve(dir, rolling_channel(24), {"--json", dir / "summary.json"});
  ASSERT_EQ(r.code, 0) << r.err;
  const auto rows = csv_rows(dir / "out/history.csv");
  ASSERT_EQ(rows.size(), 24u);
  const double dt = 1.0 / (5.0 * 8);
  for (std::size_t k = 0; k < rows.size(); ++k) {
    const double t = (k + 1) * dt;
    EXPECT_NEAR(std::stod(rows[k][1]), t, 1e-12);                                               // t
    EXPECT_NEAR(std::stod(rows[k][2]), 10.0 * kPi / 180 * std::sin(2 * kPi * 5.0 * t), 1e-12);  // phi: the law
  }
  const auto summary = read_json(dir / "summary.json");
  EXPECT_EQ(summary["time_steps"], 24);
  EXPECT_EQ(summary["overset"]["orphans"], 0);
  EXPECT_EQ(summary["overset"]["receptor_cells"], 0);
  EXPECT_EQ(summary["overset"]["assembly_fraction_of_step"], 0.0);
  EXPECT_EQ(summary["history"], dir / "out/history.csv");
  EXPECT_EQ(summary["stop_reason"], "completed");

  const ds::Campaign campaign = ds::read_campaign(dir / "out/campaign.h5");
  ASSERT_EQ(campaign.records.size(), 1u);
  const ds::Record& rec = campaign.records[0];
  EXPECT_EQ(rec.name, "case");
  EXPECT_EQ(rec.kind, ds::RecordKind::forced);
  ASSERT_TRUE(rec.forced.has_value());
  EXPECT_NEAR(rec.forced->amplitude, 10.0 * kPi / 180, 1e-15);
  EXPECT_EQ(rec.forced->frequency, 5.0);
  EXPECT_EQ(rec.size(), 24u);
  for (const char* column : {"t", "phi", "p", "Cl", "CL", "CD", "CY", "Cm", "Cn"}) EXPECT_TRUE(rec.has_column(column)) << column;
  const double V = 0.4 * std::sqrt(1.4 * 287.058 * 300.0);
  EXPECT_NEAR(rec.conditions.speed, V, 1e-9);
  EXPECT_NEAR(rec.conditions.density, 101325.0 / (287.058 * 300.0), 1e-12);
  EXPECT_EQ(rec.conditions.mach, 0.4);
  EXPECT_NE(rec.provenance.case_toml.find("[motion.wing]"), std::string::npos);
  // p is the law's derivative
  EXPECT_NEAR(rec.column("p")[0], 10.0 * kPi / 180 * 2 * kPi * 5.0 * std::cos(2 * kPi * 5.0 * dt), 1e-9);
  double moment = 0.0;
  for (double cl : rec.column("Cl")) moment = std::max(moment, std::abs(cl));
  EXPECT_GT(moment, 0.0);  // the bump loads the rolling walls

  // `wingrock derivatives` reads the CFD record directly.
  const RunResult d = run({"derivatives", dir / "out/campaign.h5", "--no-plots", "--transient-periods", "1",
                           "--json", dir / "derivatives.json"});
  ASSERT_EQ(d.code, 0) << d.err;
  EXPECT_NE(d.out.find("case"), std::string::npos) << d.out;
}

TEST(UnsteadyCase, ResumeGivesTheUninterruptedHistory) {
  TempDir full("unsteady_full"), parts("unsteady_parts");
  ASSERT_EQ(solve(full, rolling_channel(6)).code, 0);
  ASSERT_EQ(solve(parts, rolling_channel(3)).code, 0);
  const RunResult r = solve(parts, rolling_channel(6), {"--resume"});
  ASSERT_EQ(r.code, 0) << r.err;
  const auto a = csv_rows(full / "out/history.csv"), b = csv_rows(parts / "out/history.csv");
  ASSERT_EQ(a.size(), 6u);
  ASSERT_EQ(b.size(), 6u);
  for (std::size_t k = 0; k < a.size(); ++k)
    for (std::size_t col : {0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12})  // everything but the wall times
      EXPECT_EQ(a[k][col], b[k][col]) << "step " << k + 1 << " column " << col;
  // another case is refused
  std::string other = rolling_channel(6);
  other.replace(other.find("mach = 0.4"), 10, "mach = 0.45");
  const RunResult refused = solve(parts, other, {"--resume"});
  EXPECT_EQ(refused.code, 2);
  EXPECT_NE(refused.err.find("was written for another case (key 'flow.mach'"), std::string::npos) << refused.err;
}

TEST(UnsteadyCase, OversetBoxesKeepAUniformStreamAndWriteTheRoles) {
  TempDir dir("unsteady_overset");
  const RunResult r = solve(dir, overset_boxes(), {"--json", dir / "summary.json"});
  ASSERT_EQ(r.code, 0) << r.err;
  const auto summary = read_json(dir / "summary.json");
  EXPECT_EQ(summary["time_steps"], 3);
  EXPECT_EQ(summary["overset"]["orphans"], 0);
  EXPECT_GT(summary["overset"]["receptor_cells"].get<int>(), 0);
  const double fraction = summary["overset"]["assembly_fraction_of_step"];
  EXPECT_GT(fraction, 0.0);
  EXPECT_LT(fraction, 1.0);
  for (const auto& row : csv_rows(dir / "out/history.csv")) EXPECT_LE(std::abs(std::stod(row[21])), 1e-11);  // conservation
  const auto contents = wingrock::fullorder::read_cgns_solution(dir / "out/snapshots/step_000002.cgns");
  bool roles = false;
  for (const auto& f : contents.cell_fields) roles = roles || f.name == "OversetRole";
  EXPECT_TRUE(roles);
}

// A delta65 flap component (generator delta_flap) inside a box: built in the wing's frame (its wall spans
// the flap's place on the wing exactly: x in [hinge, c], y in [-outer s, -inner s] for port), its patches
// "flap" (a wall by default) and "overset" (the outer boundary by default); a missing side and a wing
// preset without flaps are refused naming the key.
TEST(UnsteadyCase, FlapComponentIsBuiltInTheWingFrame) {
  const std::string text = R"([component.background]
generator = "box"
cells = [6, 4, 4]
lower_m = [0.3, -0.3, -0.1]
upper_m = [0.6, 0.0, 0.1]

[component.flap]
generator = "delta_flap"
side = "port"
motion = "flap"

[motion.flap]
law = "fixed"
axis = [0.0, 1.0, 0.0]
origin_m = [0.42416, 0.0, 0.0]
theta0_deg = 5.0

[flow]
mach = 0.5

[time]
steps = 1
time_step_s = 0.001
)";
  TempDir dir("unsteady_flap");
  SolveCase c = load_solve_case(dir.write("case.toml", text));
  const auto components = build_unsteady_components(c);
  ASSERT_EQ(components.size(), 2u);
  const auto& mesh = components[1].mesh;
  const auto& wall = mesh.patches()[mesh.patch_index("flap")];
  double xmin = 1e9, xmax = -1e9, ymin = 1e9, ymax = -1e9;
  for (wingrock::fullorder::Index f = wall.first_face; f < wall.first_face + wall.num_faces; ++f)
    for (auto n : mesh.face_nodes(f)) {
      const auto& x = mesh.nodes()[static_cast<std::size_t>(n)];
      xmin = std::min(xmin, x[0]), xmax = std::max(xmax, x[0]), ymin = std::min(ymin, x[1]), ymax = std::max(ymax, x[1]);
    }
  // delta65: c = 0.482 m, chord fraction 0.12, flap from 0.35 to 0.95 of the semi-span 0.191 m (exact).
  EXPECT_NEAR(xmin, 0.88 * 0.482, 1e-12);
  EXPECT_NEAR(xmax, 0.482, 1e-12);
  EXPECT_NEAR(ymin, -0.95 * 0.191, 1e-12);
  EXPECT_NEAR(ymax, -0.35 * 0.191, 1e-12);
  EXPECT_EQ(default_component_kind(c, "flap:flap"), "slip_wall");
  EXPECT_EQ(default_component_kind(c, "flap:overset"), "overset");

  TempDir bad("unsteady_flap_bad");
  expect_error(solve(bad, replaced(text, "side = \"port\"\n", "")),
               "case.toml:8: key 'component.flap.generator': generator 'delta_flap' needs component.flap.side");
  expect_error(solve(bad, replaced(text, "side = \"port\"", "side = \"port\"\nwing = \"delta80_sharp\"")),
               "key 'component.flap.wing': the wing preset 'delta80_sharp' has no flaps");
}

TEST(UnsteadyCase, ShippedUnsteadyExamplesLoad) {
  int count = 0;
  for (const auto& entry : fs::directory_iterator(fs::path(WINGROCK_SOURCE_DIR) / "examples" / "fullorder")) {
    const fs::path file = entry.path() / "case.toml";
    if (!fs::exists(file)) continue;
    SolveCase c;
    ASSERT_NO_THROW(c = load_solve_case(file)) << file;
    if (!c.unsteady.enabled) continue;
    ++count;
    EXPECT_NO_THROW(build_motion_tree(c)) << file;
    EXPECT_GT(c.unsteady.options.dual_time.time_step, 0.0) << file;
  }
  EXPECT_EQ(count, 10);
}

TEST(UnsteadyCase, DISABLED_ShippedUnsteadyExamplesRunTwoSteps) {
  // Minutes per example (~1.6e5 cells): run with --gtest_also_run_disabled_tests.
  for (const auto& entry : fs::directory_iterator(fs::path(WINGROCK_SOURCE_DIR) / "examples" / "fullorder")) {
    const fs::path file = entry.path() / "case.toml";
    if (!fs::exists(file) || !load_solve_case(file).unsteady.enabled) continue;
    TempDir dir("unsteady_example");
    std::ifstream in(file);
    std::stringstream text;
    text << in.rdbuf();
    std::string t = text.str();
    const auto at = t.find("\nsteps = ");
    t.replace(at, t.find('\n', at + 1) - at, "\nsteps = 2");
    const RunResult r = solve(dir, t);
    EXPECT_EQ(r.code, 0) << file << "\n" << r.err;
    EXPECT_EQ(csv_rows(dir / "out/history.csv").size(), 2u) << file;
  }
}

// time.initial_state: a run started from another run's checkpoint continues that flow. Reference: on a
// fixed mesh with BDF1 a step depends only on U^n (no earlier level, no time), so one step from the
// checkpoint of a 2-step run must give exactly (bit for bit) the third step of a 3-step run.
TEST(UnsteadyCase, InitialStateContinuesTheOtherRunsFlow) {
  auto held_channel = [](int steps, const std::string& extra = "") {
    return R"([mesh]
generator = "channel"
cells = [12, 1, 4]
[flow]
mach = 0.4
alpha_deg = 5.0
[time]
steps = )" + std::to_string(steps) + R"(
time_step_s = 0.002
scheme = "bdf1"
inner_iterations = 6
)" + extra;
  };
  TempDir full("initial_full"), first("initial_first"), second("initial_second");
  ASSERT_EQ(solve(full, held_channel(3)).code, 0);
  ASSERT_EQ(solve(first, held_channel(2)).code, 0);
  const std::string from = first / "out/checkpoint.h5";
  const RunResult r = solve(second, held_channel(1, "initial_state = \"" + from + "\"\n"));
  ASSERT_EQ(r.code, 0) << r.err;
  const auto a = csv_rows(full / "out/history.csv"), b = csv_rows(second / "out/history.csv");
  ASSERT_EQ(a.size(), 3u);
  ASSERT_EQ(b.size(), 1u);
  for (std::size_t col = 4; col <= 12; ++col)  // Cl ... inner drop: everything but step, time, angle, rate
    EXPECT_EQ(a[2][col], b[0][col]) << "column " << col;
  // a checkpoint of another mesh is refused, naming the key
  std::string other = held_channel(1, "initial_state = \"" + from + "\"\n");
  other.replace(other.find("cells = [12, 1, 4]"), 18, "cells = [10, 1, 4]");
  expect_error(solve(second, other), "time.initial_state");
  expect_error(solve(second, held_channel(1, "initial_state = \"missing.h5\"\n")), "time.initial_state");
}
