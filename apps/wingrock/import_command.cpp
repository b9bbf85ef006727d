#include "wingrock/import_command.hpp"

namespace wingrock::cli {

// Placeholder until the command is implemented (this session): registers the subcommand and refuses to run.
CLI::App* add_import_command(CLI::App& app, ImportSettings& settings) {
  CLI::App* cmd = app.add_subcommand("import", "(not implemented yet)");
  (void)settings;
  return cmd;
}

int run_import(const ImportSettings&, const CommandContext& context) {
  context.err << "wingrock: error: import is not implemented yet\n";
  return 1;
}

}  // namespace wingrock::cli
