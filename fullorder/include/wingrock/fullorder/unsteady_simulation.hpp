#pragma once
// UnsteadySimulation: the orchestration of one time-accurate run of moving (overset) component grids —
// what `wingrock solve` runs for a case with a [time] table. It owns and wires the pieces:
//   composite mesh      the component meshes (near-body grid, background, flaps) merged into one Mesh
//                       (composite_mesh.hpp); one FlowResidual (+ turbulence model) on it;
//   motion tree         each component attached to a node (motion_tree.hpp); prescribed laws or free roll;
//   dual time stepping  BDF2 (BDF1 start) with GCL grid velocities (dual_time_solver.hpp, grid_motion.hpp);
//   overset assembly    re-assembled after every grid motion (overset_assembly.hpp), its wall time measured
//                       as a fraction of the physical step, receptors as the inner solver's constraint;
//   forces              per step on the wall patches (forces.hpp), moments about the recorded node's axis
//                       origin, body axes of that node (rotated with it: Cl is about its roll axis);
//   coupling            free_roll nodes (free_roll.hpp) driven by the rolling moment about their axis of
//                       the walls of their subtree: loose = predict, one flow solve, one correction;
//                       strong = flow solve + correction repeated (the flow step re-run from the saved
//                       levels) until the angle change is below the node's subiteration_tolerance.
//
// One step n -> n+1 (dt constant):
//   1. every free node predicts theta^{n+1} (FreeRoll::predict) and the motion tree takes the guess;
//   2. the dual-time step moves the grid to the motion tree's placement at t^{n+1}, sets the GCL grid
//      velocities, re-assembles the overset roles (after-motion hook: composite placed, assemble(),
//      revived cells initialised in U^n and U^{n-1}, constraint replaced) and solves the inner problem;
//   3. the residual is evaluated at U^{n+1}: forces, moments, the global overset conservation error;
//   4. free nodes correct with the moment (strong: back to 2 from the saved levels until converged),
//      then commit.
// A single component with no motion is a plain time-accurate run on a fixed grid.
//
// Axes and signs (docs/conventions.md): mesh/background axes x downstream, y starboard, z up; the rig's
// roll axis is body x = mesh -x, so a roll node has axis_direction (-1, 0, 0) and theta > 0 is right wing
// down; Cl = L / (q S b) positive right wing down. Units SI, angles in radians.
//
// Restart: state() holds U^n, the turbulence state, the dual-time levels (DualTimeState) and every free
// node's FreeRoll::state(); a simulation built from the same inputs and restore()d continues bit for bit
// as the uninterrupted run (the overset assembly is recomputed from the placement, which is deterministic).
// write/read_unsteady_checkpoint store it in HDF5 (docs/file-formats.md, "Unsteady checkpoint"), written
// atomically.

#include <cstdint>
#include <filesystem>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "wingrock/fullorder/cgns_io.hpp"
#include "wingrock/fullorder/composite_mesh.hpp"
#include "wingrock/fullorder/dual_time_solver.hpp"
#include "wingrock/fullorder/flow_residual.hpp"
#include "wingrock/fullorder/forces.hpp"
#include "wingrock/fullorder/free_roll.hpp"
#include "wingrock/fullorder/gas.hpp"
#include "wingrock/fullorder/motion_tree.hpp"
#include "wingrock/fullorder/overset_assembly.hpp"
#include "wingrock/fullorder/turbulence_model.hpp"

namespace wingrock::fullorder {

struct UnsteadyComponent {
  std::string name;         // composite component name (patches become "<name>:<patch>")
  Mesh mesh;                // in the component's reference frame
  std::string motion_node;  // node of the motion tree; "" = fixed in the background frame
};

struct UnsteadyOptions {
  DualTimeOptions dual_time;  // dt (s), BDF order, inner iterations / drop
  int steps = 1;              // physical steps of the run, >= 1 (counted from t = 0, also after a restart)
  OversetOptions overset;     // used when there is more than one component
  // Coefficients: S, b, c and the flow angles; moment_center is ignored (moments are taken about the
  // recorded node's axis origin, moving with it; about the background origin when there is no node).
  ForceReference reference;
  // Node whose angle, rate and body axes the records use ("" = the first free node, else the first node
  // with a component attached, else none: phi = p = 0, body axes of the mesh).
  std::string record_node;
  // Verification only: false = free nodes feel no aerodynamic moment (their spring, damper and external
  // moment alone drive them, the flow still moves with them), so the coupled run has an exact solution.
  bool aerodynamic_moment = true;
  std::string turbulence_model;      // "" = Euler / laminar; else make_turbulence_model's name
  TurbulenceOptions turbulence;
  std::string validate() const;      // empty when valid; else names the option and the constraint
};

// One physical step, as `wingrock solve` writes it (history CSV, campaign record).
struct StepRecord {
  int step = 0;          // n + 1
  double time = 0.0;     // t^{n+1}, s
  double phi = 0.0;      // rad, the recorded node's angle at t^{n+1}
  double p = 0.0;        // rad/s, its rate
  double Cl = 0.0, CL = 0.0, CD = 0.0, CY = 0.0, Cm = 0.0, Cn = 0.0;  // Cl, Cm, Cn body axes; CL, CD, CY wind
  double roll_moment = 0.0;      // N m, aerodynamic moment about the recorded node's axis
  int inner_iterations = 0;      // summed over the coupling sub-iterations
  double inner_drop_orders = 0.0;   // of the last inner solve
  bool inner_converged = false;
  int coupling_iterations = 0;   // flow solves of this step (1 for loose coupling or no free node)
  double coupling_change = 0.0;  // rad, last |change of theta^{n+1}| of the correction (0 without free nodes)
  Index receptor_cells = 0, hole_cells = 0, orphan_cells = 0;
  double assembly_seconds = 0.0;  // overset assembly wall time of this step (all sub-iterations)
  double step_seconds = 0.0;      // wall time of the whole step
  double conservation_error = 0.0;  // overset mass conservation error (overset_conservation_error), 0 single grid
  double max_gcl_defect = 0.0;      // 1/s, from the dual-time step
};

// Everything a resumed run needs besides the inputs (see the header comment).
struct UnsteadySimulationState {
  std::vector<FlowVector> u;             // U^n, conservative per composite cell
  std::vector<double> turbulence;        // the model's state at t^n (empty when laminar)
  DualTimeState dual_time;
  std::vector<std::vector<double>> free_roll;  // FreeRoll::state() per free node (MotionTree::free_dofs order)
  // The composite's placement of x^n (with loose coupling the grid stays at the predicted angle, so this
  // is not the motion tree's committed state); the overset roles of t^n are re-assembled from it.
  std::vector<RigidTransform> placements;
};

class UnsteadySimulation {
 public:
  // `boundaries`: one condition per patch of the composite mesh, by the composite's patch names
  // ("<component>:<patch>"); the outer boundary of a near-body component is BoundaryKind::overset.
  // Throws std::invalid_argument naming the option / component / node for invalid options, a component
  // attached to an unknown node, or boundaries that do not match the patches; MotionError from the
  // tree; OversetError from the first assembly (e.g. a component outside the background).
  UnsteadySimulation(std::vector<UnsteadyComponent> components, std::vector<PatchBoundary> boundaries, MotionTree motion,
                     const Gas& gas, const FlowVector& free_stream_primitive, const SpatialOptions& spatial,
                     const UnsteadyOptions& options);
  ~UnsteadySimulation();
  UnsteadySimulation(const UnsteadySimulation&) = delete;
  UnsteadySimulation& operator=(const UnsteadySimulation&) = delete;

