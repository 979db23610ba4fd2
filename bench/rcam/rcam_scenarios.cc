// The landing paper's scenarios by xPTR: Table 3 (A, B, C x proposed / STC /
// none), the continuous-time case (54) with and without the integral
// constraints, the two cylinders, the crosswinds (55). Prints iterations,
// cost, median solve time over `repeats` solves (one thread), the time by
// stage, and the certificate. `rcam_scenarios [repeats] [filter] [flags]`:
// only cases whose name contains `filter`; flags (comma-separated):
// `history` prints every iteration of the last solve, `paper` / `robust`
// select the xPTR rules (default paper_then_robust; `iter` counts the
// iterations of both runs when it fell back).
#include <time.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "solver/missions/runway_landing.h"

using namespace vertiplan;
using missions::AlignmentMode;

// CPU time of this thread: on a shared machine the wall time of a solve
// includes the time other processes held the core.
static double ThreadCpuSeconds() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) +
         1e-9 * static_cast<double>(ts.tv_nsec);
}

int main(int argc, char** argv) {
  const int repeats = argc > 1 ? std::max(1, std::atoi(argv[1])) : 3;
  const std::string filter = argc > 2 ? argv[2] : "";
  const std::string flags = argc > 3 ? argv[3] : "";
  const bool history = flags.find("history") != std::string::npos;
  const bool paper = flags.find("paper") != std::string::npos;
  const bool robust = flags.find("robust") != std::string::npos;
  struct Row {
    std::string name, scenario;
    AlignmentMode mode;
    int ct;  // -1: scenario default, 0 off, 1 on
    bool stc_gradient = false;
    double w_vc = 1e2, w_tr = 1.0;
    int enter_final = -1;  // -1: default, 0: (33) as published, 1: at h_c
    int base_segments = 20, final_segments = 10;
  };
  const std::vector<Row> rows = {
      {"A proposed", "A", AlignmentMode::kTwoPhase, -1},
      {"A STC", "A", AlignmentMode::kStateTriggered, -1},
      {"A none", "A", AlignmentMode::kNone, -1},
      {"B proposed", "B", AlignmentMode::kTwoPhase, -1},
      {"B STC", "B", AlignmentMode::kStateTriggered, -1},
      {"B none", "B", AlignmentMode::kNone, -1},
      {"C proposed", "C", AlignmentMode::kTwoPhase, -1},
      {"C STC", "C", AlignmentMode::kStateTriggered, -1},
      {"C none", "C", AlignmentMode::kNone, -1},
      {"A proposed (33)", "A", AlignmentMode::kTwoPhase, -1, false, 1e2, 1.0,
       0},
      {"B proposed (33)", "B", AlignmentMode::kTwoPhase, -1, false, 1e2, 1.0,
       0},
      {"C proposed (33)", "C", AlignmentMode::kTwoPhase, -1, false, 1e2, 1.0,
       0},
      {"A proposed 15+15", "A", AlignmentMode::kTwoPhase, -1, false, 1e2, 1.0,
       -1, 15, 15},
      {"B proposed 15+15", "B", AlignmentMode::kTwoPhase, -1, false, 1e2, 1.0,
       -1, 15, 15},
      {"C proposed 15+15", "C", AlignmentMode::kTwoPhase, -1, false, 1e2, 1.0,
       -1, 15, 15},
      {"C proposed 25+10", "C", AlignmentMode::kTwoPhase, -1, false, 1e2, 1.0,
       -1, 25, 10},
      {"C proposed w_tr 2", "C", AlignmentMode::kTwoPhase, -1, false, 1e2, 2.0},
      {"B STC w_tr 2", "B", AlignmentMode::kStateTriggered, -1, false, 1e2,
       2.0},
      {"A STC (36)", "A", AlignmentMode::kStateTriggered, -1, true},
      {"B STC (36)", "B", AlignmentMode::kStateTriggered, -1, true},
      {"C STC (36)", "C", AlignmentMode::kStateTriggered, -1, true},
      {"(54) with CC", "ct", AlignmentMode::kTwoPhase, 1},
      {"(54) without CC", "ct", AlignmentMode::kTwoPhase, 0},
      {"A two cylinders", "obstacles", AlignmentMode::kTwoPhase, -1},
      {"(55) wind +5 E", "wind+", AlignmentMode::kTwoPhase, -1},
      {"(55) wind -5 E", "wind-", AlignmentMode::kTwoPhase, -1},
  };
  std::printf(
      "%-18s %-15s %-6s %5s %9s %9s %9s %8s %8s %8s  %-5s %9s %9s %9s %9s  "
      "%s\n",
      "case", "status", "rules", "iter", "cost", "median_s", "cpu_s", "disc_s",
      "conic_s", "ratio", "cert", "defect_m", "roll_dns", "align_dns",
      "obst_dns", "certificate");
  double base = 0.0;
  for (const Row& row : rows) {
    if (row.name.find(filter) == std::string::npos) continue;
    missions::RunwayLandingSpec spec;
    missions::PaperScenario(row.scenario, &spec);
    spec.alignment = row.mode;
    if (row.ct >= 0) spec.continuous_time = row.ct == 1;
    spec.stc_trigger_gradient = row.stc_gradient;
    spec.ptr.virtual_control_weight = row.w_vc;
    spec.ptr.trust_region_weight = row.w_tr;
    if (paper) spec.rules = missions::PtrRules::kPaper;
    if (robust) spec.rules = missions::PtrRules::kRobust;
    if (row.enter_final >= 0)
      spec.enter_final_at_trigger_altitude = row.enter_final == 1;
    if (row.mode == AlignmentMode::kTwoPhase) {
      spec.base_segments = row.base_segments;
      spec.final_segments = row.final_segments;
    }
    std::vector<double> t, cpu;
    missions::RunwayLandingResult r;
    for (int i = 0; i < repeats; ++i) {
      const double c0 = ThreadCpuSeconds();
      r = missions::SolveRunwayLanding(spec);
      cpu.push_back(ThreadCpuSeconds() - c0);
      t.push_back(r.total_time_s);
    }
    std::sort(t.begin(), t.end());
    std::sort(cpu.begin(), cpu.end());
    const double med = t[t.size() / 2];
    const double med_cpu = cpu[cpu.size() / 2];
    if (base == 0.0) base = med;
    const auto& c = r.certificate;
    std::printf(
        "%-18s %-15s %-6s %5d %9.4f %9.3f %9.3f %8.3f %8.3f %8.2f  %-5s %9.3f "
        "%9.4f "
        "%9.2f "
        "%9.4f  %s\n",
        row.name.c_str(), std::string(scp::ToString(r.ptr.status)).c_str(),
        r.rules_used == missions::PtrRules::kPaper ? "paper" : "robust",
        r.total_iterations, r.ptr.objective, med, med_cpu,
        r.ptr.timings.discretize_s,
        r.ptr.timings.conic_solve_s + r.ptr.timings.conic_setup_s, med / base,
        c.passed ? "pass" : "FAIL", c.max_interval_defect_position_m,
        std::max(c.max_roll_excess_rad, c.max_pitch_excess_rad),
        c.max_alignment_violation_m,
        std::isfinite(c.min_obstacle_clearance) ? c.min_obstacle_clearance
                                                : 0.0,
        c.message.c_str());
    if (!history) continue;
    for (const scp::PtrIteration& h : r.ptr.history) {
      std::printf(
          "  it %3d  J %9.4f  J_vc %9.2e  J_tr %9.2e  defect %9.2e  %s (%d)\n",
          h.iteration, h.objective, h.virtual_control, h.trust_region,
          h.reference_defect,
          std::string(conic::ToString(h.subproblem_status)).c_str(),
          h.subproblem_iterations);
    }
  }
  return 0;
}
