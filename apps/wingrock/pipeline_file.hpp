#pragma once
// The pipeline file of `wingrock run PIPELINE.toml` (docs/pipeline-file.md, generated from this table):
// every option declared once (key, type, default, unit, help, constraint) in pipeline_options(); loading
// gives FILE:LINE errors with did-you-mean (option_table.hpp), and the resolved TOML is stored in every
// stage output and in the report. Angles in deg, times in s.

#include <string>
#include <vector>

#include "wingrock/option_table.hpp"

namespace wingrock::cli {

const OptionTable& pipeline_options();
// The Markdown reference (wingrock run --list-options), section intros included.
std::string pipeline_options_markdown();

struct PipelineSettings {
  std::string source;            // the pipeline file (for messages)
  std::string resolved_toml;     // every option with its value
  std::string store;             // input.store, resolved against the pipeline file's folder
  std::string campaign;          // input.campaign (a campaign file run first), resolved likewise; or empty
  std::string family = "lag";    // identify.family
  bool fit_free = false;         // identify.fit_free_records: fit the store's free releases too
  double from_deg = 15.0, to_deg = 35.0;  // bifurcate.from / bifurcate.to
  double amplitude_alpha_deg = 30.0;      // bifurcate.amplitude_alpha: cycle amplitude +- sigma there
  bool cycles = true;                     // bifurcate.cycles
  double fd_relative_step = 1e-3;         // uncertainty.fd_relative_step
  int monte_carlo = 0;                    // uncertainty.monte_carlo samples (0 = none)
  unsigned seed = 1;                      // uncertainty.seed
  std::vector<double> predict_alpha_deg, predict_phi0_deg;  // predict.alpha / predict.phi0 (paired)
  double predict_duration = 60.0;         // s
  std::vector<double> basins_alpha_deg;   // basins.alpha
  int basins_grid = 9;                    // basins.grid: N x N releases
  double basins_phi0_max = 40.0;          // deg
  double basins_p0_max = 200.0;           // deg/s
  double basins_duration = 40.0;          // s
  std::string reference;                  // reference.file (optional, resolved); empty = none
  std::string report_dir;                 // report.dir, resolved
  bool plots = true;                      // report.plots
};

// Loads and validates a pipeline file; relative paths are taken from the file's folder. Throws
// OptionError (FILE:LINE ...) for a bad file, naming the key. A non-empty `campaign` (a path from the
// working directory: `wingrock run --campaign`) replaces the file's input.store / input.campaign by
// input.campaign = that file, in the settings and in the resolved pipeline stored with the results.
PipelineSettings load_pipeline_file(const std::string& path, const std::string& campaign = {});

}  // namespace wingrock::cli
