// wingrock solve: the case-file reference in docs/ is the generated one; bad case files (unknown key with
// FILE:LINE, impossible flow conditions, unknown patches, keys of another generator) exit 2 with one line;
// the free stream follows from M, T, p (Euler) or Re (viscous) by the textbook formulas; a uniform stream
// along slip walls carries zero force; a run interrupted by max_iterations and resumed gives exactly the
// numbers of the uninterrupted run, and a checkpoint of another case is refused; the resolved case is in
// every output.

#include "wingrock/solve_command.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <fstream>

#include "cli_test_support.hpp"
#include "wingrock/fullorder/cgns_io.hpp"
#include "wingrock/fullorder/checkpoint.hpp"
#include "wingrock/solve_case.hpp"

using namespace wingrock::cli;
using namespace wingrock::cli::testing;
namespace fs = std::filesystem;

namespace {

std::string file_text(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream out;
  out << in.rdbuf();
  return out.str();
}

// A 3 m x 0.1 m x 1 m channel, 12 x 1 x 4 cells, with a 5 cm bump: subsonic Euler flow, a few seconds.
std::string channel_case(int max_iterations, const std::string& extra = "") {
  return R"([mesh]
generator = "channel"
cells = [12, 1, 4]

[flow]
mach = 0.5

[solver]
max_iterations = )" + std::to_string(max_iterations) +
         R"(
cfl_start = 10.0

[output]
checkpoint_interval = 5
progress_interval = 1
)" + extra;
}

// The key's last component appears as "name = " in the table of its section.
bool ja_case_has(const std::string& toml, const std::string& key) {
  const auto dot = key.rfind('.');
  const std::string table = "[" + key.substr(0, dot) + "]\n";
  const auto at = toml.find(table);
  return at != std::string::npos && toml.find("\n" + key.substr(dot + 1) + " = ", at + table.size() - 1) != std::string::npos;
}

RunResult solve(const TempDir& dir, const std::string& case_text, const std::vector<std::string>& more = {}) {
  const std::string path = dir.write("case.toml", case_text);
  std::vector<std::string> args = {"solve", path, "--out", dir / "out"};
  args.insert(args.end(), more.begin(), more.end());
  return run(args);
}

}  // namespace

TEST(Solve, CaseFileReferenceInDocsIsTheGeneratedOne) {
  const std::string committed = file_text(fs::path(WINGROCK_SOURCE_DIR) / "docs" / "case-file.md");
  EXPECT_EQ(committed, case_file_reference())
      << "docs/case-file.md is stale: regenerate it with  wingrock solve --list-options > docs/case-file.md";
  const RunResult r = run({"solve", "--list-options"});
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(r.out, case_file_reference());
}

TEST(Solve, UnknownKeyNamesFileLineAndSuggestion) {
  TempDir dir("solve_unknown");
  const RunResult r = solve(dir, "[mesh]\ngenerator = \"channel\"\n\n[flow]\nmach = 0.5\nmahc = 0.3\n");
  EXPECT_EQ(r.code, 2);
  EXPECT_EQ(r.err, "wingrock: error: " + (dir / "case.toml") + ":6: unknown key 'flow.mahc' (did you mean 'flow.mach'?)\n");
  EXPECT_FALSE(fs::exists(dir / "out"));  // nothing written
}

TEST(Solve, TypeAndConstraintErrors) {
  TempDir dir("solve_types");
  RunResult r = solve(dir, "[mesh]\ngenerator = \"channel\"\n[flow]\nmach = \"fast\"\n");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("case.toml:4: key 'flow.mach': expected a number, got a string"), std::string::npos) << r.err;
  r = solve(dir, "[mesh]\ngenerator = \"channel\"\n[flow]\nmach = 0.5\nalpha_deg = 120\n");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("case.toml:5: key 'flow.alpha_deg': expected in [-90, 90], got 120"), std::string::npos) << r.err;
  r = solve(dir, "[mesh]\ngenerator = \"lattice\"\n[flow]\nmach = 0.5\n");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("key 'mesh.generator': expected one of box, channel, tmr_flat_plate, delta_wing, background, cgns, got 'lattice'"),
            std::string::npos) << r.err;
  r = solve(dir, "[mesh]\ngenerator = \"box\"\nwing = \"delta65\"\n[flow]\nmach = 0.5\n");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("case.toml:3: key 'mesh.wing': not used by mesh.generator = \"box\" (used by delta_wing)"),
            std::string::npos) << r.err;
}

