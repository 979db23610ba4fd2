#include <iostream>

#include "service/app/commands.h"

namespace vertiplan::app {

void RegisterConicCommand(CLI::App& app, CommandRegistry& registry) {
  auto* sub = app.add_subcommand("conic", "conic (not yet implemented)");
  registry.Add(sub, [] {
    std::cerr << "vertiplan conic: not implemented in this build\n";
    return 2;
  });
}

}  // namespace vertiplan::app
