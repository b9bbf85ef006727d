#pragma once
// DualTimeSolver: time-accurate (U)RANS / Euler on a moving mesh by dual time stepping. Each physical step
// t^n -> t^{n+1} = t^n + dt
//   1. moves the mesh to node_positions(t^{n+1}) (Mesh::move_nodes, FlowResidual::update_geometry),
//   2. sets the grid velocities of the step (grid_motion.hpp: face normal speeds from swept volumes, so
//      the discrete GCL holds to round-off; boundary face velocities for moving walls),
//   3. calls the after-motion hook (overset re-assembly; it may change the constraint and fill newly
//      uncovered cells of U^n and U^{n-1}, which it receives mutably),
//   4. drives R*(U) = R(U) + a_c U_c - S_c to zero by the inner pseudo-time iterations (PseudoTimeSolver),
//        BDF2: a_c = 3 V_c^{n+1} / (2 dt),  S_c = (4 V_c^n U_c^n - V_c^{n-1} U_c^{n-1}) / (2 dt)
//        BDF1: a_c = V_c^{n+1} / dt,        S_c = V_c^n U_c^n / dt
//      (the first step of a BDF2 run is BDF1), until the inner residual drops by
//      inner.residual_drop_orders or inner.max_iterations are done,
//   5. shifts the time levels.
// The time step is constant (BDF2 coefficients for equal steps; a variable step is not supported).
// URANS: the turbulence model gets the same BDF term in its non-conservative form,
// V^{n+1} (3 nu - 4 nu^n + nu^{n-1}) / (2 dt) (TurbulenceModel::set_time_term).
//
// Restart: DualTimeState holds everything besides U^n (the caller's state vector) and the turbulence
// model's state() at t^n; a solver resumed from a saved state, U^n and model state continues bit for bit
// as the uninterrupted run.

#include <functional>
#include <span>
#include <string>
#include <vector>

#include "wingrock/fullorder/flow_residual.hpp"
#include "wingrock/fullorder/mesh.hpp"
#include "wingrock/fullorder/pseudo_time_solver.hpp"

namespace wingrock::fullorder {

class TurbulenceModel;

struct DualTimeOptions {
  double time_step = 0.0;  // dt, s (> 0), constant
  int order = 2;           // 1 = BDF1 (backward Euler), 2 = BDF2 (first step BDF1)
  // Inner iterations: stop at inner.residual_drop_orders (default here 3) or inner.max_iterations
  // (default here 40), whichever comes first; an inner run that ends without converging does not stop
  // the time stepping (the report says so), one that diverges does (std::runtime_error).
  PseudoTimeOptions inner = default_inner();
  // The inner iterations also stop when the scaled residual (IterationReport::residual, m^2) falls below
  // this absolute floor (0 = off): a step that starts at round-off, e.g. a uniform flow, needs no drop.
  // Laminar / Euler: a step whose initial guess U^n already meets the floor runs no inner iteration.
  double inner_residual_floor = 0.0;
  // URANS on a deforming mesh: recompute the wall distance every step (rigid motion keeps it).
  bool update_wall_distance = false;
  std::string validate() const;  // empty when valid; names the option and the constraint

