#pragma once

#include <CLI/CLI.hpp>

#include <functional>
#include <memory>

namespace vertiplan::app {

// The RCAM landing Monte Carlo (Algorithm 2 and Table 4 of the landing
// paper) as options on a `study` subcommand. Adds `--rcam-monte-carlo`,
// `--samples`, `--seed`, `--gammas`, `--threads` to `study` and returns the
// callback to run when --rcam-monte-carlo was given (it returns the exit
// code). The lead hooks it into RegisterStudyCommand.
std::function<int()> AddRcamMonteCarloOptions(CLI::App* study);

// Runs it directly: prints Table 4 to stdout. Exit code 0.
int RunRcamMonteCarlo(int samples_per_origin, unsigned long long seed,
                      const std::vector<double>& gammas, int threads);

}  // namespace vertiplan::app