TEST(Solve, ImpossibleFlowConditions) {
  TempDir dir("solve_flow");
  struct Bad {
    std::string flow, model, message;
  };
  const std::vector<Bad> cases = {
      {"mach = 0.0", "", "key 'flow.mach': expected > 0, got 0"},
      {"mach = 0.5\ntemperature_K = -10", "", "key 'flow.temperature_K': expected > 0, got -10"},
      {"mach = 0.5\npressure_Pa = 0", "", "key 'flow.pressure_Pa': expected > 0, got 0"},
      {"mach = 0.5", "equations = \"navier_stokes\"", "key 'flow.reynolds': required by model.equations = navier_stokes"},
      {"mach = 0.5\nreynolds = -1e6", "equations = \"rans\"", "key 'flow.reynolds': expected > 0, got -1000000"},
      {"mach = 0.5\nreynolds = 1e6", "", "key 'flow.reynolds': not used by model.equations = euler"},
      {"mach = 0.5\nreynolds = 1e6\npressure_Pa = 1e5", "equations = \"rans\"", "key 'flow.pressure_Pa': not used by model.equations = rans"},
      {"mach = 0.5", "turbulence = \"sa\"", "key 'model.turbulence': used only by model.equations = \"rans\""},
  };
  for (const auto& bad : cases) {
    const RunResult r = solve(dir, "[mesh]\ngenerator = \"channel\"\n[flow]\n" + bad.flow + "\n[model]\n" + bad.model + "\n");
    EXPECT_EQ(r.code, 2) << bad.flow;
    EXPECT_NE(r.err.find(bad.message), std::string::npos) << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;  // one line
  }
}

TEST(Solve, BoundaryTableForAnUnknownPatch) {
  TempDir dir("solve_patch");
  const RunResult r = solve(dir, "[mesh]\ngenerator = \"channel\"\n[flow]\nmach = 0.5\n[boundary.lowr]\nkind = \"slip_wall\"\n");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("case.toml:6: table [boundary.lowr]: the mesh has no patch 'lowr' (did you mean 'lower'?); its patches: "
                       "inlet, outlet, side_minus, side_plus, lower, upper"),
            std::string::npos)
      << r.err;
}

TEST(Solve, FreeStreamFromMachTemperatureAndReynolds) {
  // Euler: rho = p / (R T), V = M sqrt(gamma R T).
  const SolveCase e = load_solve_case_text(
      "[mesh]\ngenerator = \"box\"\n[flow]\nmach = 0.5\ntemperature_K = 288.15\npressure_Pa = 101325\nalpha_deg = 10\n", "e.toml", ".");
  const double R = 287.058, gamma = 1.4;
  EXPECT_NEAR(e.free_stream.density, 101325.0 / (R * 288.15), 1e-12);
  const double v = 0.5 * std::sqrt(gamma * R * 288.15);
  EXPECT_NEAR(e.free_stream.speed, v, 1e-10);
  const double a = 10.0 * std::acos(-1.0) / 180.0;
  EXPECT_NEAR(e.free_stream.primitive[1], v * std::cos(a), 1e-10);  // (cos a cos b, -sin b, sin a cos b)
  EXPECT_NEAR(e.free_stream.primitive[2], 0.0, 1e-12);
  EXPECT_NEAR(e.free_stream.primitive[3], v * std::sin(a), 1e-10);
  // Viscous (TMR flat plate): Re = 5e6 per metre at M 0.2, T 300 K; Sutherland mu(300 K) = 1.846e-5 Pa s
  // (1.716e-5 (300/273.15)^1.5 (273.15 + 110.4) / (300 + 110.4)), rho = Re mu / (V * 1 m), p = rho R T.
  const SolveCase f = load_solve_case_text(
      "[mesh]\ngenerator = \"tmr_flat_plate\"\n[flow]\nmach = 0.2\nreynolds = 5e6\n[model]\nequations = \"rans\"\n", "f.toml", ".");
  const double mu = 1.716e-5 * std::pow(300.0 / 273.15, 1.5) * (273.15 + 110.4) / (300.0 + 110.4);
  EXPECT_NEAR(f.free_stream.viscosity, mu, 1e-15);
  const double v300 = 0.2 * std::sqrt(gamma * R * 300.0);
  EXPECT_NEAR(f.free_stream.density, 5e6 * mu / v300, 1e-12);
  EXPECT_NEAR(f.free_stream.pressure, 5e6 * mu / v300 * R * 300.0, 1e-6);
  EXPECT_EQ(f.reference.chord, 1.0);
  EXPECT_EQ(f.reference.area, 2.0 * 0.01);  // plate 2 m long, mesh.span_m wide
}

