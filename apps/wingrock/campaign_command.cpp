#include "wingrock/campaign_command.hpp"

#include <algorithm>
#include <cstdlib>
#include <filesystem>

#include <nlohmann/json.hpp>
#ifdef _OPENMP
#include <omp.h>
#endif

#include "wingrock/adaptive_campaign.hpp"
#include "wingrock/campaign_plan.hpp"
#include "wingrock/campaign_runner.hpp"
#include "wingrock/mpi_session.hpp"
#include "wingrock/output_files.hpp"

namespace wingrock::cli {

namespace fs = std::filesystem;
using nlohmann::json;

CLI::App* add_campaign_command(CLI::App& app, CampaignSettings& s) {
  CLI::App* cmd = app.add_subcommand(
      "campaign", "Run the CFD cases of a campaign file into one campaign store (resumable; MPI ranks share the cases)");
  cmd->add_option("CAMPAIGN", s.campaign_file, "campaign file (TOML, docs/commands/campaign.md)");
  cmd->add_option("--out", s.out, "output folder (overrides campaign.directory)");
  cmd->add_option("--json", s.json, "write a summary (cases, completed, failed, store) to this file");
  cmd->add_flag("--list-options", s.list_options, "print the campaign-file reference and exit");
  return cmd;
}

int run_campaign_command(const CampaignSettings& s, const CommandContext& context) {
  if (s.list_options) {
    context.out << campaign_file_reference();
    return 0;
  }
  if (s.campaign_file.empty()) throw UsageError("campaign: the campaign file is required (or --list-options)");
  if (adaptive_requested(s.campaign_file)) return run_adaptive_campaign_command(s.campaign_file, s.out, s.json, context);
  const CampaignPlan plan = load_campaign(s.campaign_file);
  const fs::path dir = s.out.empty() ? plan.directory : fs::path(s.out);
  check_output_folder(dir, s.out.empty() ? "campaign.directory" : "--out");
  if (!s.json.empty()) check_output_file(s.json, "--json");

  MpiSession mpi;
#ifdef _OPENMP
  // Ranks on one node share its cores: threads per rank = cores / local ranks (unless OMP_NUM_THREADS says).
  if (mpi.local_size() > 1 && !std::getenv("OMP_NUM_THREADS"))
    omp_set_num_threads(std::max(1, omp_get_num_procs() / mpi.local_size()));
#endif
  const bool quiet = context.quiet;
  const CommandContext rank_context{context.out, context.err, quiet, context.command_line};
  if (!quiet && mpi.rank() == 0)
    context.err << "campaign: " << plan.cases.size() << " cases into " << dir.string()
                << (mpi.size() > 1 ? " over " + std::to_string(mpi.size()) + " ranks" : std::string()) << "\n";
  CampaignRunSummary summary;
  try {
    summary = run_campaign(plan, dir, solve_case_runner(rank_context), mpi, rank_context);
  } catch (const std::exception& e) {
    context.err << "wingrock: error: campaign stopped: " << e.what() << "\n";
    if (mpi.size() > 1) mpi.abort(1);
    return 1;
  }
  if (mpi.rank() == 0) {
    const int complete = summary.completed_before + summary.ran;
    context.out << "campaign: " << complete << "/" << summary.cases << " cases complete (" << summary.ran
                << " run now, " << summary.completed_before << " already done), " << summary.failed << " failed; store "
                << (dir / "campaign.h5").string() << "\n";
    for (const std::string& f : summary.failures) context.out << "  failed: " << f << "\n";
    if (!s.json.empty()) {
      json j{{"cases", summary.cases}, {"completed", complete}, {"ran", summary.ran},
             {"already_complete", summary.completed_before}, {"failed", summary.failed},
             {"store", (dir / "campaign.h5").string()}, {"ranks", mpi.size()}, {"command", "campaign"},
             {"wingrock_version", WINGROCK_VERSION}};
      write_text_atomically(s.json, j.dump(2) + "\n");
    }
  }
  return summary.failed > 0 ? 1 : 0;
}

}  // namespace wingrock::cli
