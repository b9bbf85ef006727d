// Spalart-Allmaras RANS on the NASA TMR zero-pressure-gradient flat plate (M = 0.2, Re = 5e6 per metre,
// T = 300 K; https://turbmodels.larc.nasa.gov/flatplate.html) against TMR's finest-grid SA skin friction
// Cf(x = 0.97) = 0.002706 (CFL3D / FUN3D on 545x385). Mesh: tmr_flat_plate_mesh (nested family).
// Far field (characteristic) on inflow, outflow and top, symmetry ahead of the plate, the z sides empty (2-D),
// adiabatic no-slip plate; Roe (LM-Roe), second order without limiter; SA loosely coupled.
//
// ctest: 35x25 converges 8 orders (both residuals) with Cf(0.97) within the tolerance that grid deserves;
// sa and sa_neg agree on the attached flow. Disabled (over the ctest time budget under load): 69x49
// closer than 35x25.
// Study (DISABLED_, scripts/tmr-flatplate-study.sh): the levels in WINGROCK_SA_LEVELS (default
// 35x25,69x49,137x97), table of Cf(0.97), CD, iterations and wall time; WINGROCK_SA_CF_CSV writes Cf(x).
// Debug switches (environment): WINGROCK_VERBOSE (progress every 10 iterations), WINGROCK_SA_CFL_MAX,
// WINGROCK_SA_GMRES (vectors), WINGROCK_SA_GMRES_TOL, WINGROCK_SA_KRYLOV, WINGROCK_SA_CFL_GROWTH,
// WINGROCK_SA_TCFL (turbulence CFL factor), WINGROCK_SA_LAMINAR (no eddy viscosity), WINGROCK_SA_CF_HISTORY
// (Cf(0.97) after every iteration, appended to that file), WINGROCK_SA_SEQUENCE=N (grid sequencing: every
// level but the last of WINGROCK_SA_LEVELS runs at most N iterations and starts the next one through
// locate_donor_cells; the CPU time in the history counts from the first level), WINGROCK_SA_LAST_ITERATIONS=N
// (at most N iterations on the last level), WINGROCK_SA_SIDES=symmetry (the z planes as symmetry planes
// instead of empty).
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <fstream>
#include <memory>
#include <sstream>
#include <string>

#include <gtest/gtest.h>

#include "wingrock/fullorder/pseudo_time_solver.hpp"
#include "wingrock/fullorder/solution_transfer.hpp"
#include "wingrock/fullorder/tmr_flat_plate_mesh.hpp"
#include "wingrock/fullorder/turbulence_model.hpp"
#include "wingrock/fullorder/viscous_flux.hpp"

