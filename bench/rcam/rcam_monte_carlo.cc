// Table 4 of the landing paper: `rcam_monte_carlo [samples_per_origin]
// [threads] [gamma] [rules]` (default: 100, all cores, gammas 1.0 1.2 1.4
// 1.6, rules paper_then_robust; gamma 0 = all four; rules paper | robust |
// paper_then_robust).
#include <cstdio>
#include <cstdlib>
#include <string>
#include <thread>
#include <vector>

#include "solver/missions/runway_landing_study.h"

int main(int argc, char** argv) {
  using namespace vertiplan::missions;
  const int per = argc > 1 ? std::atoi(argv[1]) : 100;
  int threads = argc > 2
                    ? std::atoi(argv[2])
                    : static_cast<int>(std::thread::hardware_concurrency());
  auto cases = MonteCarloCases(per, 1);
  PtrRules rules = PtrRules::kPaperThenRobust;
  if (argc > 4 && !ParsePtrRules(argv[4], &rules)) {
    std::fprintf(stderr, "rules: must be paper, robust or paper_then_robust\n");
    return 2;
  }
  for (StudyCase& c : cases) c.spec.rules = rules;
  // One gamma at a time, each row printed when done: a long run that has to
  // be stopped still leaves its finished columns.
  std::vector<double> gammas = {1.0, 1.2, 1.4, 1.6};
  if (argc > 3 && std::atof(argv[3]) > 0.0) gammas = {std::atof(argv[3])};
  std::printf("cases %zu (seed 1, %d threads, rules %s)\n", cases.size(),
              threads, std::string(ToString(rules)).c_str());
  std::printf(
      "gamma  success  first_attempt  div  maxit  resolved  certified  "
      "mean_cost  mean_iter  mean_time_s  mean_cpu_s\n");
  std::fflush(stdout);
  for (double g : gammas) {
    const auto rows = RunMonteCarlo(cases, {g}, threads);
    const auto& r = rows.front();
    std::printf(
        "%.1f  %3d (%.2f%%)  %3d  %3d  %3d  %d/%d  %d  %.4f  %.2f  %.3f  "
        "%.3f\n",
        r.gamma, r.success, 100.0 * r.success / r.cases, r.first_attempt,
        r.fail_divergence, r.fail_max_iterations, r.resolved_on_retry,
        r.fail_divergence + r.fail_max_iterations, r.certified, r.mean_cost,
        r.mean_iterations, r.mean_time_s, r.mean_cpu_s);
    std::fflush(stdout);
  }
  return 0;
}
