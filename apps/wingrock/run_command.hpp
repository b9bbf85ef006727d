#pragma once
// wingrock run PIPELINE.toml [--json FILE] [--force] | --list-options
// The pipeline (docs/commands/run.md, docs/pipeline-design.md): campaign store -> derivatives ->
// identification (with covariance) -> bifurcation vs alpha with Hopf alpha +- sigma and cycle amplitude
// +- sigma (linearised covariance propagation, pipeline_uncertainty.hpp) -> ROM free-to-roll predictions
// and basins -> cross-check table (ROM vs the store's free records vs cited reference data) -> one static
// report.html (figures as PNG data URIs). Every stage writes REPORT_DIR/stages/<stage>/ and, last, its
// fingerprint.txt: FNV-1a 64 of the stage name, the wingrock version, the stage's options and its input
// fingerprint (the store's bytes for the first stage, the previous stage's fingerprint after). A stage whose
// fingerprint.txt matches is skipped ("cached"). Exit codes: 0 done, 1 a stage failed, 2 bad input.

#include <string>

#include <CLI/CLI.hpp>

#include "wingrock/command_context.hpp"

namespace wingrock::cli {

struct RunSettings {
  std::string pipeline_file;
  std::string json;           // headline numbers (also REPORT_DIR/summary.json)
  std::string campaign;       // --campaign: run this campaign first and read its store (replaces input.*)
  bool force = false;         // rerun every stage
  bool list_options = false;  // print the pipeline-file reference (Markdown) and exit
};

CLI::App* add_run_command(CLI::App& app, RunSettings& settings);
int run_run(const RunSettings& settings, const CommandContext& context);

}  // namespace wingrock::cli
