#include <iostream>

#include "service/app/commands.h"

namespace vertiplan::app {

void RegisterServeCommand(CLI::App& app, CommandRegistry& registry) {
  auto* sub = app.add_subcommand("serve", "serve (not yet implemented)");
  registry.Add(sub, [] {
    std::cerr << "vertiplan serve: not implemented in this build\n";
    return 2;
  });
}

}  // namespace vertiplan::app
