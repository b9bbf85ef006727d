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
#include "wingrock/fullorder/boundary_face_gradients.hpp"
#include "wingrock/fullorder/pseudo_time_solver.hpp"
#include "wingrock/fullorder/viscous_flux.hpp"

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
std::pair<double, double> solve_and_measure(int n, BlockCellShape shape, const std::string& flux, double mu,
                                            const std::string& cell_gradient = "linear") {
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
  options.cell_gradient = cell_gradient;
  if (const char* fg = std::getenv("MMS_FACE_GRADIENT")) options.viscous_face_gradient = fg;
  if (const char* cg = std::getenv("MMS_CELL_GRADIENT")) options.cell_gradient = cg;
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
  pto.max_iterations = std::getenv("MMS_MAX_ITERATIONS") ? std::atoi(std::getenv("MMS_MAX_ITERATIONS")) : 200;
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
  double e_rho = 0.0, e_p = 0.0, volume = 0.0, e_in = 0.0, v_in = 0.0, e_w = 0.0, e_u = 0.0;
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
    e_u += v * std::pow((w[1] - exact[1]) / reference[1], 2);
    e_w += v * std::pow(w[3] / reference[1], 2);  // the exact w is 0
    volume += v;
    if (x[0] > 0.25 && x[0] < 0.75 && x[1] > 0.25 && x[1] < 0.75) {
      e_in += v * std::pow((w[0] - exact[0]) / reference[0], 2);
      v_in += v;
    }
  }
  if (dump) std::fclose(dump);
  if (std::getenv("MMS_VERBOSE"))
    std::printf("  interior L2(rho) %.3e  L2(u) %.3e  L2(w) %.3e (relative to u at the centre)\n", std::sqrt(e_in / v_in),
                std::sqrt(e_u / volume), std::sqrt(e_w / volume));
  std::printf("  %-8s n = %3d  cells %6d  iterations %3d  L2(rho) %.3e  L2(p) %.3e\n", flux.c_str(), n,
              mesh.num_cells(), result.iterations, std::sqrt(e_rho / volume), std::sqrt(e_p / volume));
  return {std::sqrt(e_rho / volume), std::sqrt(e_p / volume)};
}

struct Case {
  BlockCellShape shape;
  const char* flux;
  double mu;  // Pa s; 0 = Euler. Roy et al.'s Navier-Stokes case uses mu = 10 (Re ~ 10 on the unit square)
  int coarsest = 12;  // levels coarsest, 2x, 4x cells per direction
  int levels = 3;     // 2: coarsest and 2x only
  const char* cell_gradient = "linear";  // SpatialOptions::cell_gradient
};

class FlowMms : public ::testing::TestWithParam<Case> {};

// Observed order p = log2(e_h / e_{h/2}) on the two finest levels; the issue requires >= 1.9.
TEST_P(FlowMms, ObservedOrderIsSecond) {
  const Case& c = GetParam();
  std::vector<std::pair<double, double>> e;
  for (int i = 0, n = c.coarsest; i < c.levels; ++i, n *= 2) e.push_back(solve_and_measure(n, c.shape, c.flux, c.mu, c.cell_gradient));
  const std::size_t f = e.size() - 1;
  const double p_rho = std::log2(e[f - 1].first / e[f].first), p_p = std::log2(e[f - 1].second / e[f].second);
  std::printf("  observed order: rho %.3f  p %.3f", p_rho, p_p);
  if (f >= 2)
    std::printf(" (coarser pair: %.3f, %.3f)", std::log2(e[f - 2].first / e[f - 1].first), std::log2(e[f - 2].second / e[f - 1].second));
  std::printf("\n");
  EXPECT_GE(p_rho, 1.9);
  EXPECT_GE(p_p, 1.9);
}

INSTANTIATE_TEST_SUITE_P(DistortedHexahedra, FlowMms,
                         ::testing::Values(Case{BlockCellShape::hexa, "roe", 0.0}, Case{BlockCellShape::hexa, "roe", 10.0}),
                         [](const auto& info) { return std::string(info.param.mu > 0.0 ? "navier_stokes" : "euler"); });

