// Temporal order of the dual-time BDF2 solver: Shu's isentropic vortex (Shu, "Essentially non-oscillatory
// and weighted essentially non-oscillatory schemes for hyperbolic conservation laws", ICASE 97-65, 1997;
// also the HiOCFD workshop case C1.4, and Wang et al. 2013), non-dimensional:
//   mean flow rho = 1, (u, v) = (1, 1), p = 1, gamma = 1.4; vortex strength epsilon = 5,
//   du = eps / (2 pi) exp((1 - r^2) / 2) (-y', x'),  dT = -(gamma - 1) eps^2 / (8 gamma pi^2) exp(1 - r^2),
//   T = 1 + dT, rho = T^(1 / (gamma - 1)), p = rho^gamma   (r, x', y' from the vortex centre x0 + t (1, 1)),
// an exact solution of the Euler equations (convected unchanged). 2-D-like mesh: one hexahedron thick,
// symmetry on both z faces; far field on the four sides with the exact outside state at t^{n+1}.
// Inner iterations: 6 orders of drop per step (8 in the fuller study).
//
// The observed order from three successive halvings of dt on one space grid,
//   p = log2(|U_dt - U_dt/2| / |U_dt/2 - U_dt/4|)   (L2 over cells of density, volume weighted),
// cancels the spatial error exactly. The ctest case (16 x 16 cells on [-5, 5]^2, t = 0.5, dt = 0.125 ...
// 0.015625) is the quick check; DISABLED_FinerStudy (40 x 40, t = 1, five step sizes) is the fuller study
// (docs/verification/unsteady.md). WINGROCK_VORTEX_CSV=<file> writes dt, the error against the exact
// solution and against the next finer dt per level.
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <numbers>

#include <gtest/gtest.h>

#include "wingrock/fullorder/block_mesh.hpp"
#include "wingrock/fullorder/composite_mesh.hpp"
#include "wingrock/fullorder/dual_time_solver.hpp"
#include "wingrock/fullorder/overset_assembly.hpp"

