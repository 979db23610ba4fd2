#pragma once

#include <string>
#include <vector>

namespace vertiplan::app {

// The RCAM landing Monte Carlo (Algorithm 2 and Table 4 of the landing
// paper), `vertiplan study rcam-monte-carlo`: prints Table 4 to stdout.
// rules: paper_then_robust | robust | paper. Exit code 0 (2: bad rules).
int RunRcamMonteCarlo(int samples_per_origin, unsigned long long seed,
                      const std::vector<double>& gammas, int threads,
                      const std::string& rules = "paper_then_robust");

}  // namespace vertiplan::app
