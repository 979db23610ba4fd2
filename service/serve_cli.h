#pragma once

#include <string>
#include <utility>
#include <vector>

#include <CLI/CLI.hpp>

#include "service/config.h"

namespace vertiplan::service {

// The flags of `vertiplan serve`. Config flags are recorded only when given,
// so they override the file and the environment and nothing else.
struct ServeFlags {
  std::string config_file;
  bool check_config = false;
  bool print_config = false;
  // key -> option, for every config key that has a flag.
  std::vector<std::pair<std::string, CLI::Option*>> options;
  std::vector<std::pair<std::string, std::string>> values;  // storage
  std::vector<std::string> sets;                            // --set KEY=VALUE

  // The flags given on this command line, as config layer entries, in
  // declaration order then --set order. "" or an error (malformed --set).
  std::string Collect(
      std::vector<std::pair<std::string, std::string>>* out) const;
};

// Adds the serve flags to `sub`. *flags must outlive parsing.
void AddServeFlags(CLI::App* sub, ServeFlags* flags);

}  // namespace vertiplan::service
