#pragma once
// wingrock derivatives CAMPAIGN.h5 [--json FILE] [--out DIR]
// In-phase and out-of-phase roll derivatives of every forced record (seed 002 eqs. 7-9) with standard
// errors, static-curve equilibria and slopes of every static sweep, rotary slopes; table on stdout,
// JSON and plots on request (docs/commands/derivatives.md).

#include <string>

#include <CLI/CLI.hpp>

#include "wingrock/command_context.hpp"

namespace wingrock::cli {

struct DerivativesSettings {
  std::string campaign;
  std::string json;
  std::string out;                // folder for derivatives.json, CSV tables and plots (optional)
  int harmonics = 1;              // harmonics fitted besides the mean (>= 1)
  double transient_periods = -1;  // whole periods dropped at the start; < 0 = automatic
  bool plots = true;
};

CLI::App* add_derivatives_command(CLI::App& app, DerivativesSettings& settings);
int run_derivatives(const DerivativesSettings& settings, const CommandContext& context);

}  // namespace wingrock::cli
