#include <iostream>

#include "service/app/commands.h"

namespace vertiplan::app {

void RegisterSolveCommand(CLI::App& app, CommandRegistry& registry) {
  auto* sub = app.add_subcommand("solve", "solve (not yet implemented)");
  registry.Add(sub, [] {
    std::cerr << "vertiplan solve: not implemented in this build\n";
    return 2;
  });
}

}  // namespace vertiplan::app
