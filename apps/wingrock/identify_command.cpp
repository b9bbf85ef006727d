#include "wingrock/identify_command.hpp"

namespace wingrock::cli {

// Placeholder until the command is implemented (this session): registers the subcommand and refuses to run.
CLI::App* add_identify_command(CLI::App& app, IdentifySettings& settings) {
  CLI::App* cmd = app.add_subcommand("identify", "(not implemented yet)");
  (void)settings;
  return cmd;
}

int run_identify(const IdentifySettings&, const CommandContext& context) {
  context.err << "wingrock: error: identify is not implemented yet\n";
  return 1;
}

}  // namespace wingrock::cli
