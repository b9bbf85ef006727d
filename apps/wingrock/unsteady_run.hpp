#pragma once
// `wingrock solve` for an unsteady case (time.steps given; docs/commands/solve.md, "Unsteady cases"):
// builds the UnsteadySimulation of the case, steps it with a progress line per step (step/steps, t, phi,
// Cl, inner iterations and drop, time left), and writes into the output folder
//   case.toml         the resolved case
//   history.csv       one row per physical step (StepRecord), the resolved case as a comment header
//   checkpoint.h5     every output.checkpoint_interval steps and at the end (atomic); --resume continues
//                     from it exactly (same case up to the step count and output keys, same meshes)
//   campaign.h5       (output.campaign) the run as one campaign record (datasets/campaign.hpp) of kind
//                     forced / free / rotary / static with columns t, phi, p, Cl, CL, CD, CY, Cm, Cn, the
//                     conditions (alpha, V, rho, Mach, Re, span, area, chord, inertia, I*) and the resolved
//                     case, rewritten with every checkpoint, so `wingrock derivatives` / `identify` read it
//   snapshots/step_NNNNNN.cgns   every output.snapshot_interval steps (flow + overset roles)
//   solution.cgns, summary.json  at the end; the JSON adds time_steps, overset{orphans, receptor_cells,
//                     hole_cells, assembly_fraction_of_step} and history.
// Ctrl-C (SIGINT/SIGTERM) and divergence stop with the last good state saved (exit 1).

#include <chrono>
#include <string>

#include "wingrock/command_context.hpp"
#include "wingrock/solve_case.hpp"
#include "wingrock/solve_command.hpp"

namespace wingrock::cli {

int run_unsteady_solve(const SolveSettings& settings, const CommandContext& context, SolveCase& c,
                       std::chrono::steady_clock::time_point start);

// Empty when a checkpoint's stored case equals this case up to the keys that may change on resume
// (step and iteration counts, output options); else the first difference (solve_command.cpp).
std::string case_difference(const SolveCase& c, const std::string& checkpoint_case);

}  // namespace wingrock::cli
