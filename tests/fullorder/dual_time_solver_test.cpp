#include "wingrock/fullorder/dual_time_solver.hpp"

#include <cmath>
#include <cstdlib>
#include <iostream>
#include <numbers>

#include <gtest/gtest.h>

#include "wingrock/fullorder/block_mesh.hpp"
#include "wingrock/fullorder/forces.hpp"
#include "wingrock/fullorder/grid_motion.hpp"

namespace wingrock::fullorder {
namespace {

Vec3 curved(double x, double y, double z) {
  return {2.0 * x + 0.2 * std::sin(std::numbers::pi * y), 1.5 * y + 0.1 * x * x, 0.8 * z + 0.1 * x * y};
}

Mesh distorted_mesh(BlockCellShape shape, std::uint64_t seed, int ni = 6, int nj = 5, int nk = 4) {
  BlockMeshSpec spec;
  spec.ni = ni;
  spec.nj = nj;
  spec.nk = nk;
  spec.map = curved;
  spec.shape = shape;
  Mesh mesh = block_mesh(spec);
  distort_block_interior(spec, mesh, 0.25, seed);
  return mesh;
}

std::vector<PatchBoundary> all(BoundaryKind kind) {
  std::vector<PatchBoundary> b;
  for (const char* p : {"imin", "imax", "jmin", "jmax", "kmin", "kmax"}) b.push_back({p, kind});
  return b;
}

// Rodrigues: x rotated by `angle` about the unit axis through `centre`, then translated by `shift`.
Vec3 rigid(const Vec3& x, const Vec3& axis, double angle, const Vec3& centre, const Vec3& shift) {
  const Vec3 r{x[0] - centre[0], x[1] - centre[1], x[2] - centre[2]};
  const double c = std::cos(angle), s = std::sin(angle);
  const double kr = axis[0] * r[0] + axis[1] * r[1] + axis[2] * r[2];
  const Vec3 kxr{axis[1] * r[2] - axis[2] * r[1], axis[2] * r[0] - axis[0] * r[2], axis[0] * r[1] - axis[1] * r[0]};
  Vec3 out;
  for (int d = 0; d < 3; ++d) out[d] = centre[d] + shift[d] + r[d] * c + kxr[d] * s + axis[d] * kr * (1.0 - c);
  return out;
}

// Rotation about (1, 2, 3)/|.| up to ~2.4 rad (138 degrees) with a translation of ~1 mesh length, over t in
// [0, 1] s.
DualTimeSolver::NodePositions rigid_motion(std::vector<Vec3> x0) {
  return [x0 = std::move(x0)](double t) {
    const double n = std::sqrt(14.0);
    const Vec3 axis{1.0 / n, 2.0 / n, 3.0 / n};
    std::vector<Vec3> x;
    x.reserve(x0.size());
    for (const Vec3& p : x0)
      x.push_back(rigid(p, axis, 2.0 * std::sin(3.0 * t) + 0.5 * t, {1.0, 0.7, 0.4}, {1.0 * t, -0.5 * t * t, 0.3 * std::sin(4.0 * t)}));
    return x;
  };
}

// A smooth deformation (volumes change, quadrilaterals warp), periodic in t.
DualTimeSolver::NodePositions deforming_motion(std::vector<Vec3> x0) {
  return [x0 = std::move(x0)](double t) {
    const double a = 0.06 * std::sin(2.0 * std::numbers::pi * t);
    std::vector<Vec3> x;
    x.reserve(x0.size());
    for (const Vec3& p : x0)
      x.push_back({p[0] + a * std::sin(1.7 * p[1] + 0.5 * p[2]), p[1] + a * std::cos(1.3 * p[0]) * p[2],
                   p[2] + a * std::sin(2.1 * p[0] + 0.9 * p[1])});
    return x;
  };
}

struct Case {
  BlockCellShape shape;
  bool deforming;
};

class MovingFreeStream : public ::testing::TestWithParam<Case> {};

// Free-stream preservation on a moving mesh: with the GCL normal speeds, R*(U_inf) = U_inf (GCL defect) = 0
// in every cell, so a uniform flow stays uniform. Reference: U_inf; tolerance 1e-12 of the conservative
// scales (rho, rho c, rho c^2) after 100 BDF2 steps (issue-5 acceptance). Second-order Roe, limiter on.
// With the floor every step finds R*(U^n) at round-off (printed: max |R*(U_inf)|) and runs no inner
// iteration; a GCL violation would put R* far above the floor (next test) and make the state drift.
TEST_P(MovingFreeStream, UniformFlowStaysUniformFor100Steps) {
  Mesh mesh = distorted_mesh(GetParam().shape, 3, 4, 4, 3);
  const std::vector<Vec3> x0(mesh.nodes().begin(), mesh.nodes().end());
  const Gas gas;
  const double speed = 25.0, alpha = 20.0 * std::numbers::pi / 180.0;
  const FlowVector w_inf{1.225, speed * std::cos(alpha), 0.3, speed * std::sin(alpha), 101325.0};
  FlowResidual residual(mesh, gas, w_inf, all(BoundaryKind::farfield), SpatialOptions{});
  DualTimeOptions options;
  options.time_step = 0.01;
  options.inner_residual_floor = 2e-14;  // round-off here is ~1.5e-15 (scaled, m^2); a looser floor lets
                                         // unconverged inner errors accumulate (1e-10 gave a drift of 2.5e-10)
  // Study knobs: WINGROCK_TEST_FLOOR=0 WINGROCK_TEST_INNER=3 forces 3 inner iterations on round-off residuals.
  if (const char* floor = std::getenv("WINGROCK_TEST_FLOOR")) options.inner_residual_floor = std::atof(floor);
  if (const char* inner = std::getenv("WINGROCK_TEST_INNER")) options.inner.max_iterations = std::atoi(inner);
  options.inner.gmres_max_iterations = 5;  // the linear systems have round-off right-hand sides
  DualTimeSolver solver(mesh, residual, GetParam().deforming ? deforming_motion(x0) : rigid_motion(x0), options);
  const FlowVector u_inf = conservative_from_primitive(w_inf, gas.gamma);
  std::vector<FlowVector> u(static_cast<std::size_t>(mesh.num_cells()), u_inf);
  double gcl = 0.0, vmin = 1e300, vmax = 0.0;
  int inner = 0;
  double worst_start = 0.0;  // the largest R*(U^n) norm a step started from
  for (int n = 0; n < 100; ++n) {
    const DualTimeStepReport report = solver.step(u);
    inner += report.inner_iterations;
    if (report.inner_iterations == 0) worst_start = std::max(worst_start, report.inner_residual);
    if (std::getenv("WINGROCK_TEST_VERBOSE")) {
      double d = 0.0;
      for (const FlowVector& uc : u) d = std::max(d, std::abs(uc[0] - u_inf[0]));
      std::cout << "step " << report.step << " inner " << report.inner_iterations << " " << report.inner_stop_reason
                << " res " << report.inner_residual << " drho " << d << "\n";
    }
    EXPECT_EQ(report.order, n == 0 ? 1 : 2);
    gcl = std::max(gcl, report.max_gcl_defect);
    for (double v : mesh.cell_volumes()) {
      vmin = std::min(vmin, v);
      vmax = std::max(vmax, v);
    }
  }
  EXPECT_NEAR(solver.time(), 1.0, 1e-12);
  const double c = sound_speed(w_inf, gas.gamma);
  const FlowVector scale{w_inf[0], w_inf[0] * c, w_inf[0] * c, w_inf[0] * c, w_inf[0] * c * c};
  double drift = 0.0;
  for (const FlowVector& uc : u)
    for (int k = 0; k < kFlowVariables; ++k) drift = std::max(drift, std::abs(uc[k] - u_inf[k]) / scale[k]);
  EXPECT_LT(drift, 1e-12) << "max relative drift after 100 steps";
  EXPECT_LT(gcl, 1e-10) << "max GCL defect / V, 1/s";
  std::cout << "[ drift ] shape " << static_cast<int>(GetParam().shape) << (GetParam().deforming ? " deforming" : " rigid")
            << ": max drift " << drift << ", max GCL defect/V " << gcl << " 1/s, volumes " << vmin << ".." << vmax
            << ", inner iterations " << inner << ", max |R*(U_inf)| (scaled) " << worst_start << "\n";
}

INSTANTIATE_TEST_SUITE_P(EveryCellTypeRigidAndDeforming, MovingFreeStream,
                         ::testing::Values(Case{BlockCellShape::hexa, false}, Case{BlockCellShape::prism, false},
                                           Case{BlockCellShape::tetra, false}, Case{BlockCellShape::pyramid, false},
                                           Case{BlockCellShape::hexa, true}, Case{BlockCellShape::prism, true},
                                           Case{BlockCellShape::tetra, true}, Case{BlockCellShape::pyramid, true}));

// The check above can fail: BDF2 time terms with BDF1 normal speeds (dV^{n->n+1} / dt, a GCL violation)
// leave R*(U_inf) = U_inf x (GCL defect), far above round-off on a deforming mesh. Reference: that
// defect (nonzero); asserts the violation is at least 1e-6 of the flux scale.
TEST(MovingFreeStream, InconsistentNormalSpeedsBreakIt) {
  Mesh mesh = distorted_mesh(BlockCellShape::tetra, 3);
  const std::vector<Vec3> x0(mesh.nodes().begin(), mesh.nodes().end());
  const auto at = deforming_motion(x0);
  const Gas gas;
  const FlowVector w_inf{1.225, 25.0, 0.0, 0.0, 101325.0};
  const double dt = 0.01, t = 0.3;
  mesh.move_nodes(at(t - dt));
  const std::vector<double> vm(mesh.cell_volumes().begin(), mesh.cell_volumes().end());
  mesh.move_nodes(at(t));
  const std::vector<double> vn(mesh.cell_volumes().begin(), mesh.cell_volumes().end());
  const std::vector<Vec3> xn = at(t);
  mesh.move_nodes(at(t + dt));
  FlowResidual residual(mesh, gas, w_inf, all(BoundaryKind::farfield), SpatialOptions{});
  residual.set_face_normal_speeds(grid_velocities(mesh, xn, {}, dt).normal_speeds);  // BDF1 speeds
  const FlowVector u_inf = conservative_from_primitive(w_inf, gas.gamma);
  std::vector<FlowVector> u(static_cast<std::size_t>(mesh.num_cells()), u_inf), r(u.size());
  residual.evaluate(u, r);
  double worst = 0.0, vmax = 0.0;
  for (std::size_t c = 0; c < u.size(); ++c) {
    const double v1 = mesh.cell_volumes()[c];
    vmax = std::max(vmax, v1);
    const double bdf2 = (3.0 * v1 - 4.0 * vn[c] + vm[c]) / (2.0 * dt);
    worst = std::max(worst, std::abs(r[c][0] + bdf2 * u_inf[0]) / (u_inf[0] * vmax / dt));
  }
  EXPECT_GT(worst, 1e-6);
}

// Restart: a run interrupted after 3 steps and resumed on freshly built objects from the saved
// DualTimeState and U^n continues bit for bit as the uninterrupted 6-step run (reference: that run;
// tolerance 0, exact equality of every state and node).
TEST(DualTimeSolver, ResumedRunEqualsTheUninterruptedOneBitForBit) {
  const Gas gas;
  const FlowVector w_inf{1.225, 30.0, 5.0, 0.0, 101325.0};
  auto initial = [&](const Mesh& mesh) {
    std::vector<FlowVector> u;
    for (const Vec3& x : mesh.cell_centroids()) {
      FlowVector w = w_inf;
      const double bump = std::exp(-((x[0] - 1.0) * (x[0] - 1.0) + (x[1] - 0.75) * (x[1] - 0.75)) / 0.2);
      w[0] *= 1.0 + 0.05 * bump;
      w[1] += 5.0 * bump;
      w[4] *= 1.0 + 0.03 * bump;
      u.push_back(conservative_from_primitive(w, gas.gamma));
    }
    return u;
  };
  DualTimeOptions options;
  options.time_step = 0.02;
  options.inner.max_iterations = 4;
  auto run = [&](int steps, const DualTimeState* resume_from, std::vector<FlowVector>* u_in, DualTimeState* save) {
    Mesh mesh = distorted_mesh(BlockCellShape::prism, 4, 4, 4, 3);
    const std::vector<Vec3> x0(mesh.nodes().begin(), mesh.nodes().end());
    FlowResidual residual(mesh, gas, w_inf, all(BoundaryKind::farfield), SpatialOptions{});
    DualTimeSolver solver(mesh, residual, rigid_motion(x0), options);
    std::vector<FlowVector> u = u_in ? *u_in : initial(mesh);
    if (resume_from) solver.resume(*resume_from);
    for (int n = 0; n < steps; ++n) solver.step(u);
    if (save) *save = solver.state();
    return u;
  };
  const std::vector<FlowVector> straight = run(6, nullptr, nullptr, nullptr);
  DualTimeState saved;
  std::vector<FlowVector> half = run(3, nullptr, nullptr, &saved);
  EXPECT_EQ(saved.step, 3);
  DualTimeState final_state;
  const std::vector<FlowVector> resumed = run(3, &saved, &half, &final_state);
  EXPECT_EQ(final_state.step, 6);
  ASSERT_EQ(straight.size(), resumed.size());
  std::size_t differing = 0;
  for (std::size_t c = 0; c < straight.size(); ++c)
    for (int k = 0; k < kFlowVariables; ++k) differing += straight[c][k] != resumed[c][k];
  EXPECT_EQ(differing, 0u);
  // the run is not trivial: the flow changed
  const std::vector<FlowVector> start = [&] {
    Mesh mesh = distorted_mesh(BlockCellShape::prism, 4, 4, 4, 3);
    return initial(mesh);
  }();
  double change = 0.0;
  for (std::size_t c = 0; c < straight.size(); ++c) change = std::max(change, std::abs(straight[c][0] - start[c][0]));
  EXPECT_GT(change, 1e-4);
}

TEST(DualTimeOptions, ValidateNamesTheOption) {
  DualTimeOptions o;
  EXPECT_NE(o.validate().find("time_step"), std::string::npos);
  o.time_step = 0.1;
  EXPECT_EQ(o.validate(), "");
  o.order = 3;
  EXPECT_NE(o.validate().find("order"), std::string::npos);
  o.order = 2;
  o.inner.max_iterations = 0;
  EXPECT_NE(o.validate().find("inner: max_iterations"), std::string::npos);
}

// ---------------------------------------------------------------------------------------------------------
// A rolling wing: a flat rectangular plate (chord c = span b = 1 m, thickness 0.1 m, aspect ratio 1) in a
// stretched lattice box (12 x 12 x 11 cells, 6 across the chord and span), Euler, M = 0.29, zero incidence, forced roll phi(t) = phi0 (1 - cos w t) about the
// free-stream axis, reduced frequency k = w c / (2 V) = 0.1. Reference (sanity, not verification): the
// quasi-steady roll damping of the strip theory with Helmbold's low-aspect-ratio lift slope,
// Cl_p = -a / 6, a = 2 pi A / (2 + sqrt(A^2 + 4)) = 1.48 (A = 1) -> Cl_p = -0.25; at the quarter period
// (maximum rate) Cl / p_hat must be negative and within a factor 2 of it (coarse grid, unsteady lag).

Mesh box_wing_mesh() {
  auto axis = [](double half_body, int inner, int outer, double extent) {
    std::vector<double> x;
    const double first = 2.0 * half_body / inner;
    // geometric stretching outside with growth g such that the outer cells reach `extent`
    double g = 1.3;
    for (int it = 0; it < 60; ++it) {  // solve first * (g^outer - 1)/(g - 1) = extent - half_body
      const double f = first * (std::pow(g, outer) - 1.0) / (g - 1.0) - (extent - half_body);
      const double df = first * (outer * std::pow(g, outer - 1) * (g - 1.0) - (std::pow(g, outer) - 1.0)) / ((g - 1.0) * (g - 1.0));
      g -= f / df;
    }
    std::vector<double> right{half_body};
    double h = first;
    for (int i = 0; i < outer; ++i) {
      h *= g;
      right.push_back(right.back() + h);
    }
    right.back() = extent;
    for (int i = outer; i >= 1; --i) x.push_back(-right[static_cast<std::size_t>(i)]);
    for (int i = 0; i <= inner; ++i) x.push_back(-half_body + first * i);
    for (int i = 1; i <= outer; ++i) x.push_back(right[static_cast<std::size_t>(i)]);
    return x;
  };
  const std::vector<double> xs = axis(0.5, 6, 3, 6.0), ys = axis(0.5, 6, 3, 6.0);
  std::vector<double> zs = axis(0.05, 1, 5, 6.0);
  const int ni = static_cast<int>(xs.size()) - 1, nj = static_cast<int>(ys.size()) - 1, nk = static_cast<int>(zs.size()) - 1;
  auto node = [&](int i, int j, int k) { return static_cast<Index>(i + (ni + 1) * (j + (nj + 1) * k)); };
  std::vector<Vec3> nodes;
  for (int k = 0; k <= nk; ++k)
    for (int j = 0; j <= nj; ++j)
      for (int i = 0; i <= ni; ++i) nodes.push_back({xs[static_cast<std::size_t>(i)], ys[static_cast<std::size_t>(j)], zs[static_cast<std::size_t>(k)]});
  auto solid = [&](int i, int j, int k) {
    const double xc = 0.5 * (xs[static_cast<std::size_t>(i)] + xs[static_cast<std::size_t>(i) + 1]);
    const double yc = 0.5 * (ys[static_cast<std::size_t>(j)] + ys[static_cast<std::size_t>(j) + 1]);
    const double zc = 0.5 * (zs[static_cast<std::size_t>(k)] + zs[static_cast<std::size_t>(k) + 1]);
    return std::abs(xc) < 0.5 && std::abs(yc) < 0.5 && std::abs(zc) < 0.05;
  };
  MeshBuilder builder(nodes);
  builder.declare_patch("farfield");
  builder.declare_patch("wing");
  for (int k = 0; k < nk; ++k)
    for (int j = 0; j < nj; ++j)
      for (int i = 0; i < ni; ++i) {
        if (solid(i, j, k)) continue;
        const std::array<Index, 8> h{node(i, j, k),         node(i + 1, j, k),         node(i + 1, j + 1, k),
                                     node(i, j + 1, k),     node(i, j, k + 1),         node(i + 1, j, k + 1),
                                     node(i + 1, j + 1, k + 1), node(i, j + 1, k + 1)};
        builder.add_cell(CellType::hexa, h);
        // the six faces: (neighbour offset, its four nodes)
        const std::array<std::array<int, 3>, 6> offsets{{{-1, 0, 0}, {1, 0, 0}, {0, -1, 0}, {0, 1, 0}, {0, 0, -1}, {0, 0, 1}}};
        const std::array<std::array<int, 4>, 6> faces{{{0, 3, 7, 4}, {1, 2, 6, 5}, {0, 1, 5, 4}, {3, 2, 6, 7}, {0, 1, 2, 3}, {4, 5, 6, 7}}};
        for (std::size_t f = 0; f < 6; ++f) {
          const int a = i + offsets[f][0], b = j + offsets[f][1], c = k + offsets[f][2];
          const bool outside = a < 0 || b < 0 || c < 0 || a >= ni || b >= nj || c >= nk;
          if (!outside && !solid(a, b, c)) continue;
          const std::array<Index, 4> fn{h[static_cast<std::size_t>(faces[f][0])], h[static_cast<std::size_t>(faces[f][1])],
                                        h[static_cast<std::size_t>(faces[f][2])], h[static_cast<std::size_t>(faces[f][3])]};
          builder.add_boundary_face(fn, outside ? "farfield" : "wing");
        }
      }
  return std::move(builder).build();
}

TEST(DualTimeSolver, ForcedRollOfAPlateWingGivesRollDamping) {
  Mesh mesh = box_wing_mesh();
  const std::vector<Vec3> x0(mesh.nodes().begin(), mesh.nodes().end());
  const Gas gas;
  const double speed = 100.0;
  const FlowVector w_inf{1.225, speed, 0.0, 0.0, 101325.0};
  FlowResidual residual(mesh, gas, w_inf, {{"farfield", BoundaryKind::farfield}, {"wing", BoundaryKind::slip_wall}},
                        SpatialOptions{});
  const double omega = 0.1 * 2.0 * speed / 1.0, phi0 = 5.0 * std::numbers::pi / 180.0;
  // phi > 0 right wing down = a rotation by -phi about the mesh x axis (mesh z up, body x = -mesh x).
  auto positions = [&](double t) {
    const double phi = phi0 * (1.0 - std::cos(omega * t));
    std::vector<Vec3> x;
    for (const Vec3& p : x0) x.push_back(rigid(p, {1.0, 0.0, 0.0}, -phi, {0, 0, 0}, {0, 0, 0}));
    return x;
  };
  DualTimeOptions options;
  options.time_step = 2.0 * std::numbers::pi / omega / 24.0;  // 24 steps per period
  options.inner.residual_drop_orders = 2.5;
  options.inner.max_iterations = 15;
  DualTimeSolver solver(mesh, residual, positions, options);
  std::vector<FlowVector> u(static_cast<std::size_t>(mesh.num_cells()), conservative_from_primitive(w_inf, gas.gamma));
  const std::size_t wing = mesh.patch_index("wing");
  ForceReference ref;
  ref.area = 1.0;
  ref.span = 1.0;
  ref.chord = 1.0;
  std::vector<FlowVector> r(u.size());
  double cl = 0.0, p_hat = 0.0;
  for (int n = 0; n < 6; ++n) {  // a quarter period: phi rises to phi0, p to its maximum
    const DualTimeStepReport report = solver.step(u);
    residual.evaluate(u, r);
    const ForceReport forces = integrate_forces(residual, std::span<const std::size_t>(&wing, 1), ref);
    cl = forces.Cl;
    p_hat = phi0 * omega * std::sin(omega * report.time) * 1.0 / (2.0 * speed);
    std::cout << "[ roll ] step " << report.step << " t " << report.time << " s, phi "
              << phi0 * (1.0 - std::cos(omega * report.time)) * 180.0 / std::numbers::pi << " deg, p_hat " << p_hat
              << ", Cl " << cl << ", inner " << report.inner_iterations << " it, drop " << report.inner_drop_orders
              << ", " << report.wall_seconds << " s\n";
  }
  const double cl_p = cl / p_hat;
  const double a = 2.0 * std::numbers::pi / (2.0 + std::sqrt(5.0));
  EXPECT_LT(cl_p, -0.5 * a / 6.0) << "Cl_p = " << cl_p;
  EXPECT_GT(cl_p, -2.0 * a / 6.0) << "Cl_p = " << cl_p;
}

}  // namespace
}  // namespace wingrock::fullorder