TEST(Solve, UniformStreamAlongSlipWallsCarriesNoForce) {
  // A box with slip walls at z = 0 and z = 0.5 parallel to a Mach 0.3 stream (far field elsewhere): the
  // free stream is the exact solution, so the wall pressure is p_inf and every coefficient vanishes
  // (integrate_forces sums (p - p_inf) S; measured |C| <= 7e-16; tolerance 1e-12, round-off of p ~ 1e5 Pa over q ~ 6e3 Pa).
  TempDir dir("solve_box");
  const RunResult r = solve(dir, R"([mesh]
generator = "box"
cells = [4, 2, 3]
size_m = [1.0, 0.5, 0.5]
[flow]
mach = 0.3
[solver]
max_iterations = 5
[boundary.zmin]
kind = "slip_wall"
[boundary.zmax]
kind = "slip_wall"
)",
                            {"--json", dir / "s.json", "-q"});
  ASSERT_EQ(r.code, 0) << r.err;
  const auto j = read_json(dir / "s.json");
  for (const char* key : {"cells", "iterations", "residual_drop_orders", "wall_s", "coefficients", "surface_csv", "converged",
                          "stop_reason", "outputs"})
    EXPECT_TRUE(j.contains(key)) << key;
  EXPECT_EQ(j["cells"], 24);
  for (const char* c : {"CL", "CD", "CY", "Cl", "Cm", "Cn"}) EXPECT_NEAR(j["coefficients"][c].get<double>(), 0.0, 1e-12) << c;
  EXPECT_FALSE(j.contains("turbulence_residual_drop_orders"));
}

