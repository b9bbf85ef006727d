// UnsteadySimulation, the orchestration of one unsteady run, against exact references:
//   - a uniform stream stays uniform (to round-off) while the whole mesh rolls rigidly, and while two
//     near-body boxes move arbitrarily inside a fixed background box (a tilted-axis roll carried by a
//     swinging parent node, a held polynomial turn; overset re-assembly every step, zero orphans, the
//     global overset conservation error at round-off), with and without forced inner iterations;
//   - free-to-roll coupling with the aerodynamic moment switched off (the verification option): a
//     spring-damper rig  I phi'' + c phi' + k phi = 0  follows the exact damped oscillation to the BDF2
//     error, and the energy account closes per cycle (the friction loss equals the exact c int p^2 dt);
//   - a run stopped after some steps and resumed from state() (also through the HDF5 checkpoint) gives
//     bit for bit the numbers of the uninterrupted run (rolling channel with walls, free roll, strong
//     coupling).

#include "wingrock/fullorder/unsteady_simulation.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <numbers>

#include "wingrock/fullorder/block_mesh.hpp"
#include "wingrock/fullorder/checkpoint.hpp"

namespace fo = wingrock::fullorder;
using fo::Vec3;

namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kDeg = kPi / 180.0;

fo::Mesh box(int n, Vec3 lo, Vec3 hi) {
  fo::BlockMeshSpec s;
  s.ni = s.nj = s.nk = n;
  s.patch_names = {"xmin", "xmax", "ymin", "ymax", "zmin", "zmax"};
  s.map = [lo, hi](double x, double y, double z) {
    return Vec3{lo[0] + (hi[0] - lo[0]) * x, lo[1] + (hi[1] - lo[1]) * y, lo[2] + (hi[2] - lo[2]) * z};
  };
  return fo::block_mesh(s);
}

std::vector<fo::PatchBoundary> box_boundaries(const std::string& component, fo::BoundaryKind kind) {
  std::vector<fo::PatchBoundary> b;
  for (const char* p : {"xmin", "xmax", "ymin", "ymax", "zmin", "zmax"}) b.push_back({fo::CompositeMesh::patch_name(component, p), kind});
  return b;
}

// M = 0.3 at alpha = 10 deg, 288 K, 1 atm.
fo::FlowVector free_stream(const fo::Gas& gas) {
  const double T = 288.15, p = 101325.0, rho = p / (gas.gas_constant * T);
  const double V = 0.3 * std::sqrt(gas.gamma * gas.gas_constant * T);
  const Vec3 e = fo::free_stream_direction(10.0 * kDeg, 0.0);
  return {rho, V * e[0], V * e[1], V * e[2], p};
}

fo::MotionNodeSpec roll_node(const std::string& name, double amplitude, double frequency) {
  fo::MotionNodeSpec s;
  s.name = name;
  s.axis_direction = {-1.0, 0.0, 0.0};
  s.law.kind = fo::MotionLawKind::fourier;
  s.law.frequency = frequency;
  s.law.sin_coefficients = {amplitude};
  return s;
}

fo::UnsteadyOptions options(double dt, int steps) {
  fo::UnsteadyOptions o;
  o.dual_time.time_step = dt;
  o.dual_time.inner.max_iterations = 10;
  o.dual_time.inner_residual_floor = 1e-13;  // a uniform stream starts at round-off
  o.steps = steps;
  return o;
}

double max_relative_drift(std::span<const fo::FlowVector> u, const fo::FlowVector& w_inf, const fo::Gas& gas) {
  const fo::FlowVector u_inf = fo::conservative_from_primitive(w_inf, gas.gamma);
  const double scale[5] = {u_inf[0], u_inf[0] * std::hypot(w_inf[1], w_inf[2], w_inf[3]),
                           u_inf[0] * std::hypot(w_inf[1], w_inf[2], w_inf[3]),
                           u_inf[0] * std::hypot(w_inf[1], w_inf[2], w_inf[3]), u_inf[4]};
  double drift = 0.0;
  for (const auto& s : u)
    for (int k = 0; k < 5; ++k)
      drift = std::max(drift, std::abs(s[static_cast<std::size_t>(k)] - u_inf[static_cast<std::size_t>(k)]) / scale[k]);
  return drift;
}

}  // namespace