// Tetrahedra (Kuhn split of the same hexahedra, vertex stencil), levels 8, 16, 32 (6144 cells) to stay
// inside the ctest budget; measured 1.944 / 1.925 on the coarser pair, 1.903 / 1.902 on the finer
// (docs/verification/steady.md). Navier-Stokes on tetrahedra needs O(h^2) cell gradients
// (cell_gradient = quadratic_fit; with the linear ones 1.65 / 1.63): levels 8 and 16, the smallest pair
// that shows the order (docs/verification/tet-ns-order.md: 16 -> 32 gives 2.05 / 2.06 too).
INSTANTIATE_TEST_SUITE_P(DistortedTetrahedra, FlowMms,
                         ::testing::Values(Case{BlockCellShape::tetra, "roe", 0.0, 8},
                                           Case{BlockCellShape::tetra, "roe", 10.0, 8, 2, "quadratic_fit"}),
                         [](const auto& info) { return std::string(info.param.mu > 0.0 ? "navier_stokes" : "euler"); });

// Study driver: MMS_SHAPE = hexa | tetra | prism | pyramid, MMS_MU (Pa s), MMS_LEVELS = "12,24,48,96",
// plus the switches above (MMS_CELL_GRADIENT, MMS_FACE_GRADIENT: SpatialOptions::cell_gradient,
// viscous_face_gradient; MMS_MAX_ITERATIONS, default 200; MMS_VERBOSE also prints the interior density
// error and the u and w errors); prints the errors and the order of every pair.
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


