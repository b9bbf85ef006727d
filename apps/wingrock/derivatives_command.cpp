#include "wingrock/derivatives_command.hpp"

namespace wingrock::cli {

// Placeholder until the command is implemented (this session): registers the subcommand and refuses to run.
CLI::App* add_derivatives_command(CLI::App& app, DerivativesSettings& settings) {
  CLI::App* cmd = app.add_subcommand("derivatives", "(not implemented yet)");
  (void)settings;
  return cmd;
}

int run_derivatives(const DerivativesSettings&, const CommandContext& context) {
  context.err << "wingrock: error: derivatives is not implemented yet\n";
  return 1;
}

}  // namespace wingrock::cli