TEST(UnsteadySimulation, UniformStreamStaysUniformWhenTheWholeMeshRolls) {
  // Reference: the exact solution is the free stream itself; GCL-consistent grid speeds keep it to
  // round-off (issue 5 acceptance: drift <= 1e-12 after 100 steps of rigid motion).
  const fo::Gas gas;
  const fo::FlowVector w = free_stream(gas);
  std::vector<fo::UnsteadyComponent> comps;
  comps.push_back({"mesh", box(4, {-1, -1, -1}, {1, 1, 1}), "wing"});
  fo::MotionTree tree({roll_node("wing", 20.0 * kDeg, 5.0)});
  fo::UnsteadySimulation sim(std::move(comps), box_boundaries("mesh", fo::BoundaryKind::farfield), std::move(tree), gas, w,
                             fo::SpatialOptions{}, options(0.002, 100));
  fo::StepRecord last;
  while (!sim.finished()) last = sim.step();
  EXPECT_EQ(sim.steps_done(), 100);
  EXPECT_NEAR(last.time, 0.2, 1e-14);
  EXPECT_NEAR(last.phi, 20.0 * kDeg * std::sin(2 * kPi * 5.0 * 0.2), 1e-14);  // the law itself
  EXPECT_LE(max_relative_drift(sim.solution(), w, gas), 1e-12);
}

