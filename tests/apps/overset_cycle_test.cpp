// Zero orphans on every shipped overset case over a full cycle of its motion (issue-5 acceptance):
// for every examples/fullorder/*/case.toml with two or more [component.<name>] tables, the composite
// and motion tree are built as `wingrock solve` builds them and assembled at positions over one cycle
// (overset_cycle.hpp: one period of a fourier law, one revolution of a constant rate, the whole ramp or
// flap deflection, +-45 deg for a free roll), without solving the flow. One test case per example
// (found at test-registration time, so a new overset example is checked without editing this file);
// the examples with three or more components are a disabled study (too slow for ctest, below).
// Reference: the acceptance itself: 0 orphan cells at every position; also no fringe defect (a field cell
// next to a hole). Receptors whose least-squares stencil falls below min_donor_quality (donor-cell
// fallback, 16-28 of ~25k receptors on the delta80 cases) are printed, not asserted.
// Positions: 8 per example in ctest (the mesh generation dominates); the 24-position sweep of
// docs/verification/overset-acceptance.md is
//   wingrock solve examples/fullorder/<case>/case.toml --assembly-only 24

#include "wingrock/overset_cycle.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <regex>
#include <string>
#include <vector>

#include "wingrock/command_context.hpp"
#include "wingrock/solve_case.hpp"
#include "wingrock/unsteady_case.hpp"

namespace fs = std::filesystem;