TEST(Solve, ResumedRunEqualsUninterruptedRunAndStoresTheCase) {
  TempDir whole("solve_whole"), part("solve_part");
  // Three first-order iterations, then second order; checkpoints every 5; interrupted after 7.
  const std::string start = "[numerics]\nfirst_order_iterations = 3\n";
  const RunResult a = solve(whole, channel_case(12, start), {"--json", whole / "a.json", "-q"});
  ASSERT_EQ(a.code, 0) << a.err;
  const RunResult b1 = solve(part, channel_case(7, start), {"-q"});  // interrupted: max_iterations reached
  ASSERT_EQ(b1.code, 0) << b1.err;
  EXPECT_NE(b1.err.find("warning: not converged after 7 iterations"), std::string::npos) << b1.err;
  const RunResult b2 = solve(part, channel_case(12, start), {"--resume", "--json", part / "b.json", "-q"});
  ASSERT_EQ(b2.code, 0) << b2.err;
  const auto ja = read_json(whole / "a.json");
  const auto jb = read_json(part / "b.json");
  EXPECT_EQ(ja["iterations"], 12);
  EXPECT_EQ(jb["iterations"], 12);
  EXPECT_EQ(jb["resumed_from_iteration"], 7);
  EXPECT_EQ(ja["residual_drop_orders"].get<double>(), jb["residual_drop_orders"].get<double>());  // bit for bit
  for (const char* c : {"CL", "CD", "CY", "Cl", "Cm", "Cn"})
    EXPECT_EQ(ja["coefficients"][c].get<double>(), jb["coefficients"][c].get<double>()) << c;
  EXPECT_GT(ja["residual_drop_orders"].get<double>(), 0.5);  // the run did something
  EXPECT_NE(ja["coefficients"]["CD"].get<double>(), 0.0);
  // The histories agree row for row.
  const std::string ha = file_text(whole / "out/history.csv"), hb = file_text(part / "out/history.csv");
  ASSERT_NE(ha.find("\niteration,"), std::string::npos);
  EXPECT_EQ(ha.substr(ha.find("\niteration,")), hb.substr(hb.find("\niteration,")));

  // The resolved case is in every output: case.toml (which loads back to the same case), the checkpoint,
  // the CGNS solution, the surface CSV header and the JSON.
  const std::string resolved = file_text(whole / "out/case.toml");
  const SolveCase back = load_solve_case(whole / "out/case.toml");
  EXPECT_EQ(back.options.string("boundary.lower.kind"), "slip_wall");  // generator default, recorded
  EXPECT_EQ(back.solver.max_iterations, 12);
  const std::string toml = resolved.substr(resolved.find('\n') + 1);  // after the one-line header comment
  EXPECT_EQ(toml.rfind("[mesh]\ngenerator = \"channel\"\n", 0), 0u) << toml;
  for (const auto& [key, entry] : back.options.entries()) {  // every value loads back as the run used it
    ASSERT_TRUE(ja_case_has(toml, key)) << key;
  }
  EXPECT_EQ(wingrock::fullorder::read_checkpoint(whole / "out/checkpoint.h5").resolved_case, toml);
  EXPECT_EQ(wingrock::fullorder::read_cgns_solution(whole / "out/solution.cgns").resolved_case, toml);
  EXPECT_EQ(ja["case"].get<std::string>(), toml);
  const std::string surface = file_text(whole / "out/surface.csv");
  EXPECT_EQ(surface.rfind("# [mesh]\n# generator = \"channel\"", 0), 0u) << surface.substr(0, 200);
}

TEST(Solve, ResumeRefusesAnotherCaseOrMesh) {
  TempDir dir("solve_refuse");
  ASSERT_EQ(solve(dir, channel_case(3), {"-q"}).code, 0);
  std::string other_flow = channel_case(6);
  other_flow.replace(other_flow.find("mach = 0.5"), 10, "mach = 0.6");
  RunResult r = solve(dir, other_flow, {"--resume", "-q"});
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("was written for another case (key 'flow.mach' is 0.5 there, 0.6 here)"), std::string::npos)
      << r.err;
  std::string other_mesh = channel_case(6);
  other_mesh.replace(other_mesh.find("[12, 1, 4]"), 10, "[12, 1, 5]");
  r = solve(dir, other_mesh, {"--resume", "-q"});
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("--resume: "), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("cells=60"), std::string::npos) << r.err;  // both fingerprints named
  TempDir empty("solve_nockpt");
  r = solve(empty, channel_case(3), {"--resume", "-q"});
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("--resume: no checkpoint"), std::string::npos) << r.err;
}

TEST(Solve, ProgressLinesAndQuiet) {
  TempDir dir("solve_progress");
  const RunResult loud = solve(dir, channel_case(3));
  ASSERT_EQ(loud.code, 0) << loud.err;
  EXPECT_NE(loud.err.find("solve: it 1/3  residual "), std::string::npos) << loud.err;
  EXPECT_NE(loud.err.find(" it/s  left ~"), std::string::npos) << loud.err;
  const RunResult quiet = solve(dir, channel_case(3), {"--quiet"});
  ASSERT_EQ(quiet.code, 0) << quiet.err;
  EXPECT_EQ(quiet.err.find("solve: it"), std::string::npos) << quiet.err;
}

