#include "solver/missions/cruise_descent_solve.h"

#include <cmath>
#include <limits>
#include <memory>

#include "solver/guess/remesh.h"
#include "solver/transcription/first_order_hold.h"
#include "solver/transcription/trapezoidal.h"

namespace vertiplan::missions {

std::string_view ToString(TranscriptionKind kind) {
  return kind == TranscriptionKind::kTrapezoidal ? "trapezoidal"
                                                 : "first_order_hold";
}

std::string CruiseDescentSolveOptions::Validate() const {
  if (max_iterations < 1) return "max_iterations: must be >= 1";
  if (!(radius_factor > 0)) return "radius_factor: must be > 0";
  if (tolerance && !(*tolerance > 0)) return "tolerance: must be > 0";
  return conic.Validate();
}

ocp::MultiPhaseProblem WithoutImpliedControlBounds(
    const ocp::MultiPhaseProblem& problem, bool relaxed) {
  constexpr double kInf = std::numeric_limits<double>::infinity();
  ocp::MultiPhaseProblem out = problem;
  for (ocp::Phase& ph : out.phases) {
    // Problem 5: ||(u1, u2)|| <= Tmax bounds u1 and u2 above and u1 below,
    // and the pitch rows |u1| <= tan(theta_max) u2 give u2 >= 0. Problem 4:
    // u1^2 + u2^2 <= u3 <= Tmax^2 (the upper bound on u3 stays) does the
    // same, and u3 >= 0.
    for (int j = 0; j < 2; ++j) {
      ph.control_lower[j] = -kInf;
      ph.control_upper[j] = kInf;
    }
    if (relaxed) ph.control_lower[2] = -kInf;
  }
  return out;
}

CruiseDescentOutcome SolveCruiseDescent(const CruiseDescentSpec& spec,
                                        const CruiseDescentSolveOptions& opt,
                                        const scp::Control& control) {
  CruiseDescentOutcome out;
  out.transcription = opt.transcription_or_default();
  std::string err = spec.Validate();
  if (err.empty()) err = opt.Validate();
  if (!err.empty()) {
    out.scp.status = scp::Status::kInvalidInput;
    out.scp.message = err;
    out.certificate.message = "not verified: invalid input";
    return out;
  }
  const CruiseDescentSetup setup = BuildCruiseDescent(spec);
  const bool relaxed = spec.convexification == Convexification::kRelaxed;
  // Robust mode: the SCP sees the problem without the control bounds that
  // its cones imply (fewer subproblem rows, the same feasible set); the
  // certificate checks the full problem. The paper mode keeps them all.
  const ocp::MultiPhaseProblem scp_problem =
      opt.mode == scp::Mode::kRobust
          ? WithoutImpliedControlBounds(setup.problem, relaxed)
          : setup.problem;
  std::unique_ptr<transcription::Transcription> tr;
  if (out.transcription == TranscriptionKind::kTrapezoidal) {
    tr = std::make_unique<transcription::Trapezoidal>(scp_problem, setup.mesh);
  } else {
    tr = std::make_unique<transcription::FirstOrderHold>(scp_problem,
                                                         setup.mesh);
  }
  scp::Options so;
  so.mode = opt.mode;
  so.max_iterations = opt.max_iterations;
  so.radius_factor = opt.radius_factor;
  so.trust_region_state = setup.trust_region_state;
  so.trust_region_duration = setup.trust_region_duration;
  so.tolerance_state = setup.tolerance_state;
  so.tolerance_duration = setup.tolerance_duration;
  if (opt.tolerance) {
    for (auto& t : so.tolerance_state) t.setConstant(*opt.tolerance);
    for (auto& t : so.tolerance_duration) t = *opt.tolerance;
  }
  so.conic = opt.conic;
  if (opt.exact_subproblems) {
    so.inexact_defect_fraction = 0.0;
    so.nearly_infeasible_min_iterations = 0;
  }
  if (opt.adjust_engine) opt.adjust_engine(&so);
  scp::Control ctl = control;
  if (relaxed && !ctl.diagnostic) {
    ctl.diagnostic = [&](const Eigen::VectorXd& z) {
      return RelaxationGap(tr->ToTrajectory(z), spec.thrust_max_n);
    };
  }
  ocp::Trajectory guess = setup.guess;
  if (opt.warm_start != nullptr) {
    out.warm_start_message = guess::RemeshOnto(*opt.warm_start, &guess);
    out.warm_started = out.warm_start_message.empty();
  }
  out.scp = scp::Solve(*tr, tr->FromTrajectory(guess), so, ctl);
  if (!scp::HasIterate(out.scp.status)) {
    out.certificate.message = "not verified: " + out.scp.message;
    return out;
  }
  const ocp::Trajectory& traj = out.scp.trajectory;
  verify::VerifyOptions vo;
  out.certificate = verify::Verify(setup.problem, traj, vo);
  const Eigen::VectorXd& e = out.certificate.terminal_error;
  if (e.size() == 4) {
    out.terminal_position_error_m = std::hypot(e[0], e[1]);
    out.terminal_velocity_error_mps = std::hypot(e[2], e[3]);
  }
  out.certified = out.certificate.passed &&
                  out.terminal_position_error_m < 1.0 &&
                  out.terminal_velocity_error_mps < 0.1;
  if (out.certificate.passed && !out.certified) {
    out.certificate.message = "terminal error above 1 m or 0.1 m/s";
  }
  if (relaxed) {
    out.relaxation_gap = RelaxationGap(traj, spec.thrust_max_n);
    out.relaxation_lossless = out.relaxation_gap <= 1e-6;
  }
  // Integral of T^2 = u1^2 + u2^2 by the trapezoid rule on the nodes.
  for (const ocp::PhaseTrajectory& ph : traj.phases) {
    for (int k = 1; k < ph.num_nodes(); ++k) {
      const double a = ph.u.col(k - 1).head(2).squaredNorm();
      const double b = ph.u.col(k).head(2).squaredNorm();
      out.thrust_squared_integral += 0.5 * (ph.t[k] - ph.t[k - 1]) * (a + b);
    }
  }
  out.transition_time_s = traj.phases[0].end_time();
  return out;
}

}  // namespace vertiplan::missions
