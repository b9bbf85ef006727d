#pragma once
// wingrock solve CASE.toml [--out DIR] [--json FILE] [--resume] | --list-options
// Steady flow solution of a case file (docs/case-file.md, docs/commands/solve.md): mesh -> FlowResidual
// (+ turbulence model) -> implicit pseudo-time stepping, with progress on stderr (iteration, residual,
// orders dropped, CFL, iterations/s, estimated time left; --quiet silences it). Writes into the output
// folder: case.toml (the resolved case), history.csv (residual per iteration), checkpoint.h5 (every
// output.checkpoint_interval iterations and at the end; --resume continues from it and refuses one of
// another case or mesh), surface.csv, solution.cgns and summary.json, every one carrying the resolved case.
// A case with time.steps is unsteady (moving / overset grids, dual time, free roll): run_unsteady_solve of
// unsteady_run.hpp, with its own outputs (per-step history, campaign record, snapshots).
// Exit codes: 0 solved (converged or max_iterations reached; the JSON says which), 1 diverged or
// interrupted (the last good state is written, the message says where), 2 bad input.

#include <string>

#include <CLI/CLI.hpp>

#include "wingrock/command_context.hpp"

namespace wingrock::cli {

struct SolveSettings {
  std::string case_file;
  std::string out;   // overrides output.directory
  std::string json;  // optional copy of summary.json
  bool resume = false;
  bool list_options = false;  // print docs/case-file.md and exit
  int assembly_only = 0;      // > 0: overset assembly at this many positions over a motion cycle, no flow (overset_cycle.hpp)
};

CLI::App* add_solve_command(CLI::App& app, SolveSettings& settings);
int run_solve(const SolveSettings& settings, const CommandContext& context);

}  // namespace wingrock::cli
