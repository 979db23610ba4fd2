#include <iostream>

#include "service/app/commands.h"

namespace vertiplan::app {

void RegisterStudyCommand(CLI::App& app, CommandRegistry& registry) {
  auto* sub = app.add_subcommand("study", "study (not yet implemented)");
  registry.Add(sub, [] {
    std::cerr << "vertiplan study: not implemented in this build\n";
    return 2;
  });
}

}  // namespace vertiplan::app