namespace {

// Two near-body boxes moving inside a fixed background box, 100 BDF2 steps of dt = 5 ms (one period of the
// 2 Hz law):
//   "body" (8^3 cells, half-width 0.8 m around (0.9, 0, 0)) rolls about the tilted axis (1, 2, 3)/sqrt(14)
//          through (0.9, 0.05, -0.03) by 25 deg sin(2 pi 2 t) + 8 deg cos(4 pi 2 t), carried by the node
//          "carrier", which swings it about a y axis 8 m below (0.02 rad sin(2 pi 2 t): a translation of
//          +-0.16 m along x with a 1.1 deg pitch);
//   "flap" (5^3 cells, half-width 0.5 m around (-1.1, 0, 0)) turns about (0.3, 0.2, 1) through its centre
//          by the polynomial 2 t - 3 t^2 rad, held after 0.4 s (0.32 rad; zero rate after the hold).
// Background 16^3 cells over [-2.6, 2.6]^3 (0.325 m cells: the near-body cells, 0.2 m, win); free stream
// M = 0.3, alpha 10 deg, beta 5 deg. The covered background cells are all receptors (the boxes' field
// cells span < 5 background cells), so there are no holes: moving holes are exercised on the delta wing
// cases (tests/apps/overset_cycle_test.cpp), not here.
struct MovingOversetRun {
  std::unique_ptr<fo::UnsteadySimulation> sim;
  fo::FlowVector w;
};

MovingOversetRun moving_overset_boxes(const fo::Gas& gas, const fo::UnsteadyOptions& o) {
  const double T = 288.15, p = 101325.0, rho = p / (gas.gas_constant * T);
  const double V = 0.3 * std::sqrt(gas.gamma * gas.gas_constant * T);
  const Vec3 e = fo::free_stream_direction(10.0 * kDeg, 5.0 * kDeg);
  const fo::FlowVector w{rho, V * e[0], V * e[1], V * e[2], p};
  std::vector<fo::UnsteadyComponent> comps;
  comps.push_back({"background", box(16, {-2.6, -2.6, -2.6}, {2.6, 2.6, 2.6}), ""});
  comps.push_back({"body", box(8, {0.1, -0.8, -0.8}, {1.7, 0.8, 0.8}), "body"});
  comps.push_back({"flap", box(5, {-1.6, -0.5, -0.5}, {-0.6, 0.5, 0.5}), "flap"});
  auto b = box_boundaries("background", fo::BoundaryKind::farfield);
  for (auto& x : box_boundaries("body", fo::BoundaryKind::overset)) b.push_back(x);
  for (auto& x : box_boundaries("flap", fo::BoundaryKind::overset)) b.push_back(x);
  fo::MotionNodeSpec carrier;
  carrier.name = "carrier";
  carrier.axis_origin = {0.0, 0.0, -8.0};
  carrier.axis_direction = {0.0, 1.0, 0.0};
  carrier.law.kind = fo::MotionLawKind::fourier;
  carrier.law.frequency = 2.0;
  carrier.law.sin_coefficients = {0.02};
  fo::MotionNodeSpec body;
  body.name = "body";
  body.parent = "carrier";
  body.axis_origin = {0.9, 0.05, -0.03};
  body.axis_direction = {1.0, 2.0, 3.0};
  body.law.kind = fo::MotionLawKind::fourier;
  body.law.frequency = 2.0;
  body.law.sin_coefficients = {25.0 * kDeg};
  body.law.cos_coefficients = {0.0, 8.0 * kDeg};
  fo::MotionNodeSpec flap;
  flap.name = "flap";
  flap.axis_origin = {-1.1, 0.0, 0.0};
  flap.axis_direction = {0.3, 0.2, 1.0};
  flap.law.kind = fo::MotionLawKind::polynomial;
  flap.law.polynomial = {0.0, 2.0, -3.0};
  flap.law.hold_after = 0.4;
  return {std::make_unique<fo::UnsteadySimulation>(std::move(comps), b, fo::MotionTree({carrier, body, flap}), gas, w,
                                                   fo::SpatialOptions{}, o),
          w};
}

// Runs the 100 steps and checks every step: no orphan, receptors present, conservation error at round-off.
double run_moving_overset(const fo::UnsteadyOptions& o, int* inner_iterations, double* worst_conservation) {
  const fo::Gas gas;
  MovingOversetRun run = moving_overset_boxes(gas, o);
  fo::UnsteadySimulation& sim = *run.sim;
  EXPECT_NE(sim.overset(), nullptr);
  *inner_iterations = 0;
  *worst_conservation = 0.0;
  double worst_step = 0.0;
  fo::Index max_holes = 0, min_holes = 1 << 30;
  while (!sim.finished()) {
    const fo::StepRecord r = sim.step();
    EXPECT_EQ(r.orphan_cells, 0) << "step " << r.step;
    EXPECT_GT(r.receptor_cells, 0);
    max_holes = std::max(max_holes, r.hole_cells);
    min_holes = std::min(min_holes, r.hole_cells);
    *inner_iterations += r.inner_iterations;
    *worst_conservation = std::max(*worst_conservation, std::abs(r.conservation_error));
    worst_step = std::max(worst_step, max_relative_drift(sim.solution(), run.w, gas));
  }
  EXPECT_EQ(sim.steps_done(), 100);
  std::printf("[ overset ] %d cells, hole cells %d ... %d\n", static_cast<int>(sim.mesh().num_cells()), static_cast<int>(min_holes),
              static_cast<int>(max_holes));
  // the motion really happened: the flap reached its hold angle 2 * 0.4 - 3 * 0.16 = 0.32 rad
  EXPECT_NEAR(sim.motion().angle(sim.motion().index("flap"), sim.time()).theta, 0.32, 1e-14);
  return std::max(worst_step, max_relative_drift(sim.solution(), run.w, gas));
}

}  // namespace