namespace {

// Examples whose case file has at least `min_components` and at most `max_components`
// [component.<name>] tables (a plain scan of the file).
std::vector<std::string> overset_examples(int min_components, int max_components) {
  std::vector<std::string> out;
  const fs::path root = fs::path(WINGROCK_SOURCE_DIR) / "examples" / "fullorder";
  if (!fs::exists(root)) return out;
  for (const auto& entry : fs::directory_iterator(root)) {
    const fs::path file = entry.path() / "case.toml";
    if (!fs::exists(file)) continue;
    std::ifstream in(file);
    std::string line;
    int components = 0;
    while (std::getline(in, line))
      if (line.rfind("[component.", 0) == 0) ++components;
    if (components >= min_components && components <= max_components) out.push_back(entry.path().filename().string());
  }
  std::sort(out.begin(), out.end());
  return out;
}

class ShippedOversetCase : public ::testing::TestWithParam<std::string> {};

TEST_P(ShippedOversetCase, NoOrphansOverACycle) {
  const fs::path file = fs::path(WINGROCK_SOURCE_DIR) / "examples" / "fullorder" / GetParam() / "case.toml";
  wingrock::cli::SolveCase c = wingrock::cli::load_solve_case(file);
  wingrock::cli::AssemblyCycleOptions options;
  options.positions = 8;
  const wingrock::cli::AssemblyCycle cycle = wingrock::cli::assembly_cycle(c, options);
  std::printf("%s\n%s", GetParam().c_str(), wingrock::cli::format_assembly_cycle(cycle).c_str());
  ASSERT_EQ(cycle.positions.size(), 8u);
  for (const auto& p : cycle.positions) {
    EXPECT_EQ(p.statistics.orphan_cells, 0) << "position " << p.index;
    EXPECT_GT(p.statistics.receptor_cells, 0) << "position " << p.index;
    EXPECT_EQ(p.statistics.fringe_defects, 0) << "position " << p.index;
  }
  // the sweep really moves the grids: some node's angle changes over the cycle
  double range = 0.0;
  for (std::size_t n = 0; n < cycle.nodes.size(); ++n) {
    double lo = 1e300, hi = -1e300;
    for (const auto& p : cycle.positions) {
      lo = std::min(lo, p.theta[n]);
      hi = std::max(hi, p.theta[n]);
    }
    range = std::max(range, hi - lo);
  }
  EXPECT_GT(range, 0.05);  // rad
}

std::string example_test_name(const ::testing::TestParamInfo<std::string>& info) {
  return std::regex_replace(info.param, std::regex("[^A-Za-z0-9]"), "_");
}

// Background + wing (~260k cells: 17 s of mesh generation and 8 x 0.4-0.8 s of assembly at load 14).
INSTANTIATE_TEST_SUITE_P(Examples, ShippedOversetCase, ::testing::ValuesIn(overset_examples(2, 2)), example_test_name);
// Three or more components (the delta65 flap case, 419k cells: 46 s of mesh generation alone at load 14,
// over the ctest budget); run:
//   build-<you>/tests/apps_overset_cycle_test --gtest_also_run_disabled_tests --gtest_filter='DISABLED_Multi*'
INSTANTIATE_TEST_SUITE_P(DISABLED_MultiComponentExamples, ShippedOversetCase, ::testing::ValuesIn(overset_examples(3, 1000)),
                         example_test_name);

// The sweep's own contract on a small case from text (a 6^3 background box, an 8^3 box attached to a
// constant-rate node, other laws on nodes without components): the angle of each law over the cycle.
// Reference: the laws evaluated by hand (header of overset_cycle.hpp), to 1e-12 deg.
TEST(AssemblyCycle, AnglesOfEachLawOverTheCycle) {
  const std::string text = R"([component.background]
generator = "box"
cells = [6, 6, 6]
lower_m = [-2.0, -2.0, -2.0]
upper_m = [2.0, 2.0, 2.0]

[component.inner]
generator = "box"
cells = [8, 8, 8]
lower_m = [-0.6, -0.6, -0.6]
upper_m = [0.6, 0.6, 0.6]
motion = "turn"

[motion.turn]
law = "constant_rate"
rate_deg_s = 200.0

[motion.osc]
law = "fourier"
frequency_Hz = 5.0
amplitude_deg = 10.0

[motion.sweep]
law = "ramp"
theta0_deg = -30.0
rate_deg_s = 10.0
theta_end_deg = 30.0

[motion.free]
law = "free_roll"
inertia_kg_m2 = 0.1
theta0_deg = 5.0

[motion.stopped]
law = "free_roll"
inertia_kg_m2 = 0.1
angle_min_deg = -10.0
angle_max_deg = 30.0

[flow]
mach = 0.3

[time]
steps = 3
time_step_s = 0.01
)";
  wingrock::cli::SolveCase c = wingrock::cli::load_solve_case_text(text, "case.toml", fs::temp_directory_path());
  wingrock::cli::AssemblyCycleOptions options;
  options.positions = 8;
  const wingrock::cli::AssemblyCycle cycle = wingrock::cli::assembly_cycle(c, options);
  ASSERT_EQ(cycle.positions.size(), 8u);
  auto node = [&](const std::string& name) {
    return static_cast<std::size_t>(std::find(cycle.nodes.begin(), cycle.nodes.end(), name) - cycle.nodes.begin());
  };
  const double deg = 3.14159265358979323846 / 180.0, two_pi = 2 * 3.14159265358979323846;
  for (const auto& p : cycle.positions) {
    const double s = p.index / 8.0, sweep = p.index / 7.0;
    EXPECT_NEAR(p.theta[node("turn")] / deg, 360.0 * s, 1e-9);                       // one revolution
    EXPECT_NEAR(p.theta[node("osc")] / deg, 10.0 * std::sin(two_pi * s), 1e-9);      // one period
    EXPECT_NEAR(p.theta[node("sweep")] / deg, -30.0 + 60.0 * sweep, 1e-9);           // start to end
    EXPECT_NEAR(p.theta[node("free")] / deg, 45.0 * std::sin(two_pi * s), 1e-9);     // +-45 deg
    EXPECT_NEAR(p.theta[node("stopped")] / deg, 10.0 + 20.0 * std::sin(two_pi * s), 1e-9);  // stop to stop
    EXPECT_EQ(p.statistics.orphan_cells, 0) << "position " << p.index;
  }
  EXPECT_EQ(cycle.cells, 6 * 6 * 6 + 8 * 8 * 8);
  // the placement follows the node: the inner box turned by 360 s deg gives the same roles at s and at
  // s + 1/2 only by symmetry of the box (90-degree symmetric): receptor counts at 0 and 90 deg agree
  EXPECT_EQ(cycle.positions[0].statistics.receptor_cells, cycle.positions[2].statistics.receptor_cells);
  const std::string table = wingrock::cli::format_assembly_cycle(cycle);
  EXPECT_NE(table.find("PASS: max orphans 0 over 8 positions"), std::string::npos) << table;
}

// A steady case is refused, naming the flag.
TEST(AssemblyCycle, NeedsAnUnsteadyOversetCase) {
  const std::string text = R"([mesh]
generator = "channel"
cells = [12, 1, 4]

[flow]
mach = 0.4
)";
  wingrock::cli::SolveCase c = wingrock::cli::load_solve_case_text(text, "case.toml", fs::temp_directory_path());
  try {
    wingrock::cli::assembly_cycle(c);
    FAIL() << "expected a UsageError";
  } catch (const wingrock::cli::UsageError& e) {
    EXPECT_NE(std::string(e.what()).find("--assembly-only needs an unsteady overset case"), std::string::npos) << e.what();
  }
}

}  // namespace
