#pragma once
// PseudoTimeSolver: implicit pseudo-time stepping to a steady state of the flow residual,
//   (V_c / dtau_c I + dR/dU) dU = -(R(U) - S),   dtau_c = CFL V_c / sum_f (|q| + c)|S|   (local steps),
// backward Euler solved inexactly by restarted GMRES preconditioned with block ILU(0) of the first-order
// Jacobian; the Krylov operator is either that first-order Jacobian (defect correction) or the exact
// Jacobian of the full residual applied matrix-free, dR/dU v ~ (R(U + eps v) - R(U)) / eps (Newton-Krylov:
// at large CFL, Newton's convergence); the CFL ramps up geometrically while the residual falls. An update that makes a state
// non-physical (negative density or pressure, NaN) or makes the residual blow up is rejected: the solver
// returns to the last good state, cuts the CFL and tries again; after max_backoffs cuts in a row it stops
// with that state and says why. S is an optional source (integrated over each cell), e.g. manufactured
// solutions. Two hooks serve the unsteady, overset solver, which wraps this one:
//   time term   dual time stepping drives R*(U) = R(U) + a_c U_c - S_c to zero, with a_c = 3 V_c / (2 dt)
//               for BDF2 (set_time_term) and S_c from the earlier time levels (set_source); a_c joins
//               V_c / dtau_c on the Jacobian diagonal and in the matrix-free operator;
//   constraint  cells whose state is set rather than solved for (overset receptors interpolated from
//               their donors, hole cells frozen): their residual is left out, a callback sets their states
//               before the first evaluation and after every update, and their rows of the linear system
//               are dU_r - sum_d w_rd dU_d = 0 when the constraint gives the linear map (implicit overset
//               coupling: the Krylov operator carries the interpolation, so one linear solve couples the
//               components; the ILU preconditioner keeps identity rows), else dU_r = 0 (explicit: the
//               coupling lags one iteration, and inner iterations converge at a Schwarz-like rate).

#include <cstdint>
#include <functional>
#include <span>
#include <string>
#include <vector>

#include "wingrock/fullorder/flow_residual.hpp"

namespace wingrock::fullorder {

class TurbulenceModel;

// Cells whose state is imposed (see the header comment). `apply(u, turbulence)` sets the states of the
// fixed cells in place (u conservative per cell; turbulence the model's state, cell-major, empty when
// laminar); it must not change the other cells and must leave every fixed cell physical.
struct CellConstraint {
  std::vector<std::uint8_t> fixed;  // one per cell: 1 = imposed, 0 = solved for
  std::function<void(std::span<FlowVector> u, std::span<double> turbulence)> apply;
  // Optional: the linearisation of apply() for the mean flow, CSR over fixed cells: cell rows[k] follows
  // sum_j weights[j] U_{cells[j]}, j in [offsets[k], offsets[k+1]). Fixed cells not listed (holes) are
  // frozen. Empty = explicit coupling.
  std::vector<Index> rows, offsets{0}, cells;
  std::vector<double> weights;
};

struct PseudoTimeOptions {
  double cfl_start = 5.0;
  double cfl_max = 1.0e4;
  double cfl_growth = 1.5;          // per accepted iteration with a falling residual
  double cfl_backoff = 0.2;         // CFL factor after a rejected update
  int max_backoffs = 8;             // rejected updates in a row before stopping
  int max_iterations = 1000;
  double residual_drop_orders = 8.0;  // convergence: log10(|R|_0 / |R|) reached (scaled residual, below)
  int gmres_restart = 30;
  int gmres_max_iterations = 30;
  double gmres_tolerance = 1e-2;    // relative (preconditioned) residual of each linear solve
  std::string krylov_operator = "matrix_free";  // "matrix_free" (Newton-Krylov) | "first_order"
  std::string validate() const;     // empty when valid
};

struct IterationReport {
  int iteration = 0;
  double residual = 0.0;     // L2 norm of all equations, each over its free-stream flux (rho c, rho c^2, rho c^3) in m^2
  double drop_orders = 0.0;  // log10(first / current)
  double cfl = 0.0;
  int linear_iterations = 0;
  bool rejected = false;     // this update was rejected and the CFL cut
  std::string reason;        // why it was rejected
  // With a turbulence model: its residual (TurbulenceModel::residual_norm) before this iteration's
  // turbulence step, its drop from the first, and its linear iterations. Convergence needs both drops.
  double turbulence_residual = 0.0;
  double turbulence_drop_orders = 0.0;
  int turbulence_linear_iterations = 0;
};

// Where an iteration starts: a fresh run (defaults) or a restart from a checkpoint. A resumed run that is
// given the state and the PseudoTimeState of an interrupted one continues exactly as the uninterrupted run.
struct PseudoTimeState {
  int iteration = 0;               // iterations done so far (max_iterations counts from the fresh start)
  double cfl = 0.0;                // 0 = options.cfl_start
  double reference_residual = 0.0; // the first iteration's residual; 0 = measure it from the starting state
  int backoffs = 0;                // rejected updates in a row
  double turbulence_reference_residual = 0.0;  // the first turbulence residual; 0 = measure it
  // (the turbulence model's own state, TurbulenceModel::state(), is saved and restored by the caller)
};

struct PseudoTimeResult {
  bool converged = false;
  std::string stop_reason;   // "converged", "max_iterations", "diverged: ...", "stopped by caller"
  int iterations = 0;
  double drop_orders = 0.0;
  std::vector<IterationReport> history;  // this call's iterations
  PseudoTimeState state;                 // where to resume from (after the last accepted state)
};

class PseudoTimeSolver {
 public:
  // `residual` must outlive the solver.
  PseudoTimeSolver(FlowResidual& residual, const PseudoTimeOptions& options);

  void set_source(std::vector<FlowVector> integrated_source);  // one per cell; empty = none
  // The physical-time coefficient a_c per cell, m^3/s (BDF2: 3 V_c / (2 dt)); empty = steady.
  void set_time_term(std::vector<double> diagonal);
  // Imposed cells (overset); an empty `fixed` removes the constraint. Throws std::invalid_argument for a
  // size other than one per cell or a missing callback.
  void set_constraint(CellConstraint constraint);
  // RANS: the turbulence model solved loosely coupled after each accepted mean-flow step (nullptr =
  // laminar / Euler). Not owned; must be built for the same FlowResidual and outlive the solver.
  // solve() first recomputes mu_t from the model's state at u, so a restart needs only u, the model's
  // state() and the PseudoTimeState.
  void set_turbulence(TurbulenceModel* model) { turbulence_ = model; }

  // Iterates from u (conservative per cell) in place; on a stop without convergence u holds the last good
  // state. `progress` is called after every iteration; returning false stops the run.
  // `start` resumes an interrupted run (u must be the state it saved with that PseudoTimeState).
  PseudoTimeResult solve(std::vector<FlowVector>& u,
                         const std::function<bool(const IterationReport&)>& progress = {},
                         const PseudoTimeState& start = {});

 private:
  FlowResidual& residual_;
  PseudoTimeOptions options_;
  std::vector<FlowVector> source_;
  std::vector<double> time_term_;
  CellConstraint constraint_;
  TurbulenceModel* turbulence_ = nullptr;
};

}  // namespace wingrock::fullorder
