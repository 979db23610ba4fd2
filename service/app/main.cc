// The vertiplan executable: one binary, subcommands registered by their files.
#include <CLI/CLI.hpp>

#include <iostream>

#include "service/app/commands.h"
#include "service/build_info.h"

int main(int argc, char** argv) {
  CLI::App app{"vertiplan: trajectory planning engine and daemon"};
  app.set_version_flag("--version",
                       std::string("vertiplan ") +
                           vertiplan::service::build_info::kVersion + " (" +
                           vertiplan::service::build_info::kGitCommit + ")");
  app.require_subcommand(1);
  vertiplan::app::CommandRegistry registry;
  vertiplan::app::RegisterServeCommand(app, registry);
  vertiplan::app::RegisterSolveCommand(app, registry);
  vertiplan::app::RegisterConicCommand(app, registry);
  vertiplan::app::RegisterStudyCommand(app, registry);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  }
  return registry.Run();
}
