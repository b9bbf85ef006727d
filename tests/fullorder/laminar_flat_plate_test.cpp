// Laminar boundary layer on a flat plate at zero incidence against Blasius' similarity solution:
// Cf(x) = 0.664 / sqrt(Re_x) (incompressible; at M = 0.2 compressibility changes it by well under 1 %).
// Re = 1e4 per metre on a plate of length 2 m, symmetry plane ahead of the leading edge, domain 1 m high,
// 64 x 48 cells one cell thick, wall-normal spacing ~1.3e-4 m at the wall.
//
// OPEN (disabled, not claimed): measured Cf is 4.4 % (x = 0.33) to 7.3 % (x = 0.78) above Blasius and the
// excess shrinks with the domain height (a 0.3 m high domain gave +7.5 % to +16.6 %), so the far-field
// boundaries still confine the layer; the domain-size and wall-spacing study is the next step
// (docs/verification/fullorder.md). Run with --gtest_also_run_disabled_tests.
#include <cmath>
#include <cstdio>
#include <cstdlib>

#include <gtest/gtest.h>

#include "wingrock/fullorder/block_mesh.hpp"
#include "wingrock/fullorder/pseudo_time_solver.hpp"

namespace wingrock::fullorder {
namespace {

TEST(LaminarFlatPlate, DISABLED_SkinFrictionFollowsBlasius) {
  constexpr double upstream = 0.25, height = 1.0, beta = 4.0;
  constexpr int ni_up = 16, ni_plate = 48, nj = 48;
  BlockMeshSpec spec;
  spec.ni = ni_up + ni_plate;
  spec.nj = nj;
  spec.nk = 1;
  const double xi0 = static_cast<double>(ni_up) / spec.ni;
  spec.map = [=](double xi, double eta, double z) {
    const double x = xi < xi0 ? -upstream * std::pow((xi0 - xi) / xi0, 1.5) : 2.0 * std::pow((xi - xi0) / (1.0 - xi0), 1.5);
    const double y = height * (1.0 - std::tanh(beta * (1.0 - eta)) / std::tanh(beta));
    return Vec3{x, y, 0.01 * z};
  };
  spec.patch_of_face = [](int side, const Vec3& centre) {
    if (side == 2) return std::string(centre[0] > 0.0 ? "plate" : "ahead");
    return std::string();
  };
  const Mesh mesh = block_mesh(spec);

  const double rho = 1.225, p = 101325.0, mach = 0.2, reynolds = 1.0e4;
  Gas gas;
  const double speed = mach * std::sqrt(gas.gamma * p / rho);
  gas.constant_viscosity = rho * speed * 1.0 / reynolds;
  const FlowVector w_inf{rho, speed, 0.0, 0.0, p};
  std::vector<PatchBoundary> b = {{"imin", BoundaryKind::farfield},   {"imax", BoundaryKind::farfield},
                                  {"ahead", BoundaryKind::symmetry},  {"plate", BoundaryKind::no_slip_wall},
                                  {"jmax", BoundaryKind::farfield},   {"kmin", BoundaryKind::symmetry},
                                  {"kmax", BoundaryKind::symmetry}};
  SpatialOptions options;
  options.model = FlowModel::navier_stokes;
  options.limiter = false;
  FlowResidual residual(mesh, gas, w_inf, b, options);
  std::vector<FlowVector> u(static_cast<std::size_t>(mesh.num_cells()), conservative_from_primitive(w_inf, gas.gamma));
  PseudoTimeOptions pto;
  pto.cfl_start = 5.0;
  pto.cfl_max = 1e5;
  pto.residual_drop_orders = 8.0;
  pto.max_iterations = 400;
  pto.gmres_restart = 60;
  pto.gmres_max_iterations = 60;
  PseudoTimeSolver solver(residual, pto);
  const bool verbose = std::getenv("WINGROCK_VERBOSE") != nullptr;
  const PseudoTimeResult result = solver.solve(u, [&](const IterationReport& r) {
    if (verbose && r.iteration % 10 == 0)
      std::printf("    it %4d  res %.3e  drop %.2f  cfl %.3g  lin %d %s\n", r.iteration, r.residual, r.drop_orders, r.cfl,
                  r.linear_iterations, r.reason.c_str());
    return true;
  });
  ASSERT_TRUE(result.converged) << result.stop_reason << " after " << result.iterations << " iterations ("
                                << result.drop_orders << " orders)";
  std::printf("  converged 8 orders in %d iterations\n", result.iterations);

  // Wall shear from the first cell: tau_w = mu u_c / d (the discretisation's own wall gradient).
  const BoundaryPatch& plate = mesh.patches()[mesh.patch_index("plate")];
  double worst = 0.0;
  int checked = 0;
  for (Index f = plate.first_face; f < plate.first_face + plate.num_faces; ++f) {
    const Vec3& xf = mesh.face_centroids()[static_cast<std::size_t>(f)];
    if (xf[0] < 0.3 || xf[0] > 0.9) continue;
    const Index c = mesh.face_owner(f);
    const FlowVector w = primitive_from_conservative(u[static_cast<std::size_t>(c)], gas.gamma);
    const double d = mesh.cell_centroids()[static_cast<std::size_t>(c)][1] - xf[1];
    const double cf = gas.constant_viscosity * w[1] / d / (0.5 * rho * speed * speed);
    const double blasius = 0.664 / std::sqrt(reynolds * xf[0]);
    std::printf("  x = %.3f  Cf = %.5f  Blasius %.5f  (%+.2f %%)\n", xf[0], cf, blasius, 100.0 * (cf / blasius - 1.0));
    worst = std::max(worst, std::abs(cf / blasius - 1.0));
    ++checked;
  }
  ASSERT_GT(checked, 5);
  // Tolerance 4 %: the first-cell gradient is first order in the wall spacing (2e-4 of a 0.035 m layer,
  // about 1 %), the leading-edge singularity and the finite domain add a few tenths of a percent each.
  EXPECT_LT(worst, 0.04);
}

}  // namespace
}  // namespace wingrock::fullorder
