#pragma once
// `wingrock solve CASE --assembly-only N`: the overset assembly of an unsteady overset case at N positions
// over one cycle of its motion, without solving the flow — the check "zero orphans on every shipped case
// over a full oscillation cycle" (issue 5), cheap enough to run on every example (~0.2 s per position on
// 250k cells).
//
// The composite is built exactly as `wingrock solve` builds it (build_unsteady_components,
// resolve_boundaries on the composite patch names, the case's [overset] options, one OversetAssembly over
// the CompositeMesh); each position places the components by the motion tree's transforms and calls
// assemble(), as a time step does after the grid moved.
//
// One cycle of the motion, per motion node, at positions k = 0 .. N-1:
//   fourier        t = (k / N) / f                  one period of the fundamental frequency
//   constant_rate  t = (k / N) 2 pi / |rate|         one revolution (conical rotation)
//   ramp           t = k / (N - 1) * T_ramp          from theta0 to theta_end, both ends included
//   polynomial     t = k / (N - 1) * T               T = hold_after, or the run's duration when not held
//   free_roll      theta = m + A sin(2 pi k / N)     the rig's cycle is not known before the run: between
//                  the stops (m, A their middle and half range) when both are set, else m = 0 and
//                  A = max(free_roll_amplitude, |theta0|) (default 45 deg: seed 002's limit cycles
//                  reach ~40 deg)
//   fixed          theta0
// Each node's angle comes from its own law at its own time, so a flap deflecting in 50 ms and a wing
// rolling through its cycle are both swept through their whole range in the same N positions. The
// placements are the tree's transforms with every node held at that angle (the same composition
// parent * Rot(axis, theta) * pose that the time-accurate run uses).

#include <numbers>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "wingrock/fullorder/overset_assembly.hpp"

namespace wingrock::cli {

struct SolveCase;

struct AssemblyCycleOptions {
  int positions = 24;                     // N, >= 2
  double free_roll_amplitude = std::numbers::pi / 4;  // rad (45 deg), free_roll nodes without stops; > 0
  std::string validate() const;           // empty when valid; names the option and the constraint
};

struct AssemblyPosition {
  int index = 0;                 // k
  std::vector<double> theta;     // rad, per motion node (MotionTree order)
  fullorder::OversetStatistics statistics;
};

struct AssemblyCycle {
  std::vector<std::string> components;  // composite order
  std::vector<std::string> nodes;       // motion nodes, tree order
  std::vector<std::string> laws;        // per node (to_string(MotionLawKind))
  fullorder::Index cells = 0;
  double setup_seconds = 0.0;           // meshes, composite, kd-trees
  std::vector<AssemblyPosition> positions;
  fullorder::Index max_orphans() const;
  fullorder::Index max_fringe_defects() const;
  double min_donor_quality() const;
};

// The sweep for an unsteady overset case (c as load_solve_case gives it; its boundaries are resolved
// here). Throws UsageError when the case is not an unsteady overset case or the options are invalid,
// naming the key; UsageError from the mesh and motion builders; OversetError (component outside the
// background) as the solve reports it.
AssemblyCycle assembly_cycle(SolveCase& c, const AssemblyCycleOptions& options = {});

// A table: one line per position (angles in degrees, receptors, holes, orphans, min donor quality,
// fringe defects, assembly ms) and a verdict line.
std::string format_assembly_cycle(const AssemblyCycle& cycle);
nlohmann::json assembly_cycle_json(const AssemblyCycle& cycle);

}  // namespace wingrock::cli
