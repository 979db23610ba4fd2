// Prints the VTOL optimisation of docs/tiltwing.md: stages, per-phase table,
// certificate, timings.
//   vtol_report takeoff|landing [straight] [X Y Z]
// Environment: NINT = intervals per phase (comma list), PRINT = Ipopt print
// level, EXACT = exact Hessian ("pf": phases, full; default both), AD2 = the
// exact Hessian by nested AD (default: differences of Ad1 gradients), NODC = no
// divide and conquer, ENVBO = envelope back-off
// (fraction of each Table 4 bound), NBO = load-factor back-off (g), CLIMBBO =
// climb-gradient back-off (m/s), VOLBO = volume back-off (m), WARM = warm
// start of the refinement passes with the previous multipliers, at this
// initial barrier parameter, ORDER = MUMPS ordering (default 2, AMF), RATEINT =
// actuator rate and position bounds on the whole interpolants, SCALEDTERM =
// the warm-started passes stopped on the scaled KKT error alone.
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <sstream>

#include "solver/missions/vtol_landing.h"
#include "solver/missions/vtol_takeoff.h"

using namespace vertiplan;
int main(int argc, char** argv) {
  const bool landing = argc > 1 && std::strcmp(argv[1], "landing") == 0;
  const bool straight = argc > 2 && std::strcmp(argv[2], "straight") == 0;
  missions::VtolSolveOptions o;
  if (const char* s = std::getenv("NINT")) {
    std::stringstream ss(s);
    std::string tok;
    while (std::getline(ss, tok, ','))
      o.intervals.push_back(std::atoi(tok.c_str()));
  }
  if (const char* s = std::getenv("PRINT")) o.print_level = std::atoi(s);
  if (const char* s = std::getenv("EXACT")) {  // "pf": phases, full
    o.phase_exact_hessian = std::strchr(s, 'p') != nullptr;
    o.full_exact_hessian = std::strchr(s, 'f') != nullptr;
  }
  if (std::getenv("NODC")) o.divide_and_conquer = false;
  if (std::getenv("AD2")) o.differenced_hessian = false;
  if (std::getenv("REVHESS")) o.reverse_mode_hessian = true;
  if (const char* s = std::getenv("RATEW")) o.rate_penalty_w = std::atof(s);
  if (const char* s = std::getenv("MU")) o.mu_strategy = s;
  if (const char* s = std::getenv("ORDER")) o.mumps_pivot_order = std::atoi(s);
  if (const char* s = std::getenv("REFINE")) o.refine_passes = std::atoi(s);
  if (const char* s = std::getenv("MESHTOL")) o.mesh_tolerance = std::atof(s);
  if (const char* s = std::getenv("WARM")) {  // WARM=mu_init of the passes
    o.refine_warm_start = true;
    o.refine_warm_mu_init = std::atof(s);
  }
  if (std::getenv("SCALEDTERM")) o.refine_warm_scaled_termination = true;
  if (const char* s = std::getenv("BODYW"))
    o.body_rate_penalty_w = std::atof(s);
  if (const char* s = std::getenv("NBO"))
    o.row_backoff.load_factor_g = std::atof(s);
  if (const char* s = std::getenv("CLIMBBO"))
    o.row_backoff.climb_gradient_mps = std::atof(s);
  if (const char* s = std::getenv("VOLBO"))
    o.row_backoff.volume_m = std::atof(s);
  if (const char* s = std::getenv("ENVBO")) o.envelope_backoff = std::atof(s);
  if (const char* s = std::getenv("RATEBO"))
    o.row_backoff.rate_fraction = std::atof(s);
  if (std::getenv("RATEINT")) o.bound_actuator_interpolants = true;
  if (const char* s = std::getenv("PHASEIT"))
    o.phase_max_iterations = std::atoi(s);
  const auto kind = straight ? missions::VtolGuessKind::kStraightLine
                             : missions::VtolGuessKind::kFlown;
  missions::VtolResult r;
  if (landing) {
    missions::VtolLandingSpec spec;
    r = missions::SolveVtolLanding(spec, o, kind);
  } else {
    missions::VtolTakeoffSpec spec;
    if (argc > 5) {
      spec.waypoint_n = {std::atof(argv[3]), std::atof(argv[4]),
                         std::atof(argv[5])};
    }
    r = missions::SolveVtolTakeoff(spec, o, kind);
  }
  std::printf("status %s: %s\n", missions::ToString(r.status),
              r.message.c_str());
  for (const auto& s : r.stages) {
    std::printf(
        "  stage %-16s %-18s it %4d obj %.6g end_viol %.3g  %.2f s  "
        "(%d vars, %d cons)\n",
        s.name.c_str(), nlp::ToString(s.status).c_str(), s.iterations,
        s.objective, s.end_violation, s.seconds, s.variables, s.constraints);
  }
  std::printf(
      "| phase | t [s] | duration [s] | energy [kWh] | [MJ] | flown "
      "[MJ] | avg P [kW] | peak P [kW] | max wing alpha [deg] | "
      "stall [s] |\n");
  for (const auto& p : r.phases) {
    std::printf(
        "| %s | %.2f-%.2f | %.2f | %.3f | %.3f | %.3f | %.1f | %.1f | "
        "%.1f | %.1f |\n",
        p.name.c_str(), p.t0_s, p.tf_s, p.duration_s(), p.energy_kwh(),
        p.energy_j / 1e6, p.energy_flown_j / 1e6, p.average_power_w / 1e3,
        p.peak_power_w / 1e3, p.max_wing_alpha_rad * 57.2958, p.stall_seconds);
  }
  for (const auto& mp : r.mesh_passes) {
    std::printf(
        "  mesh pass %d: %s it %d, obj %.17g, max error %.3g, intervals",
        mp.pass, nlp::ToString(mp.status).c_str(), mp.nlp_iterations,
        mp.objective, mp.max_error);
    for (int n : mp.intervals) std::printf(" %d", n);
    std::printf(", %.1f s\n", mp.solve_seconds);
  }
  if (r.trajectory.num_phases() > 0) {
    std::printf("intervals:");
    for (const auto& ph : r.trajectory.phases)
      std::printf(" %d", ph.num_nodes() - 1);
    std::printf("\n");
  }
  std::printf("total %.4f MJ (guess %.4f MJ)\n", r.energy_j / 1e6,
              r.guess_energy_j / 1e6);
  {
    // Bitwise fingerprint of the plan (FNV-1a over every double), for
    // run-to-run determinism checks.
    std::uint64_t h = 1469598103934665603ull;
    auto mix = [&h](const double* d, Eigen::Index n) {
      const auto* b = reinterpret_cast<const unsigned char*>(d);
      for (Eigen::Index i = 0; i < n * 8; ++i) {
        h ^= b[i];
        h *= 1099511628211ull;
      }
    };
    for (const auto& ph : r.trajectory.phases) {
      mix(ph.t.data(), ph.t.size());
      mix(ph.x.data(), ph.x.size());
      mix(ph.u.data(), ph.u.size());
      mix(ph.u_mid.data(), ph.u_mid.size());
    }
    std::printf("fingerprint %016llx, objective %.17g\n",
                static_cast<unsigned long long>(h),
                r.stages.empty() ? 0.0 : r.stages.back().objective);
  }
  if (const char* path = std::getenv("DUMP")) {
    // Mesh points (Hermite-Simpson midpoint controls in u_mid): t, x, u.
    if (FILE* f = std::fopen(path, "w")) {
      for (int p = 0; p < r.trajectory.num_phases(); ++p) {
        const auto& ph = r.trajectory.phases[p];
        for (int k = 0; k < ph.num_nodes(); ++k) {
          std::fprintf(f, "%d %.4f", p, ph.t[k]);
          for (int i = 0; i < ph.x.rows(); ++i)
            std::fprintf(f, " %.5g", ph.x(i, k));
          for (int i = 0; i < ph.u.rows(); ++i)
            std::fprintf(f, " %.5g", ph.u(i, k));
          for (int i = 0; i < ph.u.rows(); ++i) {
            std::fprintf(f, " %.5g",
                         k + 1 < ph.num_nodes() && ph.u_mid.cols() > k
                             ? ph.u_mid(i, k)
                             : 0.0);
          }
          std::fprintf(f, "\n");
        }
      }
      std::fclose(f);
    }
  }
  const auto& c = r.certificate;
  std::printf(
      "certificate %s: defect %.3g (%s), violation %.3g (%s), volume "
      "%.3g m, end %.3g (%s), stall alpha %.2f deg, %d points\n",
      c.passed ? "passed" : "FAILED", c.max_defect, c.worst_defect.c_str(),
      c.max_violation, c.worst_violation.c_str(), c.max_volume_violation_m,
      c.max_end_violation, c.worst_end.c_str(), c.stall_alpha_rad * 57.2958,
      c.dense_points);
  std::printf(
      "times: guess %.2f s, phases %.2f s, full %.2f s, certificate "
      "%.2f s, total %.2f s\n",
      r.times.guess_s, r.times.phases_s, r.times.full_s, r.times.certificate_s,
      r.times.total_s);
  return missions::IsSolved(r.status) ? 0 : 1;
}
