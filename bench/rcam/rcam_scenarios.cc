// The landing paper's scenarios by xPTR: Table 3 (A, B, C x proposed / STC /
// none), the continuous-time case (54) with and without the integral
// constraints, the two cylinders, the crosswinds (55). Prints iterations,
// cost, median solve time over `repeats` solves (one thread), the time by
// stage, and the certificate. `rcam_scenarios [repeats]`.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "solver/missions/runway_landing.h"

using namespace vertiplan;
using missions::AlignmentMode;

int main(int argc, char** argv) {
  const int repeats = argc > 1 ? std::max(1, std::atoi(argv[1])) : 3;
  struct Row {
    std::string name, scenario;
    AlignmentMode mode;
    int ct;  // -1: scenario default, 0 off, 1 on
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
      {"(54) with CC", "ct", AlignmentMode::kTwoPhase, 1},
      {"(54) without CC", "ct", AlignmentMode::kTwoPhase, 0},
      {"A two cylinders", "obstacles", AlignmentMode::kTwoPhase, -1},
      {"(55) wind +5 E", "wind+", AlignmentMode::kTwoPhase, -1},
      {"(55) wind -5 E", "wind-", AlignmentMode::kTwoPhase, -1},
  };
  std::printf("%-18s %-15s %5s %9s %9s %8s %8s %8s  %-5s %9s %9s %9s %9s  %s\n",
              "case", "status", "iter", "cost", "median_s", "disc_s", "conic_s",
              "ratio", "cert", "defect_m", "roll_dns", "align_dns", "obst_dns",
              "certificate");
  double base = 0.0;
  for (const Row& row : rows) {
    missions::RunwayLandingSpec spec;
    missions::PaperScenario(row.scenario, &spec);
    spec.alignment = row.mode;
    if (row.ct >= 0) spec.continuous_time = row.ct == 1;
    std::vector<double> t;
    missions::RunwayLandingResult r;
    for (int i = 0; i < repeats; ++i) {
      r = missions::SolveRunwayLanding(spec);
      t.push_back(r.ptr.timings.total_s);
    }
    std::sort(t.begin(), t.end());
    const double med = t[t.size() / 2];
    if (base == 0.0) base = med;
    const auto& c = r.certificate;
    std::printf(
        "%-18s %-15s %5d %9.4f %9.3f %8.3f %8.3f %8.2f  %-5s %9.3f %9.4f %9.2f "
        "%9.4f  %s\n",
        row.name.c_str(), std::string(scp::ToString(r.ptr.status)).c_str(),
        r.ptr.iterations, r.ptr.objective, med, r.ptr.timings.discretize_s,
        r.ptr.timings.conic_solve_s + r.ptr.timings.conic_setup_s, med / base,
        c.passed ? "pass" : "FAIL", c.max_interval_defect_position_m,
        std::max(c.max_roll_excess_rad, c.max_pitch_excess_rad),
        c.max_alignment_violation_m,
        std::isfinite(c.min_obstacle_clearance) ? c.min_obstacle_clearance
                                                : 0.0,
        c.message.c_str());
  }
  return 0;
}
