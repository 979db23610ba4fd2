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
#include "solver/scp/engine.h"
#include "solver/transcription/trapezoidal.h"

using vertiplan::missions::CruiseDescentNlpOptions;
using vertiplan::missions::CruiseDescentNlpResult;
using vertiplan::missions::CruiseDescentSpec;
using vertiplan::missions::SolveCruiseDescentNlp;

namespace {

struct ScpRun {
  vertiplan::scp::Result result;
  double thrust_squared = 0.0;
};

// The SCP engine on the paper's Problem 5 (QP in (u1, u2)), paper mesh,
// straight-line guess, robust mode defaults.
ScpRun RunScp(const CruiseDescentSpec& spec) {
  const auto setup = vertiplan::missions::BuildCruiseDescent(spec);
  vertiplan::transcription::Trapezoidal tr(setup.problem, setup.mesh);
  vertiplan::scp::Options o;
  o.trust_region_state = setup.trust_region_state;
  o.trust_region_duration = setup.trust_region_duration;
  o.tolerance_state = setup.tolerance_state;
  o.tolerance_duration = setup.tolerance_duration;
  ScpRun run;
  run.result = vertiplan::scp::Solve(tr, tr.FromTrajectory(setup.guess), o);
  run.thrust_squared =
      vertiplan::missions::ThrustSquaredIntegral(run.result.trajectory, false);
  return run;
}

std::string FormatVec(const Eigen::VectorXd& v) {
  std::string s = "[";
  char buf[32];
  for (int i = 0; i < v.size(); ++i) {
    std::snprintf(buf, sizeof buf, "%s%.2g", i ? " " : "", v[i]);
    s += buf;
  }
  return s + "]";
}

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
      std::printf(
          "  certificate: %s; terminal error %s; bound violation %.1e (%s)\n",
          r.certificate.message.c_str(),
          FormatVec(r.certificate.terminal_error).c_str(),
          r.certificate.max_bound_violation_rel,
          r.certificate.worst_constraint.c_str());
    }
  }
  // SCP against NLP on the same scenario in the same run. "nlp_trap_same"
  // uses SCP's discretisation (trapezoidal, paper mesh, no refinement).
  std::printf("\n%-9s %-22s %-10s %-8s %-6s %-13s %-9s %-9s\n", "scenario",
              "method", "status", "median_s", "ratio", "iterations",
              "int_T2_dt", "t_transit");
  for (int scenario = 1; scenario <= 2; ++scenario) {
    const CruiseDescentSpec spec = scenario == 1
                                       ? CruiseDescentSpec::Scenario1()
                                       : CruiseDescentSpec::Scenario2();
    std::vector<double> times;
    ScpRun scp;
    for (int k = 0; k < reps; ++k) {
      const auto t0 = std::chrono::steady_clock::now();
      scp = RunScp(spec);
      times.push_back(
          std::chrono::duration<double>(std::chrono::steady_clock::now() - t0)
              .count());
    }
    const double base = Median(times);
    std::printf("%-9d %-22s %-10s %-8.3f %-6.2f %-13d %-9.5e %-9.2f\n",
                scenario, "scp",
                std::string(vertiplan::scp::ToString(scp.result.status))
                    .substr(0, 10)
                    .c_str(),
                base, 1.0, scp.result.iterations, scp.thrust_squared,
                scp.result.trajectory.num_phases()
                    ? scp.result.trajectory.phases[0].duration()
                    : 0.0);
    struct Variant {
      const char* name;
      CruiseDescentNlpOptions opt;
    };
    std::vector<Variant> variants(4);
    variants[0].name = "nlp_trap_same_mesh";
    variants[0].opt.settings.scheme =
        vertiplan::transcription::CollocationScheme::kTrapezoidal;
    variants[0].opt.refine = false;
    variants[0].opt.cruise_intervals = spec.cruise_segments;
    variants[0].opt.descent_intervals = spec.descent_segments;
    variants[1].name = "nlp_hs_tol1e-4";
    variants[1].opt.mesh.tolerance = 1e-4;
    variants[2].name = "nlp_hs_tol1e-4_from_scp";
    variants[2].opt.mesh.tolerance = 1e-4;
    variants[2].opt.warm_start = &scp.result.trajectory;
    variants[3].name = "nlp_trap_same_from_scp";
    variants[3].opt = variants[0].opt;
    variants[3].opt.warm_start = &scp.result.trajectory;
    for (auto& v : variants) {
      if (v.opt.warm_start != nullptr &&
          scp.result.trajectory.num_phases() != 2)
        continue;
      times.clear();
      CruiseDescentNlpResult r;
      for (int k = 0; k < reps; ++k) {
        const auto t0 = std::chrono::steady_clock::now();
        r = SolveCruiseDescentNlp(spec, v.opt);
        times.push_back(
            std::chrono::duration<double>(std::chrono::steady_clock::now() - t0)
                .count());
      }
      const double med = Median(times);
      std::printf("%-9d %-22s %-10s %-8.3f %-6.2f %-13d %-9.5e %-9.2f\n",
                  scenario, v.name,
                  ToString(r.refinement.status).substr(0, 10).c_str(), med,
                  med / base, r.refinement.total_iterations,
                  r.thrust_squared_integral, r.transition_time);
    }
  }
  return 0;
}
