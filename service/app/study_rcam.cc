#include "service/app/study_rcam.h"

#include <cstdio>
#include <string>
#include <thread>
#include <vector>

#include "solver/missions/runway_landing_study.h"

namespace vertiplan::app {

int RunRcamMonteCarlo(int samples_per_origin, unsigned long long seed,
                      const std::vector<double>& gammas, int threads,
                      const std::string& rules) {
  missions::PtrRules r = missions::PtrRules::kPaperThenRobust;
  if (!missions::ParsePtrRules(rules, &r)) {
    std::fprintf(stderr,
                 "--rules: must be paper_then_robust, robust or paper\n");
    return 2;
  }
  if (threads <= 0)
    threads =
        static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  auto cases = missions::MonteCarloCases(samples_per_origin, seed);
  for (auto& c : cases) c.spec.rules = r;
  const auto rows = missions::RunMonteCarlo(cases, gammas, threads);
  std::printf(
      "RCAM landing Monte Carlo: %d cases (%d around each of A, B, C), seed "
      "%llu, %d threads, rules %s\n",
      static_cast<int>(cases.size()), samples_per_origin, seed, threads,
      rules.c_str());
  std::printf("%-40s", "gamma");
  for (const auto& r : rows) std::printf("%16.1f", r.gamma);
  std::printf("\n");
  auto line = [&](const char* name, auto get) {
    std::printf("%-40s", name);
    for (const auto& r : rows) std::printf("%16s", get(r).c_str());
    std::printf("\n");
  };
  auto pct = [](int k, int n) {
    char b[64];
    std::snprintf(b, sizeof b, "%d (%.2f%%)", k, n ? 100.0 * k / n : 0.0);
    return std::string(b);
  };
  auto num = [](double v, const char* f) {
    char b[64];
    std::snprintf(b, sizeof b, f, v);
    return std::string(b);
  };
  line("Success",
       [&](const missions::StudyRow& r) { return pct(r.success, r.cases); });
  line("Success on the first attempt", [&](const missions::StudyRow& r) {
    return pct(r.first_attempt, r.cases);
  });
  line("No touchdown exists",
       [&](const missions::StudyRow& r) { return pct(r.infeasible, r.cases); });
  line("Success of those with one", [&](const missions::StudyRow& r) {
    return pct(r.success, r.cases - r.infeasible);
  });
  line("... on the first attempt", [&](const missions::StudyRow& r) {
    return pct(r.first_attempt, r.cases - r.infeasible);
  });
  line("Fail by divergence", [&](const missions::StudyRow& r) {
    return pct(r.fail_divergence, r.cases);
  });
  line("Fail by max iteration", [&](const missions::StudyRow& r) {
    return pct(r.fail_max_iterations, r.cases);
  });
  line("Mean cost",
       [&](const missions::StudyRow& r) { return num(r.mean_cost, "%.4f"); });
  line("Mean iteration count", [&](const missions::StudyRow& r) {
    return num(r.mean_iterations, "%.2f");
  });
  line("Mean computation time (s, wall)",
       [&](const missions::StudyRow& r) { return num(r.mean_time_s, "%.3f"); });
  line("Mean computation time (s, thread CPU)",
       [&](const missions::StudyRow& r) { return num(r.mean_cpu_s, "%.3f"); });
  line("Failures resolved (1e3,10)", [&](const missions::StudyRow& r) {
    return std::to_string(r.resolved_on_retry) + "/" +
           std::to_string(r.fail_divergence + r.fail_max_iterations);
  });
  line("Successes certified", [&](const missions::StudyRow& r) {
    return pct(r.certified, r.success);
  });
  // The failed cases by index, so that one can be rerun and inspected.
  for (const auto& r : rows) {
    auto list = [](const std::vector<int>& v) {
      std::string out;
      for (int i : v) out += " " + std::to_string(i);
      return out.empty() ? std::string(" none") : out;
    };
    std::printf(
        "gamma %.1f failed cases:%s; not resolved:%s; successes not "
        "certified:%s\n",
        r.gamma, list(r.failed).c_str(), list(r.unresolved).c_str(),
        list(r.uncertified).c_str());
  }
  return 0;
}

}  // namespace vertiplan::app
