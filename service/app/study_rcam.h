#pragma once

#include <vector>

namespace vertiplan::app {

// The RCAM landing Monte Carlo (Algorithm 2 and Table 4 of the landing
// paper), `vertiplan study rcam-monte-carlo`: prints Table 4 to stdout.
// Exit code 0.
int RunRcamMonteCarlo(int samples_per_origin, unsigned long long seed,
                      const std::vector<double>& gammas, int threads);

}  // namespace vertiplan::app
