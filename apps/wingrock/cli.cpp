#include "wingrock/cli.hpp"

#include <algorithm>
#include <exception>

#include <CLI/CLI.hpp>

#include "wingrock/basins_command.hpp"
#include "wingrock/bifurcate_command.hpp"
#include "wingrock/campaign_command.hpp"
#include "wingrock/run_command.hpp"
#include "wingrock/command_context.hpp"
#include "wingrock/derivatives_command.hpp"
#include "wingrock/identify_command.hpp"
#include "wingrock/import_command.hpp"
#include "wingrock/mesh_command.hpp"
#include "wingrock/model_setup.hpp"
#include "wingrock/simulate_command.hpp"
#include "wingrock/solve_command.hpp"

namespace wingrock::cli {

namespace {

// CLI11 messages can span lines; the contract is one line on stderr.
std::string one_line(std::string text) {
  std::replace(text.begin(), text.end(), '\n', ' ');
  while (!text.empty() && text.back() == ' ') text.pop_back();
  return text;
}

}  // namespace

int run_wingrock(const std::vector<std::string>& args, std::ostream& out, std::ostream& err) {
  CLI::App app("wingrock: wing-rock prediction: campaign data -> identified roll models -> simulation and bifurcation analysis",
               "wingrock");
  app.set_version_flag("--version", std::string("wingrock ") + WINGROCK_VERSION);
  bool quiet = false;
  app.add_flag("-q,--quiet", quiet, "no progress on stderr");
  app.require_subcommand(1);
  app.fallthrough();  // --quiet may follow the subcommand

  SimulateSettings simulate;
  BifurcateSettings bifurcate;
  BasinsSettings basins;
  ImportSettings import_settings;
  DerivativesSettings derivatives;
  IdentifySettings identify;
  MeshSettings mesh_settings;
  SolveSettings solve_settings;
  CLI::App* simulate_cmd = add_simulate_command(app, simulate);
  CLI::App* bifurcate_cmd = add_bifurcate_command(app, bifurcate);
  CLI::App* basins_cmd = add_basins_command(app, basins);
  CLI::App* import_cmd = add_import_command(app, import_settings);
  CLI::App* derivatives_cmd = add_derivatives_command(app, derivatives);
  CLI::App* identify_cmd = add_identify_command(app, identify);
  CLI::App* mesh_cmd = add_mesh_command(app, mesh_settings);
  CLI::App* solve_cmd = add_solve_command(app, solve_settings);
  CampaignSettings campaign_settings;
  CLI::App* campaign_cmd = add_campaign_command(app, campaign_settings);
  RunSettings run_settings;
  CLI::App* run_cmd = add_run_command(app, run_settings);

  try {
    std::vector<std::string> reversed(args.rbegin(), args.rend());  // CLI11 takes them in reverse order
    app.parse(reversed);
  } catch (const CLI::CallForHelp&) {
    const CLI::App* target = &app;
    for (const CLI::App* sub : app.get_subcommands()) target = sub;
    out << target->help();
    return kExitSuccess;
  } catch (const CLI::CallForAllHelp&) {
    out << app.help("", CLI::AppFormatMode::All);
    return kExitSuccess;
  } catch (const CLI::CallForVersion& e) {
    out << e.what() << "\n";
    return kExitSuccess;
  } catch (const CLI::ParseError& e) {
    std::string context;
    for (const CLI::App* sub : app.get_subcommands()) context = sub->get_name() + ": ";
    err << "wingrock: error: " << context << one_line(e.what()) << " (see wingrock " << (context.empty() ? "" : context.substr(0, context.size() - 2) + " ") << "--help)\n";
    return kExitBadInput;
  }

  const CommandContext context{out, err, quiet, quote_command_line(args)};
  try {
    if (simulate_cmd->parsed()) return run_simulate(simulate, context);
    if (bifurcate_cmd->parsed()) return run_bifurcate(bifurcate, context);
    if (basins_cmd->parsed()) return run_basins(basins, context);
    if (import_cmd->parsed()) return run_import(import_settings, context);
    if (derivatives_cmd->parsed()) return run_derivatives(derivatives, context);
    if (identify_cmd->parsed()) return run_identify(identify, context);
    if (mesh_cmd->parsed()) return run_mesh(mesh_settings, context);
    if (solve_cmd->parsed()) return run_solve(solve_settings, context);
    if (campaign_cmd->parsed()) return run_campaign_command(campaign_settings, context);
    if (run_cmd->parsed()) return run_run(run_settings, context);
  } catch (const UsageError& e) {
    err << "wingrock: error: " << one_line(e.what()) << "\n";
    return kExitBadInput;
  } catch (const std::exception& e) {
    err << "wingrock: error: computation failed, nothing written: " << one_line(e.what()) << "\n";
    return kExitFailure;
  }
  err << "wingrock: error: no command given (simulate, bifurcate, basins, import, derivatives, identify, mesh or solve; see wingrock --help)\n";
  return kExitBadInput;
}

}  // namespace wingrock::cli
