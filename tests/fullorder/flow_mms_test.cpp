// Order of accuracy of the second-order Euler and laminar Navier-Stokes discretisations by the method of
// manufactured solutions:
// the discrete steady state with the exact source is compared with the manufactured solution on three
// nested meshes (smoothly distorted, non-orthogonal hexahedra, and the same split into tetrahedra),
// Newton-Krylov to 10 orders on each.
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <numbers>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "manufactured_solution.hpp"
#include "wingrock/fullorder/block_mesh.hpp"
#include "wingrock/fullorder/pseudo_time_solver.hpp"

namespace wingrock::fullorder {
namespace {

constexpr double kLength = 1.0;

// Study switch (environment): MMS_THICKNESS=fixed keeps the layer 0.05 thick on every level for every shape.
bool fixed_thickness() {
  const char* t = std::getenv("MMS_THICKNESS");
  return t != nullptr && std::string(t) == "fixed";
}

BlockMeshSpec spec_for(int n, BlockCellShape shape) {
  BlockMeshSpec spec;
  spec.ni = n;
  spec.nj = n;
  spec.nk = 1;
  spec.shape = shape;
  // Smooth distortion of the unit square (Jacobian > 0), one cell thick in z. Split cells (tetrahedra,
  // prisms, pyramids) take a layer one in-plane spacing thick, so that every level is the same mesh scaled
  // (a systematic refinement: the cell shapes, hence the constant of the truncation error, do not change
  // with n; with a fixed 0.05 the tetrahedra went from flat to needle-like across the levels). The
  // hexahedra are extruded, and for this z-independent solution their thickness does not enter the discrete
  // solution (errors identical to 4 digits with 0.05 and 1/n); they keep 0.05, where the Navier-Stokes
  // levels converge in fewer iterations.
  const double thickness = shape == BlockCellShape::hexa || fixed_thickness() ? 0.05 : kLength / n;
  spec.map = [thickness](double x, double y, double z) {
    return Vec3{x + 0.05 * std::sin(2.0 * std::numbers::pi * y), y + 0.05 * std::sin(2.0 * std::numbers::pi * x),
                thickness * z};
  };
  return spec;
}

// L2 (volume-weighted) error of the density and the pressure, relative to their reference magnitudes.
std::pair<double, double> solve_and_measure(int n, BlockCellShape shape, const std::string& flux, double mu) {
  const Mesh mesh = block_mesh(spec_for(n, shape));
  Gas gas;
  gas.constant_viscosity = mu;
  const FlowVector reference = test::manufactured_primitive(0.5, 0.5, kLength);
  const BoundaryKind outer = mu > 0.0 ? BoundaryKind::prescribed : BoundaryKind::farfield;
  std::vector<PatchBoundary> b = {{"imin", outer}, {"imax", outer}, {"jmin", outer}, {"jmax", outer},
                                  {"kmin", BoundaryKind::symmetry}, {"kmax", BoundaryKind::symmetry}};
  SpatialOptions options;
  options.flux = flux;
  options.model = mu > 0.0 ? FlowModel::navier_stokes : FlowModel::euler;
  options.limiter = false;  // smooth solution: the limiter would only clip extrema
  if (const char* lm = std::getenv("MMS_LOW_MACH")) options.flux_options.low_mach = std::string(lm) != "0";
  if (shape == BlockCellShape::tetra) options.gradient_stencil = GradientStencil::vertex;
  if (const char* st = std::getenv("MMS_STENCIL"))
    options.gradient_stencil = std::string(st) == "face" ? GradientStencil::face : GradientStencil::vertex;
  FlowResidual residual(mesh, gas, reference, b, options);
  std::vector<FlowVector> outside;
  for (Index f = mesh.num_interior_faces(); f < mesh.num_faces(); ++f) {
    const Vec3& x = mesh.face_centroids()[static_cast<std::size_t>(f)];
    outside.push_back(test::manufactured_primitive(x[0], x[1], kLength));
  }
  residual.set_farfield_states(outside);
  std::vector<FlowVector> source, u;
  for (Index c = 0; c < mesh.num_cells(); ++c) {
    const Vec3& x = mesh.cell_centroids()[static_cast<std::size_t>(c)];
    FlowVector s = test::manufactured_source(x[0], x[1], kLength, gas, mu);
    for (double& v : s) v *= mesh.cell_volumes()[static_cast<std::size_t>(c)];
    source.push_back(s);
    u.push_back(conservative_from_primitive(test::manufactured_primitive(x[0], x[1], kLength), gas.gamma));
  }
  PseudoTimeOptions pto;
  pto.cfl_start = 10.0;
  pto.cfl_max = 1e5;
  pto.cfl_growth = 2.0;
  pto.residual_drop_orders = 10.0;
  pto.max_iterations = 200;
  pto.gmres_restart = 60;  // the viscous operator at Re ~ 10 needs longer Krylov spaces than the Euler one
  pto.gmres_max_iterations = 60;
  PseudoTimeSolver solver(residual, pto);
  solver.set_source(source);
  const bool verbose = std::getenv("MMS_VERBOSE") != nullptr;
  const PseudoTimeResult result = solver.solve(u, [&](const IterationReport& r) {
    if (verbose && r.iteration % 10 == 0)
      std::printf("    it %4d  res %.3e  drop %.2f  cfl %.3g  lin %d%s\n", r.iteration, r.residual, r.drop_orders, r.cfl,
                  r.linear_iterations, r.rejected ? " rejected" : "");
    return true;
  });
  EXPECT_TRUE(result.converged) << result.stop_reason << " after " << result.iterations << " iterations, "
                                << result.drop_orders << " orders";
  double e_rho = 0.0, e_p = 0.0, volume = 0.0, e_in = 0.0, v_in = 0.0;
  // MMS_DUMP=PREFIX writes PREFIX<n>.csv: per cell x, y, z, density and pressure errors (for looking).
  std::FILE* dump = nullptr;
  if (const char* prefix = std::getenv("MMS_DUMP")) {
    dump = std::fopen((std::string(prefix) + std::to_string(n) + ".csv").c_str(), "w");
    if (dump) std::fprintf(dump, "x,y,z,e_rho,e_p\n");
  }
  for (Index c = 0; c < mesh.num_cells(); ++c) {
    const Vec3& x = mesh.cell_centroids()[static_cast<std::size_t>(c)];
    const FlowVector exact = test::manufactured_primitive(x[0], x[1], kLength);
    const FlowVector w = primitive_from_conservative(u[static_cast<std::size_t>(c)], gas.gamma);
    const double v = mesh.cell_volumes()[static_cast<std::size_t>(c)];
    if (dump)
      std::fprintf(dump, "%.9g,%.9g,%.9g,%.6e,%.6e\n", x[0], x[1], x[2], (w[0] - exact[0]) / reference[0],
                   (w[4] - exact[4]) / reference[4]);
    e_rho += v * std::pow((w[0] - exact[0]) / reference[0], 2);
    e_p += v * std::pow((w[4] - exact[4]) / reference[4], 2);
    volume += v;
    if (x[0] > 0.25 && x[0] < 0.75 && x[1] > 0.25 && x[1] < 0.75) {
      e_in += v * std::pow((w[0] - exact[0]) / reference[0], 2);
      v_in += v;
    }
  }
  if (dump) std::fclose(dump);
  if (std::getenv("MMS_VERBOSE")) std::printf("  interior L2(rho) %.3e\n", std::sqrt(e_in / v_in));
  std::printf("  %-8s n = %3d  cells %6d  iterations %3d  L2(rho) %.3e  L2(p) %.3e\n", flux.c_str(), n,
              mesh.num_cells(), result.iterations, std::sqrt(e_rho / volume), std::sqrt(e_p / volume));
  return {std::sqrt(e_rho / volume), std::sqrt(e_p / volume)};
}

struct Case {
  BlockCellShape shape;
  const char* flux;
  double mu;  // Pa s; 0 = Euler. Roy et al.'s Navier-Stokes case uses mu = 10 (Re ~ 10 on the unit square)
  int coarsest = 12;  // levels coarsest, 2x, 4x cells per direction
};

class FlowMms : public ::testing::TestWithParam<Case> {};

// Observed order p = log2(e_h / e_{h/2}) on the two finest levels; the issue requires >= 1.9.
TEST_P(FlowMms, ObservedOrderIsSecond) {
  const int levels[3] = {GetParam().coarsest, 2 * GetParam().coarsest, 4 * GetParam().coarsest};
  std::pair<double, double> e[3];
  for (int i = 0; i < 3; ++i) e[i] = solve_and_measure(levels[i], GetParam().shape, GetParam().flux, GetParam().mu);
  const double p_rho = std::log2(e[1].first / e[2].first), p_p = std::log2(e[1].second / e[2].second);
  std::printf("  observed order: rho %.3f  p %.3f (coarser pair: %.3f, %.3f)\n", p_rho, p_p,
              std::log2(e[0].first / e[1].first), std::log2(e[0].second / e[1].second));
  EXPECT_GE(p_rho, 1.9);
  EXPECT_GE(p_p, 1.9);
}

INSTANTIATE_TEST_SUITE_P(DistortedHexahedra, FlowMms,
                         ::testing::Values(Case{BlockCellShape::hexa, "roe", 0.0}, Case{BlockCellShape::hexa, "roe", 10.0}),
                         [](const auto& info) { return std::string(info.param.mu > 0.0 ? "navier_stokes" : "euler"); });

// Tetrahedra (Kuhn split of the same hexahedra, vertex stencil), levels 8, 16, 32 (6144 cells) to stay
// inside the ctest budget; measured 1.944 / 1.925 on the coarser pair, 1.903 / 1.902 on the finer
// (docs/verification/steady.md). The Navier-Stokes case on tetrahedra is open (same file).
INSTANTIATE_TEST_SUITE_P(DistortedTetrahedra, FlowMms, ::testing::Values(Case{BlockCellShape::tetra, "roe", 0.0, 8}),
                         [](const auto& info) { return std::string(info.param.mu > 0.0 ? "navier_stokes" : "euler"); });

// Study driver: MMS_SHAPE = hexa | tetra | prism | pyramid, MMS_MU (Pa s), MMS_LEVELS = "12,24,48,96",
// plus the switches above; prints the errors and the order of every pair.
TEST(FlowMmsStudy, DISABLED_Levels) {
  const std::string shape_name = std::getenv("MMS_SHAPE") ? std::getenv("MMS_SHAPE") : "tetra";
  const BlockCellShape shape = shape_name == "hexa"    ? BlockCellShape::hexa
                               : shape_name == "prism" ? BlockCellShape::prism
                               : shape_name == "pyramid" ? BlockCellShape::pyramid
                                                         : BlockCellShape::tetra;
  const double mu = std::getenv("MMS_MU") ? std::atof(std::getenv("MMS_MU")) : 0.0;
  std::vector<int> levels;
  for (std::string l = std::getenv("MMS_LEVELS") ? std::getenv("MMS_LEVELS") : "12,24,48"; !l.empty();) {
    const auto comma = l.find(',');
    levels.push_back(std::atoi(l.substr(0, comma).c_str()));
    l = comma == std::string::npos ? "" : l.substr(comma + 1);
  }
  std::vector<std::pair<double, double>> e;
  for (int n : levels) {
    e.push_back(solve_and_measure(n, shape, "roe", mu));
    if (e.size() > 1)
      std::printf("  order %d -> %d: rho %.3f  p %.3f\n", levels[e.size() - 2], n,
                  std::log2(e[e.size() - 2].first / e.back().first), std::log2(e[e.size() - 2].second / e.back().second));
  }
}

}  // namespace
}  // namespace wingrock::fullorder
