// The two hooks of PseudoTimeSolver that dual time stepping and overset assembly use: set_time_term
// (a_c U_c on the residual and a_c on the diagonal) and set_constraint (imposed cells).
#include <cmath>
#include <numbers>

#include <gtest/gtest.h>

#include "wingrock/fullorder/block_mesh.hpp"
#include "wingrock/fullorder/pseudo_time_solver.hpp"
#include "wingrock/fullorder/turbulence_model.hpp"

namespace wingrock::fullorder {
namespace {

Mesh distorted_mesh(BlockCellShape shape) {
  BlockMeshSpec spec;
  spec.ni = 6;
  spec.nj = 5;
  spec.nk = 3;
  spec.map = [](double x, double y, double z) {
    return Vec3{2.0 * x + 0.2 * std::sin(std::numbers::pi * y), 1.5 * y + 0.1 * x * x, 0.8 * z};
  };
  spec.shape = shape;
  Mesh mesh = block_mesh(spec);
  distort_block_interior(spec, mesh, 0.2, 17);
  return mesh;
}

std::vector<PatchBoundary> all(BoundaryKind kind) {
  std::vector<PatchBoundary> b;
  for (const char* p : {"imin", "imax", "jmin", "jmax", "kmin", "kmax"}) b.push_back({p, kind});
  return b;
}

const Gas kGas;
const FlowVector kFree{1.225, 40.0, 5.0, -3.0, 101325.0};

// A smooth perturbation of the free stream (a few per cent).
std::vector<FlowVector> perturbed(const Mesh& mesh, double amplitude) {
  std::vector<FlowVector> u;
  for (const Vec3& x : mesh.cell_centroids()) {
    FlowVector w = kFree;
    const double s = std::sin(1.3 * x[0] + 0.7 * x[1]) * std::cos(2.0 * x[2]);
    w[0] *= 1.0 + amplitude * s;
    w[1] += 10.0 * amplitude * s;
    w[2] -= 5.0 * amplitude * s;
    w[4] *= 1.0 + 0.5 * amplitude * s;
    u.push_back(conservative_from_primitive(w, kGas.gamma));
  }
  return u;
}

double max_relative_difference(const std::vector<FlowVector>& a, const std::vector<FlowVector>& b) {
  const FlowVector ref = conservative_from_primitive(kFree, kGas.gamma);
  const double c = sound_speed(kFree, kGas.gamma);
  const FlowVector scale{ref[0], ref[0] * c, ref[0] * c, ref[0] * c, ref[4]};
  double worst = 0.0;
  for (std::size_t i = 0; i < a.size(); ++i)
    for (int k = 0; k < kFlowVariables; ++k) worst = std::max(worst, std::abs(a[i][k] - b[i][k]) / scale[k]);
  return worst;
}

// Second order without the limiter: smooth fields, and a limiter's switching would stall the deep
// convergence these exact checks need.
SpatialOptions smooth() {
  SpatialOptions o;
  o.limiter = false;
  return o;
}

PseudoTimeOptions tight() {
  PseudoTimeOptions o;
  o.residual_drop_orders = 11.0;
  o.max_iterations = 60;
  o.cfl_start = 20.0;
  return o;
}

// With a_c = 3 V_c / (2 dt) and S_c = a_c U*_c for the uniform free stream U* (R(U*) = 0), the unique
// solution of R(U) + a U - S = 0 is U*. Reference: U*, from a start perturbed by 5 %; tolerance 1e-9 of the
// conservative scales (the residual drop of 11 orders).
TEST(TimeTerm, UniformStateWithMatchingSourceIsTheSolution) {
  const Mesh mesh = distorted_mesh(BlockCellShape::prism);
  FlowResidual residual(mesh, kGas, kFree, all(BoundaryKind::farfield), smooth());
  PseudoTimeSolver solver(residual, tight());
  const double dt = 2e-3;
  const FlowVector u_star = conservative_from_primitive(kFree, kGas.gamma);
  std::vector<double> a;
  std::vector<FlowVector> s;
  for (double v : mesh.cell_volumes()) {
    a.push_back(1.5 * v / dt);
    FlowVector sc;
    for (int k = 0; k < kFlowVariables; ++k) sc[k] = a.back() * u_star[k];
    s.push_back(sc);
  }
  solver.set_time_term(a);
  solver.set_source(s);
  std::vector<FlowVector> u = perturbed(mesh, 0.05);
  const PseudoTimeResult result = solver.solve(u);
  EXPECT_TRUE(result.converged) << result.stop_reason << " after " << result.iterations << " iterations, drop "
                                << result.drop_orders;
  EXPECT_LT(max_relative_difference(u, std::vector<FlowVector>(u.size(), u_star)), 1e-9);
}

// The non-uniform cases below use prescribed (Dirichlet) boundaries: the characteristic far field switches
// its upwind state where the face-normal velocity changes sign, and on this curved box that happens on the
// near-tangent jmin side for a perturbed interior state — a non-differentiable residual on which the
// Newton iterations with the time term cycle at a residual of ~1e-2 instead of converging (the steady solve
// from the same start converges, to a state away from the switch).
//
// A non-trivial solution: S_c = a_c U0_c with U0 a perturbed (non-steady) field. The converged U must
// satisfy R(U) + a U - S = 0 as evaluated independently by a second FlowResidual (reference: 0; tolerance
// 1e-8 of the scaled norm of the a U term), and differ from U0 (the flux terms matter).
TEST(TimeTerm, ConvergedStateSatisfiesTheUnsteadyEquationsIndependently) {
  const Mesh mesh = distorted_mesh(BlockCellShape::hexa);
  FlowResidual residual(mesh, kGas, kFree, all(BoundaryKind::prescribed), smooth());
  PseudoTimeSolver solver(residual, tight());
  const double dt = 5e-3;
  const std::vector<FlowVector> u0 = perturbed(mesh, 0.03);
  std::vector<double> a;
  std::vector<FlowVector> s;
  for (std::size_t c = 0; c < u0.size(); ++c) {
    a.push_back(1.5 * mesh.cell_volumes()[c] / dt);
    FlowVector sc;
    for (int k = 0; k < kFlowVariables; ++k) sc[k] = a.back() * u0[c][k];
    s.push_back(sc);
  }
  solver.set_time_term(a);
  solver.set_source(s);
  std::vector<FlowVector> u = u0;
  const PseudoTimeResult result = solver.solve(u);
  EXPECT_TRUE(result.converged) << result.stop_reason << " after " << result.iterations << " iterations, drop "
                                << result.drop_orders;
  FlowResidual check(mesh, kGas, kFree, all(BoundaryKind::prescribed), smooth());
  std::vector<FlowVector> r(u.size());
  check.evaluate(u, r);
  double defect = 0.0, term = 0.0;
  for (std::size_t c = 0; c < u.size(); ++c)
    for (int k = 0; k < kFlowVariables; ++k) {
      const double scale = k == 0 ? 1.0 : (k < 4 ? 340.0 : 340.0 * 340.0);
      defect = std::max(defect, std::abs(r[c][k] + a[c] * u[c][k] - s[c][k]) / scale);
      term = std::max(term, std::abs(a[c] * u[c][k]) / scale);
    }
  EXPECT_LT(defect, 1e-8 * term);
  EXPECT_GT(max_relative_difference(u, u0), 1e-6);  // the flux moved the state
}

// Constraint: cells fixed to a known state (here a different uniform state in a slab of cells) stay
// exactly that (reference: the imposed values; tolerance 0, bit equality), the apply callback runs, and
// the other cells converge to R_c = 0 (checked with an independent FlowResidual; tolerance 1e-8 of the
// flux scale) with the time term present.
TEST(Constraint, FixedCellsKeepTheirImposedStatesExactly) {
  const Mesh mesh = distorted_mesh(BlockCellShape::tetra);
  FlowResidual residual(mesh, kGas, kFree, all(BoundaryKind::prescribed), smooth());
  PseudoTimeSolver solver(residual, tight());
  FlowVector w_fixed = kFree;
  w_fixed[0] *= 1.02;
  w_fixed[1] += 3.0;
  const FlowVector u_fixed = conservative_from_primitive(w_fixed, kGas.gamma);
  CellConstraint constraint;
  int calls = 0;
  for (const Vec3& x : mesh.cell_centroids()) constraint.fixed.push_back(x[0] < 0.6 ? 1 : 0);
  constraint.apply = [&](std::span<FlowVector> u, std::span<double> turbulence) {
    ++calls;
    EXPECT_TRUE(turbulence.empty());
    for (std::size_t c = 0; c < u.size(); ++c)
      if (constraint.fixed[c]) u[c] = u_fixed;
  };
  const std::vector<std::uint8_t> fixed = constraint.fixed;
  std::size_t n_fixed = 0;
  for (auto f : fixed) n_fixed += f;
  ASSERT_GT(n_fixed, 5u);
  ASSERT_LT(n_fixed, fixed.size() - 5);
  solver.set_constraint(constraint);
  const double dt = 0.05;
  std::vector<double> a;
  std::vector<FlowVector> s;
  const FlowVector u_inf = conservative_from_primitive(kFree, kGas.gamma);
  for (double v : mesh.cell_volumes()) {
    a.push_back(v / dt);
    FlowVector sc;
    for (int k = 0; k < kFlowVariables; ++k) sc[k] = a.back() * u_inf[k];
    s.push_back(sc);
  }
  solver.set_time_term(a);
  solver.set_source(s);
  std::vector<FlowVector> u = perturbed(mesh, 0.02);
  const PseudoTimeResult result = solver.solve(u);
  EXPECT_TRUE(result.converged) << result.stop_reason << " after " << result.iterations << " iterations, drop "
                                << result.drop_orders;
  EXPECT_GT(calls, 1);
  std::size_t wrong = 0;
  for (std::size_t c = 0; c < u.size(); ++c)
    if (fixed[c])
      for (int k = 0; k < kFlowVariables; ++k) wrong += u[c][k] != u_fixed[k];
  EXPECT_EQ(wrong, 0u);
  FlowResidual check(mesh, kGas, kFree, all(BoundaryKind::prescribed), smooth());
  std::vector<FlowVector> r(u.size());
  check.evaluate(u, r);
  double defect = 0.0, flux = 0.0;
  for (std::size_t c = 0; c < u.size(); ++c)
    for (int k = 0; k < kFlowVariables; ++k) {
      const double scale = k == 0 ? 1.0 : (k < 4 ? 340.0 : 340.0 * 340.0);
      if (!fixed[c]) defect = std::max(defect, std::abs(r[c][k] + a[c] * u[c][k] - s[c][k]) / scale);
      flux = std::max(flux, std::abs(a[c] * u[c][k]) / scale);
    }
  EXPECT_LT(defect, 1e-8 * flux);
  // the free cells next to the fixed slab feel it: not all at the free stream
  double moved = 0.0;
  for (std::size_t c = 0; c < u.size(); ++c)
    if (!fixed[c]) moved = std::max(moved, std::abs(u[c][0] - u_inf[0]) / u_inf[0]);
  EXPECT_GT(moved, 1e-4);
}

// The SA time term (URANS): air at rest in a box of symmetry planes (no walls, no vorticity), so the model's
// own residual vanishes for any uniform nu_tilde and R = a (nu - nu*) with a = V/dt, s = a nu*. Reference:
// the implicit steps drive nu_tilde to nu* (1.5 x the far-field value) in every cell; tolerance 1e-10
// relative; and the residual norm at nu* is ~0 (1e-12 of its value at the start).
TEST(TurbulenceTimeTerm, DrivesTheModelToTheBdfTarget) {
  BlockMeshSpec spec;
  spec.ni = spec.nj = spec.nk = 3;
  const Mesh mesh = block_mesh(spec);
  SpatialOptions options;
  options.model = FlowModel::navier_stokes;
  const FlowVector rest{1.225, 0.0, 0.0, 0.0, 101325.0};
  FlowResidual flow(mesh, kGas, rest, all(BoundaryKind::symmetry), options);
  const std::vector<FlowVector> u(static_cast<std::size_t>(mesh.num_cells()), conservative_from_primitive(rest, kGas.gamma));
  std::vector<FlowVector> r(u.size());
  flow.evaluate(u, r);
  std::unique_ptr<TurbulenceModel> sa = make_turbulence_model("sa", flow);
  const double target = 1.5 * sa->state()[0];
  const double dt = 1e-3;
  std::vector<double> a, src;
  for (double v : mesh.cell_volumes()) {
    a.push_back(v / dt);
    src.push_back(v / dt * target);
  }
  sa->set_time_term(a, src);
  const double start = sa->residual_norm();
  for (int i = 0; i < 5; ++i) sa->implicit_step(1e6);
  for (double nu : sa->state()) EXPECT_NEAR(nu, target, 1e-10 * target);
  EXPECT_LT(sa->residual_norm(), 1e-12 * start);
  EXPECT_GT(start, 0.0);
  EXPECT_THROW(sa->set_time_term(std::vector<double>(2, 1.0), std::vector<double>(2, 1.0)), std::invalid_argument);
}

TEST(Constraint, WrongSizesAndAMissingCallbackAreRejected) {
  const Mesh mesh = distorted_mesh(BlockCellShape::hexa);
  FlowResidual residual(mesh, kGas, kFree, all(BoundaryKind::farfield), SpatialOptions{});
  PseudoTimeSolver solver(residual, PseudoTimeOptions{});
  CellConstraint c;
  c.fixed.assign(3, 1);
  c.apply = [](std::span<FlowVector>, std::span<double>) {};
  EXPECT_THROW(solver.set_constraint(c), std::invalid_argument);
  c.fixed.assign(static_cast<std::size_t>(mesh.num_cells()), 0);
  c.apply = nullptr;
  EXPECT_THROW(solver.set_constraint(c), std::invalid_argument);
  EXPECT_THROW(solver.set_time_term(std::vector<double>(4, 1.0)), std::invalid_argument);
}

}  // namespace
}  // namespace wingrock::fullorder
