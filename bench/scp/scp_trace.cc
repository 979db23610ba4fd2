// Per-iteration trace of one cruise/descent SCP solve (robust mode by
// default): the subproblem form, radius, ratio, conic status, interior-point
// iterations, conic time and KKT size, then the totals. A measurement aid for
// docs/scp.md ("Where the time goes").
//   ./build/test/bench/scp/scp_trace [scenario 1|2] [p5|p4]
//       [robust|exact|paper] [radius factor]
//       [altitude factor speed factor mass factor]
// The factors perturb the mission as `vertiplan study monte-carlo` does
// (initial altitude, the level cruise and z_max with it; initial speed;
// mass).
// exact: robust with every subproblem solved in full
// (CruiseDescentSolveOptions::exact_subproblems). SCP_TRACE_CONIC=1 in the
// environment adds the conic solver's per-iteration lines on stderr.
// SCP_TRACE_SET="name=value,..." overrides engine options (scp::Options,
// by their field names; those listed in kSettable below), e.g.
//   SCP_TRACE_SET=endgame_defect=1e-5,endgame_safety=0.25 (main's endgame)
// and SCP_TRACE_TOLERANCE=t sets every component of the stopping test (65).
#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>

#include "solver/missions/cruise_descent_solve.h"

namespace {

struct Settable {
  const char* name;
  double vertiplan::scp::Options::*field;
};
constexpr Settable kSettable[] = {
    {"endgame_defect", &vertiplan::scp::Options::endgame_defect},
    {"endgame_safety", &vertiplan::scp::Options::endgame_safety},
    {"rho1", &vertiplan::scp::Options::rho1},
    {"rho2", &vertiplan::scp::Options::rho2},
    {"merit_tolerance", &vertiplan::scp::Options::merit_tolerance},
    {"proximal_weight", &vertiplan::scp::Options::proximal_weight},
    {"inexact_defect_fraction",
     &vertiplan::scp::Options::inexact_defect_fraction},
    {"inexact_max_tolerance", &vertiplan::scp::Options::inexact_max_tolerance},
    {"rejection_exponent", &vertiplan::scp::Options::rejection_exponent},
    {"warm_start_weight", &vertiplan::scp::Options::warm_start_weight},
};

// Applies "name=value,..." to o; false (with a message) on an unknown name.
bool ApplySettings(const std::string& list, vertiplan::scp::Options* o) {
  size_t at = 0;
  while (at < list.size()) {
    size_t end = list.find(',', at);
    if (end == std::string::npos) end = list.size();
    const std::string item = list.substr(at, end - at);
    at = end + 1;
    const size_t eq = item.find('=');
    bool found = false;
    for (const Settable& s : kSettable) {
      if (eq != std::string::npos && item.compare(0, eq, s.name) == 0 &&
          std::strlen(s.name) == eq) {
        o->*s.field = std::atof(item.c_str() + eq + 1);
        found = true;
      }
    }
    if (!found) {
      std::fprintf(stderr, "SCP_TRACE_SET: unknown setting '%s'\n",
                   item.c_str());
      return false;
    }
  }
  return true;
}

}  // namespace

int main(int argc, char** argv) {
  using vertiplan::missions::Convexification;
  const int scenario = argc > 1 ? std::atoi(argv[1]) : 1;
  const bool relaxed = argc > 2 && std::strcmp(argv[2], "p4") == 0;
  const std::string mode = argc > 3 ? argv[3] : "robust";
  const double radius = argc > 4 ? std::atof(argv[4]) : 1.0;
  if ((scenario != 1 && scenario != 2) ||
      (mode != "robust" && mode != "exact" && mode != "paper") ||
      !(radius > 0)) {
    std::fprintf(stderr,
                 "usage: scp_trace [1|2] [p5|p4] [robust|exact|paper] "
                 "[radius factor]\n");
    return 2;
  }
  const bool paper = mode == "paper";
  vertiplan::missions::CruiseDescentSpec spec =
      scenario == 1 ? vertiplan::missions::CruiseDescentSpec::Scenario1()
                    : vertiplan::missions::CruiseDescentSpec::Scenario2();
  if (argc > 7) {
    spec.initial_state[1] *= std::atof(argv[5]);
    spec.tod_z_m = spec.initial_state[1];
    spec.z_max_m = std::max(spec.z_max_m, spec.initial_state[1]);
    spec.initial_state[2] *= std::atof(argv[6]);
    spec.vehicle.mass_kg *= std::atof(argv[7]);
  }
  spec.convexification =
      relaxed ? Convexification::kRelaxed : Convexification::kQuadratic;
  vertiplan::missions::CruiseDescentSolveOptions opt;
  if (paper) {
    opt.mode = vertiplan::scp::Mode::kPaper;
    opt.max_iterations = 30;
  }
  opt.exact_subproblems = mode == "exact";
  opt.radius_factor = radius;
  if (std::getenv("SCP_TRACE_CONIC")) opt.conic.verbosity = 2;
  if (const char* t = std::getenv("SCP_TRACE_TOLERANCE")) {
    opt.tolerance = std::atof(t);
  }
  if (const char* set = std::getenv("SCP_TRACE_SET")) {
    vertiplan::scp::Options probe;
    if (!ApplySettings(set, &probe)) return 2;
    const std::string list = set;
    opt.adjust_engine = [list](vertiplan::scp::Options* o) {
      ApplySettings(list, o);
    };
  }
  const auto out = vertiplan::missions::SolveCruiseDescent(spec, opt);
  std::printf(
      "it form radius     rho        acc max_defect conic_status  ipm  "
      "conic_ms kkt_dim kkt_nnz factor_nnz tolerance abandoned cost "
      "dyn_defect path_viol\n");
  int ipm = 0;
  for (const auto& h : out.scp.history) {
    ipm += h.subproblem_iterations;
    std::printf(
        "%2d %d%d   %.3e %+.3e %d   %.2e   %-13s %3d  %7.3f %7d %7ld %10ld "
        "%.1e %d %.9e %.2e %.2e\n",
        h.iteration, h.soft_defects, h.soft_path_rows, h.radius_factor, h.rho,
        h.accepted, h.max_defect,
        std::string(vertiplan::conic::ToString(h.subproblem_status)).c_str(),
        h.subproblem_iterations, 1e3 * h.subproblem_time_s,
        h.subproblem_kkt_dim, h.subproblem_kkt_nnz, h.subproblem_factor_nnz,
        h.subproblem_tolerance, h.subproblem_abandoned, h.cost,
        h.max_dynamics_defect, h.max_path_violation);
  }
  std::printf(
      "t at TOD %.1f s, terminal error %.2g m %.2g m/s, max bound violation "
      "(rel) %.2g, relaxation gap %.2g\n",
      out.transition_time_s, out.terminal_position_error_m,
      out.terminal_velocity_error_mps, out.certificate.max_bound_violation_rel,
      out.relaxation_gap);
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