  // One physical step; `inner_progress` sees every inner iteration (false stops that inner run). Throws
  // std::runtime_error when the inner solve diverges (the state stays at t^n: state() is the last good one).
  StepRecord step(const std::function<bool(const IterationReport&)>& inner_progress = {});
  int steps_done() const;
  double time() const;
  bool finished() const { return steps_done() >= options_.steps; }

  UnsteadySimulationState state() const;
  void restore(const UnsteadySimulationState& state);  // throws std::invalid_argument on size mismatches

  const CompositeMesh& composite() const { return *composite_; }
  const Mesh& mesh() const { return *flow_mesh_; }              // the flow's mesh at t^n
  const FlowResidual& residual() const { return *residual_; }   // its primitive() is of the last evaluation
  std::span<const FlowVector> solution() const { return u_; }   // U^n
  const TurbulenceModel* turbulence() const { return turbulence_.get(); }
  const MotionTree& motion() const { return motion_; }
  const OversetAssembly* overset() const { return assembly_.get(); }  // nullptr for a single component
  // The free-roll integrator of a free node (index into motion()); nullptr when the node is not free.
  const FreeRoll* free_roll(std::size_t node) const;
  long record_node() const { return record_node_; }             // -1 = none
  const std::vector<std::size_t>& wall_patches() const { return walls_; }
  // Forces on all walls at the last evaluation (reference as options.reference, moments about the
  // recorded node's axis origin at time()).
  ForceReport forces() const;
  // Cell fields for a CGNS snapshot: the flow variables (flow_cell_fields) and, overset, the assembly's
  // debug fields (OversetRole ...).
  std::vector<CellField> snapshot_fields() const;
  const UnsteadyOptions& options() const { return options_; }

 private:
  void evaluate_at_solution();
  std::vector<RigidTransform> component_placements(double t) const;  // per component, from the motion tree
  double free_moment(std::size_t free_index) const;  // N m about the free node's axis, its subtree's walls

  UnsteadyOptions options_;
  Gas gas_;
  MotionTree motion_;
  std::vector<std::string> component_nodes_;
  std::vector<long> component_node_index_;  // per component, -1 = fixed
  std::unique_ptr<CompositeMesh> composite_;
  std::unique_ptr<Mesh> flow_mesh_;
  std::vector<PatchBoundary> boundaries_;
  std::unique_ptr<FlowResidual> residual_;
  std::unique_ptr<TurbulenceModel> turbulence_;
  std::unique_ptr<OversetAssembly> assembly_;
  std::unique_ptr<DualTimeSolver> dual_;
  std::vector<std::size_t> free_nodes_;
  std::vector<std::unique_ptr<FreeRoll>> free_rolls_;  // parallel to free_nodes_
  std::vector<std::vector<std::size_t>> free_walls_;    // wall patches of each free node's subtree
  std::vector<std::size_t> walls_;
  long record_node_ = -1;
  std::vector<FlowVector> u_;
  std::vector<FlowVector> r_;
  double assembly_seconds_ = 0.0;
};

// HDF5 checkpoint of an unsteady run (docs/file-formats.md "Unsteady checkpoint"): the state, the resolved
// case and the fingerprint of the composite mesh at its reference placement. Written atomically.
struct UnsteadyCheckpoint {
  UnsteadySimulationState state;
  std::string resolved_case;
  std::string mesh_fingerprint;  // mesh_fingerprint(composite.reference_mesh())
};
void write_unsteady_checkpoint(const std::filesystem::path& path, const UnsteadyCheckpoint& checkpoint);
// Throws CheckpointError (checkpoint.hpp) naming the file and what is missing or wrong.
UnsteadyCheckpoint read_unsteady_checkpoint(const std::filesystem::path& path);

}  // namespace wingrock::fullorder
