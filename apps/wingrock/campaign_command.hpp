#pragma once
// wingrock campaign CAMPAIGN.toml [--out DIR] [--json FILE] | --list-options
// Runs every case of a campaign file (docs/commands/campaign.md) into one campaign store, skipping
// complete cases and resuming interrupted ones; `mpirun -np N wingrock campaign ...` (or srun) spreads the
// cases over the ranks, threads inside each case. Exit codes: 0 all cases complete, 1 some case failed or
// the run was interrupted (the store holds the complete ones), 2 bad input.

#include <string>

#include <CLI/CLI.hpp>

#include "wingrock/command_context.hpp"

namespace wingrock::cli {

struct CampaignSettings {
  std::string campaign_file;
  std::string out;   // overrides campaign.directory
  std::string json;  // summary
  bool list_options = false;
};

CLI::App* add_campaign_command(CLI::App& app, CampaignSettings& settings);
int run_campaign_command(const CampaignSettings& settings, const CommandContext& context);

}  // namespace wingrock::cli
