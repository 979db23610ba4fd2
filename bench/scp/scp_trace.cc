// Per-iteration trace of one cruise/descent SCP solve (robust mode by
// default): the subproblem form, radius, ratio, conic status, interior-point
// iterations, conic time and KKT size, then the totals. A measurement aid for
// docs/scp.md ("Where the time goes").
//   ./build/test/bench/scp/scp_trace [scenario 1|2] [p5|p4] [robust|paper]
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>

#include "solver/missions/cruise_descent_solve.h"

int main(int argc, char** argv) {
  using vertiplan::missions::Convexification;
  const int scenario = argc > 1 ? std::atoi(argv[1]) : 1;
  const bool relaxed = argc > 2 && std::strcmp(argv[2], "p4") == 0;
  const bool paper = argc > 3 && std::strcmp(argv[3], "paper") == 0;
  if (scenario != 1 && scenario != 2) {
    std::fprintf(stderr, "usage: scp_trace [1|2] [p5|p4] [robust|paper]\n");
    return 2;
  }
  vertiplan::missions::CruiseDescentSpec spec =
      scenario == 1 ? vertiplan::missions::CruiseDescentSpec::Scenario1()
                    : vertiplan::missions::CruiseDescentSpec::Scenario2();
  spec.convexification =
      relaxed ? Convexification::kRelaxed : Convexification::kQuadratic;
  vertiplan::missions::CruiseDescentSolveOptions opt;
  if (paper) {
    opt.mode = vertiplan::scp::Mode::kPaper;
    opt.max_iterations = 30;
  }
  // Per interior-point iteration lines on stderr.
  if (std::getenv("SCP_TRACE_CONIC")) opt.conic.verbosity = 2;
  const auto out = vertiplan::missions::SolveCruiseDescent(spec, opt);
  std::printf(
      "it form radius     rho        acc max_defect conic_status  ipm  "
      "conic_ms kkt_dim kkt_nnz factor_nnz tolerance abandoned\n");
  int ipm = 0;
  for (const auto& h : out.scp.history) {
    ipm += h.subproblem_iterations;
    std::printf(
        "%2d %d%d   %.3e %+.3e %d   %.2e   %-13s %3d  %7.3f %7d %7ld %10ld "
        "%.1e %d\n",
        h.iteration, h.soft_defects, h.soft_path_rows, h.radius_factor, h.rho,
        h.accepted, h.max_defect,
        std::string(vertiplan::conic::ToString(h.subproblem_status)).c_str(),
        h.subproblem_iterations, 1e3 * h.subproblem_time_s,
        h.subproblem_kkt_dim, h.subproblem_kkt_nnz, h.subproblem_factor_nnz,
        h.subproblem_tolerance, h.subproblem_abandoned);
  }
  const auto& t = out.scp.timings;
  std::printf(
      "status %s (%s), cost %.10e, certified %d, iterations %d, ipm %d\n"
      "ms: total %.2f, conic solve %.2f, conic setup/update %.2f, "
      "linearise+assemble %.2f, evaluate %.2f\n",
      std::string(vertiplan::scp::ToString(out.scp.status)).c_str(),
      out.scp.message.c_str(), out.scp.cost, out.certified, out.scp.iterations,
      ipm, 1e3 * t.total_s, 1e3 * t.conic_solve_s, 1e3 * t.conic_setup_s,
      1e3 * t.linearize_assemble_s, 1e3 * t.evaluate_s);
  return 0;
}
