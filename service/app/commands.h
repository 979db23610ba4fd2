#pragma once

#include <CLI/CLI.hpp>

#include <functional>
#include <vector>

namespace vertiplan::app {

// Subcommands register a callback; the parsed one runs after parsing.
class CommandRegistry {
 public:
  void Add(CLI::App* sub, std::function<int()> run) {
    entries_.push_back({sub, std::move(run)});
  }
  int Run() const {
    for (const auto& e : entries_) {
      if (e.sub->parsed()) return e.run();
    }
    return 2;
  }

 private:
  struct Entry {
    CLI::App* sub;
    std::function<int()> run;
  };
  std::vector<Entry> entries_;
};

// Each lives in its own file: serve_command.cc, solve_command.cc, ...
void RegisterServeCommand(CLI::App& app, CommandRegistry& registry);
void RegisterSolveCommand(CLI::App& app, CommandRegistry& registry);
void RegisterConicCommand(CLI::App& app, CommandRegistry& registry);
void RegisterStudyCommand(CLI::App& app, CommandRegistry& registry);

}  // namespace vertiplan::app