// Diagnostic (no solve): the viscous face fluxes of the scheme evaluated on the exact solution (cell
// centroid values) against the exact viscous flux at the face centroid, by face kind, per level; and the
// same face formula fed with the exact cell gradients, to separate the gradient error from the face
// formula; the truncation error summed over fixed 8 x 8 patches (its smooth part) and over the whole
// domain (the global balance). MMS_SHAPE, MMS_LEVELS, MMS_CELL_GRADIENT, MMS_FACE_GRADIENT as in the study.
TEST(FlowMmsStudy, DISABLED_ViscousFaceFluxError) {
  const std::string shape_name = std::getenv("MMS_SHAPE") ? std::getenv("MMS_SHAPE") : "tetra";
  const BlockCellShape shape = shape_name == "hexa" ? BlockCellShape::hexa : BlockCellShape::tetra;
  const double mu = 10.0;
  std::vector<int> levels;
  for (std::string l = std::getenv("MMS_LEVELS") ? std::getenv("MMS_LEVELS") : "8,16,32"; !l.empty();) {
    const auto comma = l.find(',');
    levels.push_back(std::atoi(l.substr(0, comma).c_str()));
    l = comma == std::string::npos ? "" : l.substr(comma + 1);
  }
  for (int n : levels) {
    const Mesh mesh = block_mesh(spec_for(n, shape));
    Gas gas;
    gas.constant_viscosity = mu;
    const double kcond = gas.gamma * gas.gas_constant / (gas.gamma - 1.0) * mu / gas.prandtl;
    const FlowVector reference = test::manufactured_primitive(0.5, 0.5, kLength);
    std::vector<PatchBoundary> b = {{"imin", BoundaryKind::prescribed}, {"imax", BoundaryKind::prescribed},
                                    {"jmin", BoundaryKind::prescribed}, {"jmax", BoundaryKind::prescribed},
                                    {"kmin", BoundaryKind::symmetry},   {"kmax", BoundaryKind::symmetry}};
    SpatialOptions options;
    options.limiter = false;
    options.gradient_stencil = shape == BlockCellShape::tetra ? GradientStencil::vertex : GradientStencil::face;
    if (const char* st = std::getenv("MMS_STENCIL"))
      options.gradient_stencil = std::string(st) == "face" ? GradientStencil::face : GradientStencil::vertex;
    if (const char* cg = std::getenv("MMS_CELL_GRADIENT")) options.cell_gradient = cg;
    options.model = FlowModel::euler;
    FlowResidual euler(mesh, gas, reference, b, options);
    options.model = FlowModel::navier_stokes;
    if (const char* fg = std::getenv("MMS_FACE_GRADIENT")) options.viscous_face_gradient = fg;
    FlowResidual ns(mesh, gas, reference, b, options);
    std::vector<FlowVector> outside;
    for (Index f = mesh.num_interior_faces(); f < mesh.num_faces(); ++f) {
      const Vec3& x = mesh.face_centroids()[static_cast<std::size_t>(f)];
      outside.push_back(test::manufactured_primitive(x[0], x[1], kLength));
    }
    euler.set_farfield_states(outside);
    ns.set_farfield_states(outside);
    std::vector<FlowVector> u, r(static_cast<std::size_t>(mesh.num_cells()));
    for (Index c = 0; c < mesh.num_cells(); ++c) {
      const Vec3& x = mesh.cell_centroids()[static_cast<std::size_t>(c)];
      u.push_back(conservative_from_primitive(test::manufactured_primitive(x[0], x[1], kLength), gas.gamma));
    }
    std::printf("n = %d\n", n);
    std::vector<FlowVector> r_euler(r.size());
    euler.evaluate(u, r_euler);
    ns.evaluate(u, r);
    // Viscous truncation error averaged over groups of `group` consecutive cells (6 = the tetrahedra of
    // one hexahedron: the part that does not oscillate from cell to cell, which sets the order).
    {
      const int group = shape == BlockCellShape::tetra ? 6 : 1;
      double tv[5] = {}, tv_cell[5] = {};
      int groups = 0;
      for (Index c0 = 0; c0 + group <= mesh.num_cells(); c0 += group) {
        FlowVector sum{}, src{};
        double vol = 0.0;
        bool near_boundary = false;  // a group with a cell within 0.1 of the prescribed sides is left out
        for (Index c = c0; c < c0 + group; ++c) {
          const Vec3& x = mesh.cell_centroids()[static_cast<std::size_t>(c)];
          near_boundary = near_boundary || x[0] < 0.1 || x[0] > 0.9 || x[1] < 0.1 || x[1] > 0.9;
        }
        if (near_boundary) continue;
        for (Index c = c0; c < c0 + group; ++c) {
          const auto ci = static_cast<std::size_t>(c);
          const Vec3& x = mesh.cell_centroids()[ci];
          const FlowVector s1 = test::manufactured_source(x[0], x[1], kLength, gas, mu);
          const FlowVector s0 = test::manufactured_source(x[0], x[1], kLength, gas, 0.0);
          const double v = mesh.cell_volumes()[ci];
          for (int k = 0; k < 5; ++k) {
            sum[k] += r[ci][k] - r_euler[ci][k];
            src[k] += (s1[k] - s0[k]) * v;
            tv_cell[k] += std::pow((r[ci][k] - r_euler[ci][k]) / v - (s1[k] - s0[k]), 2);
          }
          vol += v;
        }
        ++groups;
        for (int k = 0; k < 5; ++k) tv[k] += std::pow((sum[k] - src[k]) / vol, 2);
      }
      std::printf("  away from the prescribed sides: viscous truncation rms per cell (x-mom y-mom z-mom energy): %.3e %.3e %.3e %.3e"
                  "   per group of %d: %.3e %.3e %.3e %.3e\n",
                  std::sqrt(tv_cell[1] / (groups * group)), std::sqrt(tv_cell[2] / (groups * group)),
                  std::sqrt(tv_cell[3] / (groups * group)), std::sqrt(tv_cell[4] / (groups * group)), group,
                  std::sqrt(tv[1] / groups), std::sqrt(tv[2] / groups), std::sqrt(tv[3] / groups), std::sqrt(tv[4] / groups));
    }
    // Truncation error of the NS residual per cell: (R - S V) / V, rms over cells touching a prescribed
    // face and over the others.
    double tau_b[5] = {}, tau_i[5] = {};
    int nb_cells = 0, ni_cells = 0;
    std::vector<bool> touches(static_cast<std::size_t>(mesh.num_cells()), false);
    for (Index f = mesh.num_interior_faces(); f < mesh.num_faces(); ++f)
      if (ns.boundary_of_face(f).kind == BoundaryKind::prescribed) touches[static_cast<std::size_t>(mesh.face_owner(f))] = true;
    for (Index c = 0; c < mesh.num_cells(); ++c) {
      const auto ci = static_cast<std::size_t>(c);
      const Vec3& x = mesh.cell_centroids()[ci];
      const FlowVector s = test::manufactured_source(x[0], x[1], kLength, gas, mu);
      const double v = mesh.cell_volumes()[ci];
      double* t = touches[ci] ? tau_b : tau_i;
      (touches[ci] ? nb_cells : ni_cells)++;
      for (int k = 0; k < 5; ++k) t[k] += std::pow(r[ci][k] / v - s[k], 2);
    }
    // The smooth part of the truncation error: R - S V summed over 8 x 8 fixed patches of the square (by
    // cell centroid) per unit volume, rms over the 36 patches off the sides; for the whole NS residual
    // and its viscous part (NS - Euler residual against the viscous source).
    {
      constexpr int kPatches = 8;
      std::vector<std::array<double, 11>> patch(kPatches * kPatches, std::array<double, 11>{});
      for (Index c = 0; c < mesh.num_cells(); ++c) {
        const auto ci = static_cast<std::size_t>(c);
        const Vec3& x = mesh.cell_centroids()[ci];
        const int px = std::min(kPatches - 1, std::max(0, static_cast<int>(x[0] * kPatches)));
        const int py = std::min(kPatches - 1, std::max(0, static_cast<int>(x[1] * kPatches)));
        auto& a = patch[static_cast<std::size_t>(py * kPatches + px)];
        const FlowVector s1 = test::manufactured_source(x[0], x[1], kLength, gas, mu);
        const FlowVector s0 = test::manufactured_source(x[0], x[1], kLength, gas, 0.0);
        const double v = mesh.cell_volumes()[ci];
        for (int k = 0; k < 5; ++k) {
          a[static_cast<std::size_t>(k)] += r[ci][k] - s1[k] * v;
          a[static_cast<std::size_t>(5 + k)] += (r[ci][k] - r_euler[ci][k]) - (s1[k] - s0[k]) * v;
        }
        a[10] += v;
      }
      double t[10] = {};
      int used = 0;
      for (int py = 1; py < kPatches - 1; ++py)
        for (int px = 1; px < kPatches - 1; ++px) {
          const auto& a = patch[static_cast<std::size_t>(py * kPatches + px)];
          for (int k = 0; k < 10; ++k) t[k] += std::pow(a[static_cast<std::size_t>(k)] / a[10], 2);
          ++used;
        }
      std::printf("  smooth truncation (8x8 patches, inner %d) NS mass x-mom y-mom energy: %.3e %.3e %.3e %.3e  viscous part x-mom y-mom energy: %.3e %.3e %.3e\n",
                  used, std::sqrt(t[0] / used), std::sqrt(t[1] / used), std::sqrt(t[2] / used), std::sqrt(t[4] / used),
                  std::sqrt(t[6] / used), std::sqrt(t[7] / used), std::sqrt(t[9] / used));
    }
    // Global balance on the exact solution: sum over cells of R - S V (mass, x-mom, energy), i.e. the
    // boundary flux errors plus the source quadrature error, which drive the domain's mean state; and the
    // prescribed faces' convective and viscous flux errors summed.
    {
      double total[5] = {}, conv[5] = {}, visc[5] = {};
      for (Index c = 0; c < mesh.num_cells(); ++c) {
        const auto ci = static_cast<std::size_t>(c);
        const Vec3& x = mesh.cell_centroids()[ci];
        const FlowVector s = test::manufactured_source(x[0], x[1], kLength, gas, mu);
        for (int k = 0; k < 5; ++k) total[k] += r[ci][k] - s[k] * mesh.cell_volumes()[ci];
      }
      for (Index f = mesh.num_interior_faces(); f < mesh.num_faces(); ++f) {
        if (ns.boundary_of_face(f).kind != BoundaryKind::prescribed) continue;
        const auto fi = static_cast<std::size_t>(f);
        const Vec3& xf = mesh.face_centroids()[fi];
        const Vec3& nrm = ns.unit_normals()[fi];
        const double area = ns.face_areas()[fi];
        const FlowVector wf = test::manufactured_primitive(xf[0], xf[1], kLength);
        const double qn = wf[1] * nrm[0] + wf[2] * nrm[1] + wf[3] * nrm[2];
        const double energy = wf[4] / (gas.gamma - 1.0) + 0.5 * wf[0] * (wf[1] * wf[1] + wf[2] * wf[2] + wf[3] * wf[3]);
        const FlowVector fc{wf[0] * qn, wf[0] * wf[1] * qn + wf[4] * nrm[0], wf[0] * wf[2] * qn + wf[4] * nrm[1],
                            wf[0] * wf[3] * qn + wf[4] * nrm[2], (energy + wf[4]) * qn};
        const auto ge = test::manufactured_velocity_temperature_gradient(xf[0], xf[1], kLength, gas);
        VelocityTemperatureGradient g;
        for (int i = 0; i < 4; ++i) g[static_cast<std::size_t>(i)] = {ge[i][0], ge[i][1], ge[i][2]};
        const FlowVector fv = viscous_flux({wf[1], wf[2], wf[3]}, g, nrm, mu, kcond);
        for (int k = 0; k < 5; ++k) {
          conv[k] += euler.face_fluxes()[fi][k] - fc[k] * area;
          visc[k] += (euler.face_fluxes()[fi][k] - ns.face_fluxes()[fi][k]) - fv[k] * area;
        }
      }
      std::printf("  global sum R - S V (mass x-mom energy): %.3e %.3e %.3e   prescribed faces: convective %.3e %.3e %.3e  viscous %.3e %.3e %.3e\n",
                  total[0], total[1], total[4], conv[0], conv[1], conv[4], visc[0], visc[1], visc[4]);
    }
    // Face flux errors: [kind][variant][component]; kind 0 interior, 1 prescribed, 2 symmetry; variant 0
    // the scheme, 1 the same face formula with exact cell gradients (interior faces only).
    double err[3][2][5] = {}, mag[3][5] = {};
    int count[3] = {};
    const auto centres = mesh.cell_centroids();
    std::vector<bool> data_faces;
    for (Index f = mesh.num_interior_faces(); f < mesh.num_faces(); ++f)
      data_faces.push_back(ns.boundary_of_face(f).kind == BoundaryKind::prescribed);
    const BoundaryFaceGradients fit(mesh, LeastSquaresGradients(mesh, options.gradient_stencil), data_faces);
    std::vector<FlowVector> exact_w;
    for (Index c = 0; c < mesh.num_cells(); ++c)
      exact_w.push_back(test::manufactured_primitive(centres[static_cast<std::size_t>(c)][0], centres[static_cast<std::size_t>(c)][1], kLength));
    auto exact_grad = [&](const Vec3& x) {
      const auto ge = test::manufactured_velocity_temperature_gradient(x[0], x[1], kLength, gas);
      VelocityTemperatureGradient g;
      for (int i = 0; i < 4; ++i) g[static_cast<std::size_t>(i)] = {ge[i][0], ge[i][1], ge[i][2]};
      return g;
    };
    auto temperature = [&](const FlowVector& w) { return w[4] / (w[0] * gas.gas_constant); };
    for (Index f = 0; f < mesh.num_faces(); ++f) {
      const auto fi = static_cast<std::size_t>(f);
      const int kind = f < mesh.num_interior_faces() ? 0 : ns.boundary_of_face(f).kind == BoundaryKind::prescribed ? 1 : 2;
      const Vec3& xf = mesh.face_centroids()[fi];
      const Vec3& nrm = ns.unit_normals()[fi];
      const double area = ns.face_areas()[fi];
      const FlowVector wf = test::manufactured_primitive(xf[0], xf[1], kLength);
      const FlowVector exact = viscous_flux({wf[1], wf[2], wf[3]}, exact_grad(xf), nrm, mu, kind == 2 ? 0.0 : kcond);
      FlowVector disc;
      for (int k = 0; k < 5; ++k) disc[k] = (euler.face_fluxes()[fi][k] - ns.face_fluxes()[fi][k]) / area;
      FlowVector alt = exact;
      if (kind == 1 && fit.has(f - mesh.num_interior_faces())) {
        // The quadratic boundary-face fit on the exact data.
        const FlowGradient gq = fit.compute(f - mesh.num_interior_faces(), exact_w, outside);
        VelocityTemperatureGradient g;
        for (std::size_t i = 0; i < 3; ++i) g[i] = gq[1 + i];
        for (int d = 0; d < 3; ++d) g[3][d] = (gq[4][d] - wf[4] / wf[0] * gq[0][d]) / (wf[0] * gas.gas_constant);
        alt = viscous_flux({wf[1], wf[2], wf[3]}, g, nrm, mu, kcond);
      }
      if (kind == 0) {
        const auto o = static_cast<std::size_t>(mesh.face_owner(f)), nb = static_cast<std::size_t>(mesh.face_neighbour(f));
        const FlowVector wo = test::manufactured_primitive(centres[o][0], centres[o][1], kLength);
        const FlowVector wn = test::manufactured_primitive(centres[nb][0], centres[nb][1], kLength);
        const auto go = exact_grad(centres[o]), gn = exact_grad(centres[nb]);
        const Vec3 d{centres[nb][0] - centres[o][0], centres[nb][1] - centres[o][1], centres[nb][2] - centres[o][2]};
        VelocityTemperatureGradient g;
        const double so[4] = {wo[1], wo[2], wo[3], temperature(wo)}, sn[4] = {wn[1], wn[2], wn[3], temperature(wn)};
        for (std::size_t i = 0; i < 4; ++i) {
          const Vec3 avg{0.5 * (go[i][0] + gn[i][0]), 0.5 * (go[i][1] + gn[i][1]), 0.5 * (go[i][2] + gn[i][2])};
          g[i] = corrected_face_gradient(avg, so[i], sn[i], d);
        }
        alt = viscous_flux({0.5 * (wo[1] + wn[1]), 0.5 * (wo[2] + wn[2]), 0.0}, g, nrm, mu, kcond);
      }
      ++count[kind];
      for (int k = 0; k < 5; ++k) {
        err[kind][0][k] += std::pow(disc[k] - exact[k], 2);
        err[kind][1][k] += std::pow(alt[k] - exact[k], 2);
        mag[kind][k] += exact[k] * exact[k];
      }
    }
    // Cell gradient errors of u and v (the four in-plane components), rms over cells away from the
    // prescribed sides.
    {
      double e = 0.0, m = 0.0;
      int cells = 0;
      for (Index c = 0; c < mesh.num_cells(); ++c) {
        const auto ci = static_cast<std::size_t>(c);
        const Vec3& x = centres[ci];
        if (x[0] < 0.1 || x[0] > 0.9 || x[1] < 0.1 || x[1] > 0.9) continue;
        const auto ge = exact_grad(x);
        for (int i = 0; i < 2; ++i)
          for (int j = 0; j < 2; ++j) {
            e += std::pow(ns.gradients()[ci][1 + i][j] - ge[static_cast<std::size_t>(i)][j], 2);
            m += ge[static_cast<std::size_t>(i)][j] * ge[static_cast<std::size_t>(i)][j];
          }
        ++cells;
      }
      std::printf("  velocity gradient error rms / rms exact, cells away from the prescribed sides: %.3e\n", std::sqrt(e / m));
    }
    const char* names[3] = {"interior", "prescribed", "symmetry"};
    for (int kind = 0; kind < 3; ++kind) {
      std::printf("  %-10s faces %6d  rms err (x-mom y-mom z-mom energy):", names[kind], count[kind]);
      for (int k = 1; k < 5; ++k) std::printf(" %.3e", std::sqrt(err[kind][0][k] / count[kind]));
      if (kind <= 1) {
        std::printf(kind == 0 ? "  | exact cell grads:" : "  | quadratic fit:");
        for (int k = 1; k < 5; ++k) std::printf(" %.3e", std::sqrt(err[kind][1][k] / count[kind]));
      }
      std::printf("  | rms exact:");
      for (int k = 1; k < 5; ++k) std::printf(" %.3e", std::sqrt(mag[kind][k] / count[kind]));
      std::printf("\n");
    }
    std::printf("  truncation rms (mass x-mom y-mom z-mom energy) boundary cells %d:", nb_cells);
    for (int k = 0; k < 5; ++k) std::printf(" %.3e", std::sqrt(tau_b[k] / nb_cells));
    std::printf("\n  truncation rms interior cells %d:", ni_cells);
    for (int k = 0; k < 5; ++k) std::printf(" %.3e", std::sqrt(tau_i[k] / ni_cells));
    std::printf("\n");
  }
}

}  // namespace
}  // namespace wingrock::fullorder