namespace wingrock::fullorder {
namespace {

constexpr double kGamma = 1.4, kEpsilon = 5.0;

FlowVector vortex(const Vec3& x, double t) {
  const double xr = x[0] - t, yr = x[1] - t;
  const double r2 = xr * xr + yr * yr;
  const double du = kEpsilon / (2.0 * std::numbers::pi) * std::exp(0.5 * (1.0 - r2));
  const double temperature =
      1.0 - (kGamma - 1.0) * kEpsilon * kEpsilon / (8.0 * kGamma * std::numbers::pi * std::numbers::pi) * std::exp(1.0 - r2);
  const double rho = std::pow(temperature, 1.0 / (kGamma - 1.0));
  return {rho, 1.0 - du * yr, 1.0 + du * xr, 0.0, std::pow(rho, kGamma)};
}

struct Study {
  int cells = 16;
  double half_width = 5.0;
  double end_time = 0.5;
  std::vector<double> steps{0.125, 0.0625, 0.03125, 0.015625};
  double inner_drop_orders = 6.0;  // inner convergence per step, far below the temporal differences
};

struct Level {
  double dt = 0.0;
  std::vector<FlowVector> u;
  double exact_error = 0.0;  // L2 density error against the exact solution
  int inner_iterations = 0;
  double seconds = 0.0;
};

Level run(const Study& s, double dt) {
  BlockMeshSpec spec;
  spec.ni = spec.nj = s.cells;
  spec.nk = 1;
  const double l = s.half_width, h = 2.0 * l / s.cells;
  spec.map = [l, h](double x, double y, double z) { return Vec3{-l + 2.0 * l * x, -l + 2.0 * l * y, h * z}; };
  Mesh mesh = block_mesh(spec);
  Gas gas;
  gas.gamma = kGamma;
  const FlowVector w_inf{1.0, 1.0, 1.0, 0.0, 1.0};
  std::vector<PatchBoundary> b = {{"imin", BoundaryKind::farfield}, {"imax", BoundaryKind::farfield},
                                  {"jmin", BoundaryKind::farfield}, {"jmax", BoundaryKind::farfield},
                                  {"kmin", BoundaryKind::symmetry}, {"kmax", BoundaryKind::symmetry}};
  SpatialOptions spatial;
  spatial.limiter = false;  // smooth flow
  FlowResidual residual(mesh, gas, w_inf, b, spatial);
  DualTimeOptions options;
  options.time_step = dt;
  options.inner.residual_drop_orders = s.inner_drop_orders;
  options.inner.max_iterations = 40;
  options.inner_residual_floor = 1e-13;
  const std::vector<Vec3> x0(mesh.nodes().begin(), mesh.nodes().end());
  DualTimeSolver solver(mesh, residual, [&x0](double) { return x0; }, options);
  // the exact outside state at t^{n+1} on every far-field face
  solver.set_after_motion([&](TimeLevels& levels) {
    std::vector<FlowVector> outside;
    for (Index f = mesh.num_interior_faces(); f < mesh.num_faces(); ++f)
      outside.push_back(vortex(mesh.face_centroids()[static_cast<std::size_t>(f)], levels.time));
    residual.set_farfield_states(std::move(outside));
  });
  Level level;
  level.dt = dt;
  for (const Vec3& x : mesh.cell_centroids()) level.u.push_back(conservative_from_primitive(vortex(x, 0.0), kGamma));
  const int n = static_cast<int>(std::lround(s.end_time / dt));
  for (int i = 0; i < n; ++i) {
    const DualTimeStepReport report = solver.step(level.u);
    level.inner_iterations += report.inner_iterations;
    level.seconds += report.wall_seconds;
    EXPECT_TRUE(report.inner_converged) << "dt " << dt << " step " << report.step << ": " << report.inner_stop_reason
                                        << ", drop " << report.inner_drop_orders;
  }
  EXPECT_NEAR(solver.time(), s.end_time, 1e-12);
  double sum = 0.0, volume = 0.0;
  for (Index c = 0; c < mesh.num_cells(); ++c) {
    const double v = mesh.cell_volumes()[static_cast<std::size_t>(c)];
    const double d = level.u[static_cast<std::size_t>(c)][0] - vortex(mesh.cell_centroids()[static_cast<std::size_t>(c)], s.end_time)[0];
    sum += v * d * d;
    volume += v;
  }
  level.exact_error = std::sqrt(sum / volume);
  return level;
}

// The same vortex on two overlapping grids: a background (s.cells^2 on [-5, 5]^2, far field) and a finer
// inner box (s.cells^2 on [-2.5, 0.5]^2, its sides BoundaryKind::overset), both one cell of the same
// thickness; the vortex starts at the origin, so its core straddles the inner box's fringe (x, y = 0.5) the
// whole run. Fixed grids: the overset roles are assembled once, receptors are the inner solver's constraint.
// Level::u holds the field cells only (same roles for every dt).
Level run_overset(const Study& s, double dt, bool implicit_coupling = true) {
  const double l = s.half_width, hz = 2.0 * l / s.cells;
  auto box = [&](double lo, double hi) {
    BlockMeshSpec spec;
    spec.ni = spec.nj = s.cells;
    spec.nk = 1;
    spec.map = [lo, hi, hz](double x, double y, double z) { return Vec3{lo + (hi - lo) * x, lo + (hi - lo) * y, hz * z}; };
    return block_mesh(spec);
  };
  std::vector<ComponentMesh> parts;
  parts.push_back({"background", box(-l, l)});
  parts.push_back({"inner", box(-2.5, 0.5)});
  CompositeMesh composite(std::move(parts));
  std::vector<PatchBoundary> b;
  for (const BoundaryPatch& p : composite.mesh().patches()) {
    const bool side = p.name.find("kmin") == std::string::npos && p.name.find("kmax") == std::string::npos;
    const bool inner = p.name.rfind("inner", 0) == 0;
    b.push_back({p.name, !side ? BoundaryKind::symmetry : (inner ? BoundaryKind::overset : BoundaryKind::farfield)});
  }
  Gas gas;
  gas.gamma = kGamma;
  const FlowVector w_inf{1.0, 1.0, 1.0, 0.0, 1.0};
  SpatialOptions spatial;
  spatial.limiter = false;
  Mesh& mesh = const_cast<Mesh&>(composite.mesh());  // fixed grids: the solver "moves" it to where it is
  FlowResidual residual(mesh, gas, w_inf, b, spatial);
  OversetAssembly assembly(composite, b);
  assembly.assemble();
  EXPECT_EQ(assembly.statistics().orphan_cells, 0);
  DualTimeOptions options;
  options.time_step = dt;
  options.inner.residual_drop_orders = s.inner_drop_orders;
  options.inner.max_iterations = 40;
  options.inner_residual_floor = 1e-13;
  const std::vector<Vec3> x0(mesh.nodes().begin(), mesh.nodes().end());
  DualTimeSolver solver(mesh, residual, [&x0](double) { return x0; }, options);
  CellConstraint constraint = assembly.constraint();
  if (!implicit_coupling) {  // receptor rows dU_r = 0: the interpolation lags one inner iteration
    constraint.rows.clear();
    constraint.offsets = {0};
    constraint.cells.clear();
    constraint.weights.clear();
  }
  solver.set_constraint(std::move(constraint));
  solver.set_after_motion([&](TimeLevels& levels) {
    std::vector<FlowVector> outside;
    for (Index f = mesh.num_interior_faces(); f < mesh.num_faces(); ++f)
      outside.push_back(vortex(mesh.face_centroids()[static_cast<std::size_t>(f)], levels.time));
    residual.set_farfield_states(std::move(outside));
  });
  std::vector<FlowVector> u;
  for (const Vec3& x : mesh.cell_centroids()) u.push_back(conservative_from_primitive(vortex(x, 0.0), kGamma));
  assembly.interpolate(u);
  Level level;
  level.dt = dt;
  const int n = static_cast<int>(std::lround(s.end_time / dt));
  for (int i = 0; i < n; ++i) {
    const DualTimeStepReport report = solver.step(u);
    level.inner_iterations += report.inner_iterations;
    level.seconds += report.wall_seconds;
    EXPECT_TRUE(report.inner_converged) << "dt " << dt << " step " << report.step << ": " << report.inner_stop_reason;
  }
  double sum = 0.0, volume = 0.0;
  for (Index c = 0; c < mesh.num_cells(); ++c) {
    if (assembly.roles()[static_cast<std::size_t>(c)] != CellRole::field) continue;
    const double v = mesh.cell_volumes()[static_cast<std::size_t>(c)];
    const double d = u[static_cast<std::size_t>(c)][0] - vortex(mesh.cell_centroids()[static_cast<std::size_t>(c)], s.end_time)[0];
    sum += v * d * d;
    volume += v;
    level.u.push_back(u[static_cast<std::size_t>(c)]);
  }
  level.exact_error = std::sqrt(sum / volume);
  return level;
}

double difference(const std::vector<FlowVector>& a, const std::vector<FlowVector>& b) {
  double sum = 0.0;  // unweighted over cells (the overset variant mixes two cell sizes: a plain RMS)
  for (std::size_t c = 0; c < a.size(); ++c) sum += (a[c][0] - b[c][0]) * (a[c][0] - b[c][0]);
  return std::sqrt(sum / static_cast<double>(a.size()));
}

std::vector<double> observed_orders(const Study& s, bool overset = false) {
  std::vector<Level> levels;
  for (double dt : s.steps) levels.push_back(overset ? run_overset(s, dt) : run(s, dt));
  std::vector<double> diffs, orders;
  for (std::size_t i = 0; i + 1 < levels.size(); ++i) diffs.push_back(difference(levels[i].u, levels[i + 1].u));
  for (std::size_t i = 0; i + 1 < diffs.size(); ++i) orders.push_back(std::log2(diffs[i] / diffs[i + 1]));
  std::ofstream csv;
  if (const char* path = std::getenv("WINGROCK_VORTEX_CSV")) {
    csv.open(path);
    csv << "cells,dt,exact_error_rho,difference_to_next_rho,inner_iterations,seconds\n";
  }
  for (std::size_t i = 0; i < levels.size(); ++i) {
    std::cout << "[ vortex ] " << (overset ? "overset " : "") << s.cells << "x" << s.cells << " dt " << levels[i].dt << ": |rho - exact| "
              << levels[i].exact_error << ", |U_dt - U_dt/2| " << (i < diffs.size() ? diffs[i] : 0.0) << ", order "
              << (i < orders.size() ? orders[i] : 0.0) << ", inner iterations " << levels[i].inner_iterations << ", "
              << levels[i].seconds << " s\n";
    if (csv.is_open())
      csv << (overset ? -s.cells : s.cells) << "," << levels[i].dt << "," << levels[i].exact_error << "," << (i < diffs.size() ? diffs[i] : 0.0)
          << "," << levels[i].inner_iterations << "," << levels[i].seconds << "\n";
  }
  return orders;
}

// Reference: BDF2's theoretical order 2; acceptance band [1.8, 2.2] (issue 5) for each pair of halvings.
TEST(IsentropicVortex, Bdf2IsSecondOrderInTime) {
  const std::vector<double> orders = observed_orders(Study{});
  ASSERT_EQ(orders.size(), 2u);
  for (double p : orders) {
    EXPECT_GT(p, 1.8);
    EXPECT_LT(p, 2.2);
  }
}

// Across an overset interface (issue 5): the same order with the receptors interpolated from the other
// grid every inner iteration. Reference and band as above. Disabled: twice the ctest case's cost.
TEST(IsentropicVortex, DISABLED_Bdf2IsSecondOrderAcrossAnOversetInterface) {
  const std::vector<double> orders = observed_orders(Study{}, true);
  ASSERT_EQ(orders.size(), 2u);
  for (double p : orders) {
    EXPECT_GT(p, 1.8);
    EXPECT_LT(p, 2.2);
  }
}

// Implicit overset coupling (the interpolation inside the Krylov operator) changes the linear operator
// only, not the discrete equations: reference = the explicitly coupled run (receptors lag one inner
// iteration) converged to the same 6-order inner drop; the two must agree to that tolerance (|rho|
// differences <= 1e-6 RMS, the inner drop times the O(1) vortex amplitude), and implicit coupling must not
// need more inner iterations (it needs fewer: one linear solve couples both grids).
TEST(IsentropicVortex, ImplicitOversetCouplingGivesTheSameStepsInFewerInnerIterations) {
  Study s;
  s.end_time = 0.25;
  const Level implicit = run_overset(s, 0.0625, true), explicit_ = run_overset(s, 0.0625, false);
  std::cout << "[ vortex ] overset coupling: implicit " << implicit.inner_iterations << " inner iterations ("
            << implicit.seconds << " s), explicit " << explicit_.inner_iterations << " (" << explicit_.seconds
            << " s), |rho difference| " << difference(implicit.u, explicit_.u) << "\n";
  EXPECT_LE(difference(implicit.u, explicit_.u), 1e-6);
  EXPECT_LT(implicit.inner_iterations, explicit_.inner_iterations);
}

// The fuller study (~6 minutes on a loaded machine): 40 x 40 cells, t = 1 (the vortex moves by one core
// radius in each direction), five step sizes 0.2 ... 0.0125 (CFL of the acoustic waves ~2 ... 0.1).
TEST(IsentropicVortex, DISABLED_FinerStudy) {
  Study s;
  s.cells = 40;
  s.end_time = 1.0;
  s.steps = {0.2, 0.1, 0.05, 0.025, 0.0125};
  s.inner_drop_orders = 8.0;
  const std::vector<double> orders = observed_orders(s);
  ASSERT_EQ(orders.size(), 3u);
  EXPECT_GT(orders[0], 1.5);  // dt = 0.2 (acoustic CFL ~2, the core crossed in 5 steps) is pre-asymptotic
  for (std::size_t i = 1; i < orders.size(); ++i) {
    EXPECT_GT(orders[i], 1.8);
    EXPECT_LT(orders[i], 2.2);
  }
}

}  // namespace
}  // namespace wingrock::fullorder