  static PseudoTimeOptions default_inner() {
    PseudoTimeOptions o;
    o.residual_drop_orders = 3.0;
    o.max_iterations = 40;
    o.cfl_start = 50.0;
    return o;
  }
};

// Everything of a run at t^n besides U^n and the turbulence model's state at t^n (for checkpoints).
struct DualTimeState {
  int step = 0;                            // steps done (n)
  double time = 0.0;                       // t^n, s
  std::vector<Vec3> nodes;                 // x^n
  std::vector<Vec3> previous_nodes;        // x^{n-1} (empty at step 0)
  std::vector<double> volumes;             // V^n per cell, m^3
  std::vector<double> previous_volumes;    // V^{n-1} (empty at step 0)
  std::vector<FlowVector> previous;        // U^{n-1} conservative (empty at step 0)
  std::vector<double> previous_turbulence; // the model's state at t^{n-1} (empty at step 0 or laminar)
};

struct DualTimeStepReport {
  int step = 0;                    // the step just done (n + 1)
  double time = 0.0;               // t^{n+1}, s
  int order = 2;                   // BDF order used in this step
  int inner_iterations = 0;
  double inner_drop_orders = 0.0;  // log10(first / last) of the inner residual
  double inner_residual = 0.0;     // last inner residual (scaled, m^2)
  bool inner_converged = false;    // reached the drop or the floor
  std::string inner_stop_reason;   // PseudoTimeResult::stop_reason ("floor" when the floor stopped it)
  double max_gcl_defect = 0.0;     // max over cells of |gcl_defect| / V^{n+1}, 1/s (round-off)
  double wall_seconds = 0.0;       // wall time of the step
};

// Where the levels live when the after-motion hook runs: the mesh is at t^{n+1}, u is U^n (also the
// initial guess of U^{n+1}), previous is U^{n-1} (empty in a BDF1 step), turbulence / previous_turbulence
// the model's levels (empty when laminar). The hook may overwrite states of cells (newly uncovered
// overset cells) and call DualTimeSolver::set_constraint.
struct TimeLevels {
  int step = 0;          // the step being taken (n + 1)
  double time = 0.0;     // t^{n+1}
  std::span<FlowVector> u;
  std::span<FlowVector> previous;
  std::span<double> turbulence;
  std::span<double> previous_turbulence;
};

class DualTimeSolver {
 public:
  // Node positions of `mesh` at time t (s), one per node, same topology.
  using NodePositions = std::function<std::vector<Vec3>(double t)>;

  // `mesh` must be the mesh of `residual`; both must outlive the solver. Moves the mesh to
  // node_positions(start_time) (a fresh run at step 0). Throws std::invalid_argument for invalid options
  // or another mesh.
  DualTimeSolver(Mesh& mesh, FlowResidual& residual, NodePositions node_positions, const DualTimeOptions& options,
                 double start_time = 0.0);

  // Resumes from a saved state: moves the mesh to state.nodes and takes over the levels. The caller
  // restores U^n and the turbulence model's state. Throws std::invalid_argument for inconsistent sizes.
  void resume(DualTimeState state);

  void set_turbulence(TurbulenceModel* model);          // not owned; nullptr = laminar / Euler
  void set_constraint(CellConstraint constraint);       // passed to the inner PseudoTimeSolver
  void set_after_motion(std::function<void(TimeLevels&)> hook) { after_motion_ = std::move(hook); }

  // One physical step: u holds U^n on entry and U^{n+1} on return. `inner_progress` sees every inner
  // iteration (returning false stops the inner run, not the time stepping).
  DualTimeStepReport step(std::vector<FlowVector>& u,
                          const std::function<bool(const IterationReport&)>& inner_progress = {});

  const DualTimeState& state() const { return state_; }
  double time() const { return state_.time; }
  const DualTimeOptions& options() const { return options_; }
  PseudoTimeSolver& inner() { return inner_; }

 private:
  Mesh& mesh_;
  FlowResidual& residual_;
  NodePositions node_positions_;
  DualTimeOptions options_;
  PseudoTimeSolver inner_;
  TurbulenceModel* turbulence_ = nullptr;
  std::function<void(TimeLevels&)> after_motion_;
  DualTimeState state_;
  std::vector<double> time_diagonal_;     // a_c of the current step
  std::vector<FlowVector> time_source_;   // S_c of the current step
  void finish_step(const std::vector<FlowVector>& u_n, std::vector<double> turbulence_n, std::vector<Vec3> x_new,
                   std::span<const double> v_new);
  double scaled_unsteady_residual(const std::vector<FlowVector>& u);
};

}  // namespace wingrock::fullorder