TEST(UnsteadySimulation, UniformStreamStaysUniformWithNearBodyGridsMovingArbitrarilyInsideABackground) {
  // Reference: the free stream (least-squares receptor stencils are exact for it, the GCL holds to
  // round-off in every component). Issue-5 acceptance: drift <= 1e-12 after 100 steps of arbitrary rigid
  // motion of the component meshes, no orphans at any step; the overset mass conservation error of a
  // uniform field is round-off (asserted 1e-12). Production setting: the inner iterations stop at the
  // absolute floor 1e-13, which a uniform stream meets from its initial guess.
  int inner = 0;
  double conservation = 0.0;
  const double drift = run_moving_overset(options(0.005, 100), &inner, &conservation);
  std::printf("[ drift ] floor 1e-13: max drift over 100 steps %.3e, inner iterations %d, max |conservation error| %.3e\n",
              drift, inner, conservation);
  EXPECT_LE(drift, 1e-12);
  EXPECT_LE(conservation, 1e-12);
}

// Study (126 s wall at load 9, too slow for ctest); run:
//   build-<you>/tests/fullorder_unsteady_simulation_test --gtest_also_run_disabled_tests --gtest_filter='*Forced*'
TEST(UnsteadySimulation, DISABLED_UniformStreamStaysUniformWithForcedInnerIterationsOnMovingOversetGrids) {
  // The same motion with the floor off: 2 Newton-Krylov inner iterations run every step on the round-off
  // residual (receptors re-interpolated in every iteration). Reference: the free stream; drift <= 1e-12.
  fo::UnsteadyOptions o = options(0.005, 100);
  o.dual_time.inner_residual_floor = 0.0;
  o.dual_time.inner.max_iterations = 2;
  o.dual_time.inner.residual_drop_orders = 20.0;  // never reached: exactly 2 iterations per step
  o.dual_time.inner.gmres_max_iterations = 5;     // round-off right-hand sides
  int inner = 0;
  double conservation = 0.0;
  const double drift = run_moving_overset(o, &inner, &conservation);
  std::printf("[ drift ] 2 forced inner iterations: max drift over 100 steps %.3e, inner iterations %d, "
              "max |conservation error| %.3e\n",
              drift, inner, conservation);
  EXPECT_EQ(inner, 200);
  EXPECT_LE(drift, 1e-12);
  EXPECT_LE(conservation, 1e-12);
}