TEST(Solve, RansResumeRestoresTheTurbulenceState) {
  // SA on the coarsest TMR flat plate (816 cells): interrupted after 4 iterations and resumed to 6, the
  // numbers equal the uninterrupted 6 bit for bit (nu_tilde is in the checkpoint).
  auto rans = [](int iterations) {
    return "[mesh]\ngenerator = \"tmr_flat_plate\"\nlevel = \"35x25\"\n[flow]\nmach = 0.2\nreynolds = 5e6\n"
           "[model]\nequations = \"rans\"\n[solver]\nmax_iterations = " +
           std::to_string(iterations) + "\n[output]\ncheckpoint_interval = 2\ncgns = false\n";
  };
  TempDir whole("solve_rans_whole"), part("solve_rans_part");
  const RunResult a = solve(whole, rans(6), {"--json", whole / "a.json", "-q"});
  ASSERT_EQ(a.code, 0) << a.err;
  ASSERT_EQ(solve(part, rans(4), {"-q"}).code, 0);
  const RunResult b = solve(part, rans(6), {"--resume", "--json", part / "b.json", "-q"});
  ASSERT_EQ(b.code, 0) << b.err;
  const auto ja = read_json(whole / "a.json");
  const auto jb = read_json(part / "b.json");
  ASSERT_TRUE(ja.contains("turbulence_residual_drop_orders"));
  EXPECT_EQ(ja["turbulence_residual_drop_orders"].get<double>(), jb["turbulence_residual_drop_orders"].get<double>());
  EXPECT_EQ(ja["residual_drop_orders"].get<double>(), jb["residual_drop_orders"].get<double>());
  for (const char* c : {"CL", "CD", "CY", "Cl", "Cm", "Cn"})
    EXPECT_EQ(ja["coefficients"][c].get<double>(), jb["coefficients"][c].get<double>()) << c;
  EXPECT_GT(ja["coefficients"]["CD"].get<double>(), 0.0);  // skin friction drags the plate downstream
}

// Grid sequencing (solver.sequencing_levels = 1): SA on the 69x49 TMR plate started from 40 iterations on
// 35x25 converges (8 orders) to the same discrete solution as the run from the free stream — CD within
// 1e-5 relative, the two runs' own convergence error — in fewer iterations on 69x49 (measured 134 vs 188).
TEST(Solve, GridSequencingReachesTheSameSolutionInFewerIterations) {
  auto plate = [](int levels) {
    return "[mesh]\ngenerator = \"tmr_flat_plate\"\nlevel = \"69x49\"\n[flow]\nmach = 0.2\nreynolds = 5e6\ntemperature_K = 300.0\n"
           "[model]\nequations = \"rans\"\n[numerics]\nlimiter = false\n[solver]\ncfl_start = 10.0\ncfl_max = 3000.0\n"
           "gmres_tolerance = 0.3\ngmres_restart = 40\ngmres_max_iterations = 40\nmax_iterations = 600\n"
           "sequencing_levels = " + std::to_string(levels) + "\n[output]\ncgns = false\nsurface_csv = false\n";
  };
  TempDir direct("solve_seq_direct"), sequenced("solve_seq");
  const RunResult a = solve(direct, plate(0), {"--json", direct / "a.json", "-q"});
  ASSERT_EQ(a.code, 0) << a.err;
  const RunResult b = solve(sequenced, plate(1), {"--json", sequenced / "b.json", "-q"});
  ASSERT_EQ(b.code, 0) << b.err;
  const auto ja = read_json(direct / "a.json");
  const auto jb = read_json(sequenced / "b.json");
  ASSERT_TRUE(ja["converged"].get<bool>() && jb["converged"].get<bool>());
  ASSERT_EQ(jb["sequencing"].size(), 1u);
  EXPECT_EQ(jb["sequencing"][0]["level"].get<std::string>(), "35x25");
  EXPECT_EQ(jb["sequencing"][0]["cells"].get<int>(), 816);
  EXPECT_EQ(jb["sequencing"][0]["iterations"].get<int>(), 40);
  EXPECT_EQ(jb["sequencing"][0]["cells_outside_previous"].get<int>(), 0);
  EXPECT_TRUE(ja["sequencing"].empty());
  const double cd_a = ja["coefficients"]["CD"].get<double>(), cd_b = jb["coefficients"]["CD"].get<double>();
  EXPECT_NEAR(cd_b, cd_a, 1e-5 * cd_a);
  EXPECT_LT(jb["iterations"].get<int>(), ja["iterations"].get<int>());
}

