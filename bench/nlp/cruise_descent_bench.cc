// Seed 000 (cruise + descent), Problem 1 in (T, theta) by NLP with mesh
// refinement at mesh tolerances 1e-2 .. 1e-5, the shape of Tables 5 and 7.
// Times are medians over --reps runs and are also given as ratios to the
// 1e-2 run of the same scenario, measured in the same process.
//
//   build/test/bench/nlp/nlp_cruise_descent_bench [--reps 5] [--trapezoidal]

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <string>
#include <vector>

#include "solver/missions/cruise_descent_nlp.h"

using vertiplan::missions::CruiseDescentNlpOptions;
using vertiplan::missions::CruiseDescentNlpResult;
using vertiplan::missions::CruiseDescentSpec;
using vertiplan::missions::SolveCruiseDescentNlp;

namespace {

double Median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

}  // namespace

int main(int argc, char** argv) {
  int reps = 5;
  bool trapezoidal = false;
  for (int i = 1; i < argc; ++i) {
    if (!std::strcmp(argv[i], "--reps") && i + 1 < argc)
      reps = std::max(1, std::atoi(argv[++i]));
    if (!std::strcmp(argv[i], "--trapezoidal")) trapezoidal = true;
  }
  std::printf("scheme: %s, reps: %d\n",
              trapezoidal ? "trapezoidal" : "hermite_simpson", reps);
  std::printf("%-9s %-8s %-8s %-10s %-6s %-7s %-6s %-12s %-12s %-10s %-9s\n",
              "scenario", "mesh_tol", "status", "median_s", "ratio", "ipopt_it",
              "passes", "intervals", "int_T2_dt", "max_err", "t_transit");
  for (int scenario = 1; scenario <= 2; ++scenario) {
    const CruiseDescentSpec spec = scenario == 1
                                       ? CruiseDescentSpec::Scenario1()
                                       : CruiseDescentSpec::Scenario2();
    double base = 0.0;
    for (double tol : {1e-2, 1e-3, 1e-4, 1e-5}) {
      CruiseDescentNlpOptions opt;
      opt.mesh.tolerance = tol;
      if (trapezoidal) {
        opt.settings.scheme =
            vertiplan::transcription::CollocationScheme::kTrapezoidal;
        opt.mesh.max_intervals_per_phase = 20000;
      }
      std::vector<double> times;
      CruiseDescentNlpResult r;
      for (int k = 0; k < reps; ++k) {
        const auto t0 = std::chrono::steady_clock::now();
        r = SolveCruiseDescentNlp(spec, opt);
        times.push_back(
            std::chrono::duration<double>(std::chrono::steady_clock::now() - t0)
                .count());
      }
      const double med = Median(times);
      if (tol == 1e-2) base = med;
      std::string intervals;
      for (const auto& ph : r.trajectory.phases) {
        intervals +=
            (intervals.empty() ? "" : "+") + std::to_string(ph.num_nodes() - 1);
      }
      std::printf(
          "%-9d %-8.0e %-8s %-10.3f %-6.2f %-7d %-6zu %-12s %-12.5e %-10.2e "
          "%-9.2f\n",
          scenario, tol, ToString(r.refinement.status).substr(0, 8).c_str(),
          med, med / base, r.refinement.total_iterations,
          r.refinement.passes.size(), intervals.c_str(),
          r.thrust_squared_integral, r.refinement.max_error, r.transition_time);
    }
  }
  return 0;
}