TEST(UnsteadySimulation, SpringDamperFreeRollFollowsTheExactSolution) {
  // Reference: I phi'' + c phi' + k phi = 0, phi(0) = 5 deg, p(0) = 0 (aerodynamic moment switched off),
  // phi = phi0 e^{-z w t} (cos(wd t) + z w / wd sin(wd t)). Inertia of seed 002 Table 1; w = 2 pi 2 Hz,
  // z = 0.05, 100 steps per period: BDF2's phase error (w dt)^2 w t / 3 ~ 1.1e-2 rad after 2 periods
  // bounds |phi - exact| / phi0 by ~1.5e-2 (asserted 2e-2). Energy: the friction loss of each cycle equals
  // the exact c int p^2 dt within 2 %, and the account's balance over a cycle (zero for the exact solution)
  // is the scheme's O((w dt)^2) error: below 2 (w dt)^2 of the mechanical energy at the cycle's start.
  const fo::Gas gas;
  const fo::FlowVector w = free_stream(gas);
  const double inertia = 0.04396848, omega = 2 * kPi * 2.0, zeta = 0.05, phi0 = 5.0 * kDeg;
  fo::MotionNodeSpec node;
  node.name = "wing";
  node.axis_direction = {-1.0, 0.0, 0.0};
  node.law.kind = fo::MotionLawKind::free_roll;
  node.law.theta0 = phi0;
  node.law.free_roll.inertia = inertia;
  node.law.free_roll.spring_stiffness = inertia * omega * omega;
  node.law.free_roll.viscous_friction = 2 * zeta * inertia * omega;
  node.law.free_roll.coupling = "loose";
  std::vector<fo::UnsteadyComponent> comps;
  comps.push_back({"mesh", box(3, {-1, -1, -1}, {1, 1, 1}), "wing"});
  const double period = 2 * kPi / omega, dt = period / 100;
  fo::UnsteadyOptions o = options(dt, 200);
  o.aerodynamic_moment = false;
  fo::UnsteadySimulation sim(std::move(comps), box_boundaries("mesh", fo::BoundaryKind::farfield),
                             fo::MotionTree({node}), gas, w, fo::SpatialOptions{}, o);
  const double wd = omega * std::sqrt(1 - zeta * zeta);
  auto exact = [&](double t) {
    return phi0 * std::exp(-zeta * omega * t) * (std::cos(wd * t) + zeta * omega / wd * std::sin(wd * t));
  };
  auto exact_rate = [&](double t) { return -phi0 * omega * omega / wd * std::exp(-zeta * omega * t) * std::sin(wd * t); };
  double worst = 0.0;
  std::vector<fo::EnergyAccount> at_cycle{sim.free_roll(0)->energy()};
  while (!sim.finished()) {
    const fo::StepRecord r = sim.step();
    worst = std::max(worst, std::abs(r.phi - exact(r.time)) / phi0);
    if (r.step % 100 == 0) at_cycle.push_back(sim.free_roll(0)->energy());
  }
  EXPECT_LE(worst, 2e-2);
  ASSERT_EQ(at_cycle.size(), 3u);
  for (std::size_t k = 1; k < at_cycle.size(); ++k) {
    // exact loss over the cycle: c int p^2 dt (Simpson, 2000 intervals)
    const double t0 = (k - 1) * period, t1 = k * period;
    double loss = 0.0;
    const int n = 2000;
    for (int i = 0; i <= n; ++i) {
      const double t = t0 + (t1 - t0) * i / n, p = exact_rate(t);
      loss += (i == 0 || i == n ? 1 : (i % 2 ? 4 : 2)) * p * p;
    }
    loss *= node.law.free_roll.viscous_friction * (t1 - t0) / (3 * n);
    const fo::EnergyAccount cycle = at_cycle[k].minus(at_cycle[k - 1]);
    const double energy = at_cycle[k - 1].kinetic + at_cycle[k - 1].spring;
    const double balance = at_cycle[k].balance_since(at_cycle[k - 1]);
    std::printf("cycle %zu: mechanical energy at start %.6e J, friction loss %.6e J (exact %.6e, %+.3f %%), "
                "balance %.3e J (%.3f %% of the energy); max |phi - exact| / phi0 = %.3e\n",
                k, energy, cycle.friction_loss, loss, 100 * (cycle.friction_loss / loss - 1), balance,
                100 * balance / energy, worst);
    EXPECT_NEAR(cycle.friction_loss, loss, 0.02 * loss) << "cycle " << k;
    EXPECT_LE(std::abs(balance), 2 * std::pow(omega * dt, 2) * energy) << "cycle " << k;
  }
}