namespace wingrock::fullorder {
namespace {

constexpr double kTmrCf097 = 0.002706;  // TMR SA, 545x385, CFL3D/FUN3D

struct FlatPlateRun {
  bool converged = false;
  std::string stop_reason;
  int iterations = 0;
  double drop = 0.0, turbulence_drop = 0.0;
  double seconds = 0.0;
  double cf097 = 0.0;  // Cf at x = 0.97, linear between the wall faces around it
  double cd = 0.0;     // friction drag of the plate (one side) / (q_inf * 2 m * span)
  double min_nu_tilde = 0.0;
  std::vector<std::pair<double, double>> cf;  // (x, Cf) per plate face
  // The final state, for grid sequencing (the next level starts from it).
  std::shared_ptr<const Mesh> mesh;
  std::vector<FlowVector> u;
  std::vector<double> nu_tilde;
  double cpu_seconds = 0.0;  // process CPU time, this level and the levels before it
};

FlatPlateRun run_flat_plate(const std::string& level, const std::string& model_name, int max_iterations = 2000,
                            const FlatPlateRun* start = nullptr, BoundaryKind sides = BoundaryKind::empty) {
  std::setvbuf(stdout, nullptr, _IOLBF, 0);  // progress lines appear while the study runs
  TmrFlatPlateSpec spec;
  spec.level = level;
  const auto mesh_ptr = std::make_shared<const Mesh>(tmr_flat_plate_mesh(spec));
  const Mesh& mesh = *mesh_ptr;
  Gas gas;  // Sutherland
  const double temperature = 300.0, mach = 0.2, reynolds = 5.0e6;  // per metre
  const double speed = mach * std::sqrt(gas.gamma * gas.gas_constant * temperature);
  const double mu = laminar_viscosity(gas, temperature);
  const double rho = reynolds * mu / speed;
  const FlowVector w_inf{rho, speed, 0.0, 0.0, rho * gas.gas_constant * temperature};
  const std::vector<PatchBoundary> b = {{"inflow", BoundaryKind::farfield},         {"outflow", BoundaryKind::farfield},
                                        {"top", BoundaryKind::farfield},            {"symmetry_ahead", BoundaryKind::symmetry},
                                        {"plate", BoundaryKind::no_slip_wall},      {"side_minus", sides},
                                        {"side_plus", sides}};
  SpatialOptions options;
  options.model = FlowModel::navier_stokes;
  options.limiter = false;
  FlowResidual residual(mesh, gas, w_inf, b, options);
  TurbulenceOptions turbulence_options;
  if (const char* k = std::getenv("WINGROCK_SA_TCFL")) turbulence_options.cfl_factor = std::atof(k);
  std::unique_ptr<TurbulenceModel> model = make_turbulence_model(model_name, residual, turbulence_options);
  std::vector<FlowVector> u(static_cast<std::size_t>(mesh.num_cells()), conservative_from_primitive(w_inf, gas.gamma));
  const std::clock_t cpu0 = std::clock();  // process CPU time, all threads
  const double cpu_before = start ? start->cpu_seconds : 0.0;
  if (start) {
    const CellTransfer transfer = locate_donor_cells(*start->mesh, mesh);
    EXPECT_EQ(transfer.outside, 0) << level << ": the levels nest";
    u = transfer_cells<FlowVector>(transfer, start->u);
    const std::vector<double> nu = transfer_cells<double>(transfer, start->nu_tilde);
    std::copy(nu.begin(), nu.end(), model->state().begin());
  }
  PseudoTimeOptions pto;
  pto.cfl_start = 10.0;
  if (const char* k = std::getenv("WINGROCK_SA_CFL_START")) pto.cfl_start = std::atof(k);
  // Measured on 35x25: cfl_max 1e3 converges in 254 iterations, 3e3 in 109; 6e3 and 1e4 stall at ~2 orders
  // (the mean-flow step; also with the SA step at a tenth of the CFL).
  pto.cfl_max = 3e3;
  // Inexact Newton: 1e-2 and 0.1 take as many iterations (252 vs 254 at cfl_max 1e3 on 35x25); 0.3 takes a
  // few more (188 vs 175 on 69x49) but reaches Cf(0.97) within 0.1 % in 36 % less CPU time (2.16 vs 3.37 s).
  pto.gmres_tolerance = 0.3;
  pto.residual_drop_orders = 8.0;
  pto.max_iterations = max_iterations;
  pto.gmres_restart = 40;
  pto.gmres_max_iterations = 40;
  if (const char* k = std::getenv("WINGROCK_SA_KRYLOV")) pto.krylov_operator = k;
  if (const char* k = std::getenv("WINGROCK_SA_CFL_GROWTH")) pto.cfl_growth = std::atof(k);
  if (const char* k = std::getenv("WINGROCK_SA_CFL_MAX")) pto.cfl_max = std::atof(k);
  if (const char* k = std::getenv("WINGROCK_SA_GMRES_TOL")) pto.gmres_tolerance = std::atof(k);
  if (const char* k = std::getenv("WINGROCK_SA_GMRES")) pto.gmres_restart = pto.gmres_max_iterations = std::atoi(k);
  PseudoTimeSolver solver(residual, pto);
  if (!std::getenv("WINGROCK_SA_LAMINAR")) solver.set_turbulence(model.get());
  else residual.set_eddy_viscosity({});
  const bool verbose = std::getenv("WINGROCK_VERBOSE") != nullptr;
  // WINGROCK_SA_CF_HISTORY=FILE appends (level, iteration, wall s, CPU s, Cf(0.97), drops) after every
  // iteration, from the state and the face states of the iteration's last evaluation (for the time-to-Cf
  // comparison of scripts/tmr-flatplate-study.sh --compare).
  std::ofstream cf_history;
  if (const char* path = std::getenv("WINGROCK_SA_CF_HISTORY")) cf_history.open(path, std::ios::app);
  cf_history.precision(10);
  const double q_inf = 0.5 * rho * speed * speed;
  auto current_cf097 = [&]() {
    const BoundaryPatch& plate = mesh.patches()[mesh.patch_index("plate")];
    double below = -1.0, above = 1e30, cf_below = 0.0, cf_above = 0.0;
    for (Index f = plate.first_face; f < plate.first_face + plate.num_faces; ++f) {
      const Vec3& xf = mesh.face_centroids()[static_cast<std::size_t>(f)];
      const Index c = mesh.face_owner(f);
      const FlowVector w = primitive_from_conservative(u[static_cast<std::size_t>(c)], gas.gamma);
      const FlowVector& wf = residual.boundary_face_states()[static_cast<std::size_t>(f - mesh.num_interior_faces())];
      const double d = mesh.cell_centroids()[static_cast<std::size_t>(c)][1] - xf[1];
      const double cf = laminar_viscosity(gas, wf[4] / (wf[0] * gas.gas_constant)) * w[1] / d / q_inf;
      if (xf[0] <= 0.97 && xf[0] > below) below = xf[0], cf_below = cf;
      if (xf[0] > 0.97 && xf[0] < above) above = xf[0], cf_above = cf;
    }
    const double t = (0.97 - below) / (above - below);
    return (1.0 - t) * cf_below + t * cf_above;
  };
  const auto t0 = std::chrono::steady_clock::now();
  const PseudoTimeResult result = solver.solve(u, [&](const IterationReport& r) {
    if (cf_history.is_open())
      cf_history << level << ',' << r.iteration << ','
                 << std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count() << ','
                 << cpu_before + static_cast<double>(std::clock() - cpu0) / CLOCKS_PER_SEC << ',' << current_cf097() << ','
                 << r.drop_orders << ',' << r.turbulence_drop_orders << std::endl;
    if (verbose && (r.iteration % 10 == 0 || r.rejected))
      std::printf("    %s it %4d  res %.3e  drop %.2f  turb %.2f  cfl %.3g  lin %d/%d %s\n", level.c_str(), r.iteration,
                  r.residual, r.drop_orders, r.turbulence_drop_orders, r.cfl, r.linear_iterations,
                  r.turbulence_linear_iterations, r.reason.c_str());
    return true;
  });
  FlatPlateRun run;
  run.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  run.converged = result.converged;
  run.stop_reason = result.stop_reason;
  run.iterations = result.iterations;
  run.drop = result.drop_orders;
  if (!result.history.empty()) run.turbulence_drop = result.history.back().turbulence_drop_orders;
  run.min_nu_tilde = *std::min_element(model->state().begin(), model->state().end());
  run.cpu_seconds = cpu_before + static_cast<double>(std::clock() - cpu0) / CLOCKS_PER_SEC;
  run.mesh = mesh_ptr;
  run.u = u;
  run.nu_tilde.assign(model->state().begin(), model->state().end());

  // Wall shear from the first cell: tau_w = mu_w u_c / d_n (the discretisation's own wall gradient; the
  // first cell is in the viscous sublayer, y+ < 2 on every level).
  std::vector<FlowVector> r(u.size());
  residual.evaluate(u, r);
  const double q = 0.5 * rho * speed * speed;
  const BoundaryPatch& plate = mesh.patches()[mesh.patch_index("plate")];
  double drag = 0.0, span = 0.0;
  for (Index f = plate.first_face; f < plate.first_face + plate.num_faces; ++f) {
    const Vec3& xf = mesh.face_centroids()[static_cast<std::size_t>(f)];
    const Index c = mesh.face_owner(f);
    const FlowVector w = primitive_from_conservative(u[static_cast<std::size_t>(c)], gas.gamma);
    const FlowVector& wf = residual.boundary_face_states()[static_cast<std::size_t>(f - mesh.num_interior_faces())];
    const double d = mesh.cell_centroids()[static_cast<std::size_t>(c)][1] - xf[1];
    const double cf = laminar_viscosity(gas, wf[4] / (wf[0] * gas.gas_constant)) * w[1] / d / q;
    run.cf.emplace_back(xf[0], cf);
    const Vec3& s = mesh.face_area_vectors()[static_cast<std::size_t>(f)];
    const double area = std::abs(s[1]);
    drag += cf * q * area;
    span += area;
  }
  std::sort(run.cf.begin(), run.cf.end());
  run.cd = drag / (q * span);  // span = plate area = 2 m * span
  for (std::size_t k = 0; k + 1 < run.cf.size(); ++k)
    if (run.cf[k].first <= 0.97 && run.cf[k + 1].first > 0.97) {
      const double t = (0.97 - run.cf[k].first) / (run.cf[k + 1].first - run.cf[k].first);
      run.cf097 = (1.0 - t) * run.cf[k].second + t * run.cf[k + 1].second;
    }
  std::printf("  %-8s %-6s converged %d (%s) in %4d iterations, %7.1f s, drops %.2f / %.2f: Cf(0.97) = %.6f (%+.2f %% of %.6f), "
              "CD = %.6f, min nu_tilde %.3e\n",
              level.c_str(), model_name.c_str(), run.converged, run.stop_reason.c_str(), run.iterations, run.seconds, run.drop,
              run.turbulence_drop, run.cf097, 100.0 * (run.cf097 / kTmrCf097 - 1.0), kTmrCf097, run.cd, run.min_nu_tilde);
  return run;
}

TEST(SaFlatPlate, CoarseLevelConvergesNearTmrSkinFriction) {
  const FlatPlateRun coarse = run_flat_plate("35x25", "sa");
  ASSERT_TRUE(coarse.converged) << coarse.stop_reason;
  // Tolerance 10 %: the first cell at y+ ~ 2 and 26 cells along the plate (measured +6.4 %; the 69x49 and
  // 137x97 levels give +2.1 % and +1.1 %, see the disabled tests below and docs/verification/fullorder.md).
  EXPECT_NEAR(coarse.cf097, kTmrCf097, 0.10 * kTmrCf097);
}

// 30 s at load ~2 but 80 s at load ~5 on this machine: over the ctest budget, so disabled (run with
// --gtest_also_run_disabled_tests; the study script runs the same levels).
TEST(SaFlatPlate, DISABLED_MediumLevelIsCloserThanCoarse) {
  const FlatPlateRun coarse = run_flat_plate("35x25", "sa");
  const FlatPlateRun medium = run_flat_plate("69x49", "sa");
  ASSERT_TRUE(coarse.converged && medium.converged) << coarse.stop_reason << " / " << medium.stop_reason;
  EXPECT_NEAR(medium.cf097, kTmrCf097, 0.05 * kTmrCf097);  // y+ ~ 1, 52 cells along the plate
  EXPECT_LT(std::abs(medium.cf097 - kTmrCf097), std::abs(coarse.cf097 - kTmrCf097));
}

// The 2-D planes as `empty` (no flux through them, as OpenFOAM's empty) against symmetry planes: for a 2-D
// flow the fluxes through the two symmetry faces of a cell cancel exactly, so the converged solutions agree
// to the convergence level (8 orders): 1e-6 relative in Cf and CD.
TEST(SaFlatPlate, EmptySidesGiveTheSymmetryPlaneSolution) {
  const FlatPlateRun empty = run_flat_plate("35x25", "sa", 2000, nullptr, BoundaryKind::empty);
  const FlatPlateRun symmetry = run_flat_plate("35x25", "sa", 2000, nullptr, BoundaryKind::symmetry);
  ASSERT_TRUE(empty.converged && symmetry.converged) << empty.stop_reason << " / " << symmetry.stop_reason;
  EXPECT_NEAR(empty.cf097, symmetry.cf097, 1e-6 * symmetry.cf097);
  EXPECT_NEAR(empty.cd, symmetry.cd, 1e-6 * symmetry.cd);
}

TEST(SaFlatPlate, NegativeSaAgreesOnAttachedFlow) {
  const FlatPlateRun sa = run_flat_plate("35x25", "sa");
  const FlatPlateRun neg = run_flat_plate("35x25", "sa_neg");
  ASSERT_TRUE(sa.converged && neg.converged) << sa.stop_reason << " / " << neg.stop_reason;
  // nu_tilde stays positive in this attached flow, so both models solve the same equations: the converged
  // solutions agree to the convergence level (8 orders), 1e-6 relative in Cf.
  EXPECT_GE(neg.min_nu_tilde, 0.0);
  EXPECT_NEAR(neg.cf097, sa.cf097, 1e-6 * sa.cf097);
}

TEST(SaFlatPlate, DISABLED_Study) {
  std::string levels = "35x25,69x49,137x97";
  if (const char* l = std::getenv("WINGROCK_SA_LEVELS")) levels = l;
  std::stringstream list(levels);
  std::string level;
  std::vector<std::pair<std::string, FlatPlateRun>> runs;
  std::vector<std::string> names;
  while (std::getline(list, level, ',')) names.push_back(level);
  const char* sequence = std::getenv("WINGROCK_SA_SEQUENCE");
  // WINGROCK_SA_LAST_ITERATIONS=N: at most N iterations on the last level (experiments on the time to Cf,
  // which need not converge to 8 orders).
  const char* last = std::getenv("WINGROCK_SA_LAST_ITERATIONS");
  const char* sides = std::getenv("WINGROCK_SA_SIDES");  // the z planes: empty (default) or symmetry
  for (std::size_t i = 0; i < names.size(); ++i) {
    const bool coarser = sequence && i + 1 < names.size();
    const FlatPlateRun* start = sequence && i > 0 ? &runs.back().second : nullptr;
    runs.emplace_back(names[i], run_flat_plate(names[i], "sa", coarser ? std::atoi(sequence) : last ? std::atoi(last) : 4000, start,
                                               sides ? *parse_boundary_kind(sides) : BoundaryKind::empty));
  }
  std::printf("\n| grid | Cf(x = 0.97) | vs TMR 0.002706 | CD (plate) | iterations | wall time (s) | drops (flow / SA) |\n"
              "|---|---|---|---|---|---|---|\n");
  for (const auto& [name, r] : runs)
    std::printf("| %s | %.6f | %+.2f %% | %.6f | %d | %.1f | %.2f / %.2f |\n", name.c_str(), r.cf097,
                100.0 * (r.cf097 / kTmrCf097 - 1.0), r.cd, r.iterations, r.seconds, r.drop, r.turbulence_drop);
  if (const char* out = std::getenv("WINGROCK_SA_CF_CSV")) {
    std::ofstream csv(out);
    csv << "level,x,cf\n";
    for (const auto& [name, r] : runs)
      for (const auto& [x, cf] : r.cf) csv << name << ',' << x << ',' << cf << '\n';
  }
  for (std::size_t i = 0; i < runs.size(); ++i)
    if ((!sequence || i + 1 == runs.size()) && !last) EXPECT_TRUE(runs[i].second.converged) << runs[i].first << ": " << runs[i].second.stop_reason;
}

}  // namespace
}  // namespace wingrock::fullorder