TEST(Solve, GridSequencingErrorsNameTheKey) {
  TempDir dir("solve_seq_errors");
  const RunResult coarsest = solve(dir, "[mesh]\ngenerator = \"tmr_flat_plate\"\nlevel = \"35x25\"\n[flow]\nmach = 0.2\n"
                                        "reynolds = 5e6\n[model]\nequations = \"rans\"\n[solver]\nsequencing_levels = 1\n");
  EXPECT_EQ(coarsest.code, 2);
  EXPECT_NE(coarsest.err.find("key 'solver.sequencing_levels': mesh.level '35x25' has 0 coarser level(s), asked for 1"),
            std::string::npos) << coarsest.err;
  const RunResult box = solve(dir, "[mesh]\ngenerator = \"channel\"\ncells = [12, 1, 4]\n[flow]\nmach = 0.5\n"
                                  "[solver]\nsequencing_levels = 1\n");
  EXPECT_EQ(box.code, 2);
  EXPECT_NE(box.err.find("key 'solver.sequencing_levels': grid sequencing needs a generated mesh with levels"),
            std::string::npos) << box.err;
}

TEST(Solve, DivergenceStopsCleanlyWithTheLastGoodState) {
  // Mach 2.5 over a 30 % bump at CFL 1e6, one rejection allowed: the first update is non-physical, so the
  // run stops (exit 1) and the last good state — the uniform start, rho = p / (R T) in every cell — is saved.
  TempDir dir("solve_diverge");
  const RunResult r = solve(dir, R"([mesh]
generator = "channel"
cells = [12, 1, 4]
bump_height_m = 0.3
[flow]
mach = 2.5
[numerics]
limiter = false
[solver]
cfl_start = 1e6
cfl_max = 1e6
max_backoffs = 1
max_iterations = 5
)",
                            {"-q", "--json", dir / "d.json"});
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find("wingrock: error: solve stopped at iteration 1: diverged: "), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("outputs written from it: " + (dir / "out/checkpoint.h5")), std::string::npos) << r.err;
  const auto j = read_json(dir / "d.json");
  EXPECT_FALSE(j["converged"].get<bool>());
  EXPECT_EQ(j["stop_reason"].get<std::string>().rfind("diverged", 0), 0u);
  const auto checkpoint = wingrock::fullorder::read_checkpoint(dir / "out/checkpoint.h5");
  const double rho = 101325.0 / (287.058 * 300.0);
  for (const auto& u : checkpoint.conservative) EXPECT_NEAR(u[0], rho, 1e-12);
}

TEST(Solve, ShippedExamplesLoad) {
  // Every examples/fullorder/*/*.toml passes the option checks (their meshes are built by `wingrock mesh`
  // in the docs; the delta-wing grids take too long for ctest): 15 case.toml and the three case files of
  // delta80-overset-vs-rigid.
  int count = 0;
  for (const auto& entry : fs::directory_iterator(fs::path(WINGROCK_SOURCE_DIR) / "examples" / "fullorder")) {
    if (!entry.is_directory()) continue;
    for (const auto& file : fs::directory_iterator(entry.path())) {
      if (file.path().extension() != ".toml") continue;
      ++count;
      EXPECT_NO_THROW(load_solve_case(file.path())) << file.path();
    }
  }
  EXPECT_EQ(count, 18);
}