namespace {

// A 3 x 0.6 x 1 m channel with a bump on the lower wall (walls lower/upper, far field at the ends, symmetry
// sides) rolling freely on a spring about the x axis through its centre: a flow with a rolling moment.
std::unique_ptr<fo::UnsteadySimulation> channel_run(int steps) {
  fo::BlockMeshSpec s;
  s.ni = 12;
  s.nj = 2;
  s.nk = 4;
  s.patch_names = {"inlet", "outlet", "side_minus", "side_plus", "lower", "upper"};
  s.map = [](double x, double y, double z) {
    const double xs = 3.0 * x - 1.0;
    const double bump = xs > 0 && xs < 1 ? 0.1 * std::pow(std::sin(kPi * xs), 2) * (1.0 + y) : 0.0;
    return Vec3{3.0 * x, -0.3 + 0.6 * y, -0.5 + bump + (1.0 - bump) * z};
  };
  std::vector<fo::UnsteadyComponent> comps;
  comps.push_back({"mesh", fo::block_mesh(s), "wing"});
  std::vector<fo::PatchBoundary> b = {{fo::CompositeMesh::patch_name("mesh", "inlet")}, {fo::CompositeMesh::patch_name("mesh", "outlet")}, {fo::CompositeMesh::patch_name("mesh", "side_minus"), fo::BoundaryKind::symmetry},
                                      {fo::CompositeMesh::patch_name("mesh", "side_plus"), fo::BoundaryKind::symmetry}, {fo::CompositeMesh::patch_name("mesh", "lower"), fo::BoundaryKind::slip_wall},
                                      {fo::CompositeMesh::patch_name("mesh", "upper"), fo::BoundaryKind::slip_wall}};
  fo::MotionNodeSpec node;
  node.name = "wing";
  node.axis_direction = {-1.0, 0.0, 0.0};
  node.axis_origin = {1.5, 0.0, 0.0};
  node.law.kind = fo::MotionLawKind::free_roll;
  node.law.theta0 = 2.0 * kDeg;
  node.law.free_roll.inertia = 0.5;
  node.law.free_roll.spring_stiffness = 50.0;
  node.law.free_roll.coupling = "strong";
  node.law.free_roll.subiteration_tolerance = 1e-9;
  node.law.free_roll.max_subiterations = 4;
  const fo::Gas gas;
  fo::UnsteadyOptions o = options(0.01, steps);
  o.dual_time.inner.max_iterations = 6;
  o.reference.area = 3.0;
  o.reference.span = 0.6;
  o.reference.chord = 3.0;
  const fo::Vec3 e = fo::free_stream_direction(5.0 * kDeg, 0.0);
  const double rho = 1.2, p = 1e5, V = 0.4 * std::sqrt(1.4 * p / rho);
  return std::make_unique<fo::UnsteadySimulation>(std::move(comps), b, fo::MotionTree({node}), gas,
                                                  fo::FlowVector{rho, V * e[0], V * e[1], V * e[2], p}, fo::SpatialOptions{}, o);
}

}  // namespace

TEST(UnsteadySimulation, ResumedRunEqualsTheUninterruptedOne) {
  // Reference: the uninterrupted run itself (bit for bit).
  auto full = channel_run(6);
  std::vector<fo::StepRecord> a;
  while (!full->finished()) a.push_back(full->step());
  EXPECT_GT(std::abs(a.back().roll_moment), 0.0);  // the channel walls load the rig

  auto first = channel_run(6);
  std::vector<fo::StepRecord> b;
  for (int k = 0; k < 3; ++k) b.push_back(first->step());
  const std::filesystem::path path = std::filesystem::temp_directory_path() / "wingrock_unsteady_checkpoint_test.h5";
  fo::write_unsteady_checkpoint(path, {first->state(), "case", "fingerprint"});
  const fo::UnsteadyCheckpoint back = fo::read_unsteady_checkpoint(path);
  std::filesystem::remove(path);
  EXPECT_EQ(back.resolved_case, "case");
  EXPECT_EQ(back.mesh_fingerprint, "fingerprint");
  auto resumed = channel_run(6);
  resumed->restore(back.state);
  EXPECT_EQ(resumed->steps_done(), 3);
  while (!resumed->finished()) b.push_back(resumed->step());
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t k = 0; k < a.size(); ++k) {
    EXPECT_EQ(a[k].phi, b[k].phi) << "step " << k + 1;
    EXPECT_EQ(a[k].p, b[k].p) << "step " << k + 1;
    EXPECT_EQ(a[k].Cl, b[k].Cl) << "step " << k + 1;
    EXPECT_EQ(a[k].CL, b[k].CL) << "step " << k + 1;
    EXPECT_EQ(a[k].inner_iterations, b[k].inner_iterations) << "step " << k + 1;
  }
  const auto ua = full->solution(), ub = resumed->solution();
  ASSERT_EQ(ua.size(), ub.size());
  for (std::size_t c = 0; c < ua.size(); ++c) EXPECT_EQ(ua[c], ub[c]) << "cell " << c;
}
