#pragma once
// wingrock derivatives CAMPAIGN.h5 [--json FILE] [--out DIR] [--harmonics K] [--transient-periods N]
//   [--errors newey_west|white] [--static-degree D] [--static-odd] [--no-plots]
// In-phase and out-of-phase roll derivatives of every forced record (seed 002 eqs. 7-9) with standard
// errors, static-curve equilibria and slopes per alpha and the pitchfork across alpha, rotary slopes;
// table on stdout, JSON and an output folder (CSV tables, plots) on request
// (docs/commands/derivatives.md).

#include <string>

#include <CLI/CLI.hpp>

#include "wingrock/command_context.hpp"

namespace wingrock::cli {

struct DerivativesSettings {
  std::string campaign;
  std::string json;
  std::string out;                // folder for derivatives.json, CSV tables and plots (optional)
  int harmonics = 1;              // harmonics fitted besides the mean (>= 1)
  double transient_periods = -1;  // whole periods dropped at the start (an integer); < 0 = automatic
  std::string errors = "newey_west";  // residual model of the Fourier standard errors: newey_west | white
  int static_degree = -1;         // polynomial degree of static curves; < 0 = selected by BIC (up to 7)
  bool static_odd = false;        // static curves odd in phi (only odd powers)
  bool plots = true;
};

CLI::App* add_derivatives_command(CLI::App& app, DerivativesSettings& settings);
int run_derivatives(const DerivativesSettings& settings, const CommandContext& context);

}  // namespace wingrock::cli
