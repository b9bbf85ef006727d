#pragma once
// wingrock import MANIFEST.toml --out CAMPAIGN.h5 [--json FILE]
// Reads the CSV files a TOML manifest describes into one campaign store (docs/campaign-format.md),
// written atomically: on any error nothing is written and the exit code is 2.

#include <string>

#include <CLI/CLI.hpp>

#include "wingrock/command_context.hpp"

namespace wingrock::cli {

struct ImportSettings {
  std::string manifest;
  std::string out;   // campaign file (.h5)
  std::string json;  // optional summary: records imported with kind, alpha, samples
};

CLI::App* add_import_command(CLI::App& app, ImportSettings& settings);
int run_import(const ImportSettings& settings, const CommandContext& context);

}  // namespace wingrock::cli
