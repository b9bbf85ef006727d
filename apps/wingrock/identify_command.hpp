#pragma once
// wingrock identify CAMPAIGN.h5 --model lag|derivative|polynomial [--alpha DEG ...] [--holdout SPEC ...]
//                  --out MODEL.toml [--json FILE] [--plots DIR] [--terms NAME ...] [--loss NAME]
// Fits a rom/ model family to the campaign's records (equation error for derivative/polynomial, output
// error for lag: NLopt global search, then Ceres), with covariance, NRMSE, AIC/BIC and hold-out
// validation. The model file it writes runs directly in `wingrock bifurcate`; the fit report is embedded
// (docs/commands/identify.md).

#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "wingrock/command_context.hpp"

namespace wingrock::cli {

struct IdentifySettings {
  std::string campaign;
  std::string model;                // family: lag | derivative | polynomial
  std::vector<double> alpha_deg;    // restrict to these alpha (deg); empty = every alpha in the campaign
  std::vector<std::string> holdout; // hold-out specification(s), see identify.md
  std::string out;                  // model file (TOML), written atomically
  std::string json;
  std::string plots;                // folder for model-vs-data plots (optional)
  std::vector<std::string> terms;   // polynomial terms by parameter name (c_<i>_<j>[_absphi][_absphat]); empty = default
  std::string loss = "none";        // robust loss: none | huber | cauchy (| soft_l1 | arctan, equation error only)
  double loss_scale = 1e-3;         // Cl units, where the robust loss bends
};

CLI::App* add_identify_command(CLI::App& app, IdentifySettings& settings);
int run_identify(const IdentifySettings& settings, const CommandContext& context);

}  // namespace wingrock::cli
