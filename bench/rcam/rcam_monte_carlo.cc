// Table 4 of the landing paper: `rcam_monte_carlo [samples_per_origin]
// [threads] [gamma] [rules] [final_segments] [cases]` (default: 100, all
// cores, gammas 1.0 1.2 1.4 1.6, rules paper_then_robust, the spec's
// final-approach segments, every case; gamma 0 = all four; rules paper |
// robust | paper_then_robust; final_segments 0 = the spec's; cases a
// comma-separated list of case indices, to rerun the failed ones).
#include <algorithm>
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
  const int final_segments = argc > 5 ? std::atoi(argv[5]) : 0;
  for (StudyCase& c : cases) {
    c.spec.rules = rules;
    if (final_segments > 0) c.spec.final_segments = final_segments;
  }
  if (argc > 6) {
    std::vector<StudyCase> picked;
    for (const char* p = argv[6]; *p;) {
      char* end = nullptr;
      const long i = std::strtol(p, &end, 10);
      if (end == p || i < 0 || i >= static_cast<long>(cases.size())) {
        std::fprintf(stderr, "cases: indices in [0, %zu), comma-separated\n",
                     cases.size());
        return 2;
      }
      picked.push_back(cases[i]);
      p = *end == ',' ? end + 1 : end;
    }
    cases = picked;
  }
  const bool detail = argc > 6;
  // One gamma at a time, each row printed when done: a long run that has to
  // be stopped still leaves its finished columns.
  std::vector<double> gammas = {1.0, 1.2, 1.4, 1.6};
  if (argc > 3 && std::atof(argv[3]) > 0.0) gammas = {std::atof(argv[3])};
  std::printf("cases %zu (seed 1, %d threads, rules %s)\n", cases.size(),
              threads, std::string(ToString(rules)).c_str());
  std::printf(
      "gamma  success  first_attempt  no_touchdown  div  maxit  resolved  "
      "certified  mean_cost  mean_iter  mean_time_s  mean_cpu_s\n");
  std::fflush(stdout);
  for (double g : gammas) {
    const auto rows = RunMonteCarlo(cases, {g}, threads);
    const auto& r = rows.front();
    std::printf(
        "%.1f  %3d (%.2f%%)  %3d  %3d  %3d  %3d  %d/%d  %d  %.4f  %.2f  %.3f  "
        "%.3f\n",
        r.gamma, r.success, 100.0 * r.success / r.cases, r.first_attempt,
        r.infeasible, r.fail_divergence, r.fail_max_iterations,
        r.resolved_on_retry, r.fail_divergence + r.fail_max_iterations,
        r.certified, r.mean_cost, r.mean_iterations, r.mean_time_s,
        r.mean_cpu_s);
    const int feasible = r.cases - r.infeasible;
    std::printf(
        "  of the %d cases with a touchdown: success %.2f%%, first attempt "
        "%.2f%%, after the re-run %.2f%%\n",
        feasible, 100.0 * r.success / std::max(1, feasible),
        100.0 * r.first_attempt / std::max(1, feasible),
        100.0 * (r.success + r.resolved_on_retry) / std::max(1, feasible));
    std::printf("  failed:");
    for (int i : r.failed) std::printf(" %d", i);
    std::printf("; not resolved:");
    for (int i : r.unresolved) std::printf(" %d", i);
    std::printf("; successes not certified:");
    for (int i : r.uncertified) std::printf(" %d", i);
    std::printf("\n");
    std::fflush(stdout);
    // Picked cases: Algorithm 2's first attempt once more, with its history.
    for (const StudyCase& c : detail ? cases : std::vector<StudyCase>{}) {
      RunwayLandingSpec s = c.spec;
      s.ptr.extrapolation = g;
      s.ptr.virtual_control_weight = 1e2;
      s.ptr.trust_region_weight = 1.0;
      const RunwayLandingResult r = SolveRunwayLanding(s);
      std::printf(
          "case %d (%c): %s, rules %s, runs %d, iterations %d, J_vc %.3g, "
          "J_tr %.3g, w_vc %.3g, w_tr %.3g, certificate %s: %s\n",
          c.index, c.origin,
          std::string(vertiplan::scp::ToString(r.ptr.status)).c_str(),
          std::string(ToString(r.rules_used)).c_str(), r.runs,
          r.total_iterations, r.ptr.virtual_control, r.ptr.trust_region,
          r.ptr.virtual_control_weight, r.ptr.trust_region_weight,
          r.certificate.passed ? "passed" : r.certificate.message.c_str(),
          r.ptr.message.c_str());
      const auto& pk = r.ptr.virtual_control_peak;
      std::printf("  wind NED %.2f %.2f %.2f m/s\n", c.spec.wind_ned_mps.x(),
                  c.spec.wind_ned_mps.y(), c.spec.wind_ned_mps.z());
      std::printf("  peak virtual control %.3g: phase %d interval %d %s %d\n",
                  pk.value, pk.phase, pk.interval,
                  pk.continuous_time ? "ct row" : "state", pk.row);
      const auto& h = r.ptr.history;
      for (size_t k = h.size() > 6 ? h.size() - 6 : 0; k < h.size(); ++k) {
        std::printf(
            "  it %d: J %.5g, J_vc %.3g, J_tr %.3g, w_vc %.3g, w_tr %.3g, "
            "ratio %.3g, %s, conic %s (%d)\n",
            h[k].iteration, h[k].objective, h[k].virtual_control,
            h[k].trust_region, h[k].virtual_control_weight,
            h[k].trust_region_weight, h[k].merit_ratio,
            h[k].accepted ? "accepted" : "rejected",
            std::string(vertiplan::conic::ToString(h[k].subproblem_status))
                .c_str(),
            h[k].subproblem_iterations);
      }
    }
  }
  return 0;
}
