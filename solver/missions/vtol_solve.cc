#include "solver/missions/vtol_solve.h"

#include <cmath>
#include <exception>
#include <memory>

#include "solver/missions/vtol_end_penalty.h"
#include "solver/nlp/ocp_solve.h"

namespace vertiplan::missions {
namespace {

namespace m = models;
using Clock = std::chrono::steady_clock;

double Seconds(Clock::time_point a) {
  return std::chrono::duration<double>(Clock::now() - a).count();
}

VtolStatus FromNlp(nlp::Status s) {
  switch (s) {
    case nlp::Status::kSolved:
    case nlp::Status::kSolvedAcceptable:
      return VtolStatus::kSolved;
    case nlp::Status::kInvalidInput:
      return VtolStatus::kInvalidInput;
    case nlp::Status::kCancelled:
      return VtolStatus::kCancelled;
    case nlp::Status::kTimeLimit:
      return VtolStatus::kTimeLimit;
    default:
      return VtolStatus::kNotConverged;
  }
}

// Scales from the guess: the largest magnitude of each state, floored.
void ScaleFromGuess(const std::vector<ocp::PhaseTrajectory>& guesses,
                    ocp::MultiPhaseProblem* prob) {
  Eigen::VectorXd s = VtolStateScaleFloor();
  for (const auto& g : guesses) {
    s = s.cwiseMax(g.x.cwiseAbs().rowwise().maxCoeff());
  }
  for (auto& ph : prob->phases) ph.state_scale = s;
}

double GuessEnergy(const m::TiltwingModel& model,
                   const std::vector<ocp::PhaseTrajectory>& guesses) {
  double e = 0.0;
  for (const auto& g : guesses) {
    for (int k = 0; k + 1 < g.num_nodes(); ++k) {
      const double pa =
          model.Loads<double>(g.x.col(k), g.u.col(k)).electric_power;
      const double pb =
          model.Loads<double>(g.x.col(k + 1), g.u.col(k + 1)).electric_power;
      e += 0.5 * (pa + pb) * (g.t[k + 1] - g.t[k]);
    }
  }
  return e;
}

nlp::OcpSolveOptions SolveOptions(const VtolSolveOptions& o, double tol,
                                  int max_iter, bool exact,
                                  std::vector<int> intervals) {
  nlp::OcpSolveOptions so;
  so.settings.tolerance = tol;
  so.settings.constraint_tolerance = tol;
  so.settings.acceptable_tolerance = 10.0 * tol;
  so.settings.max_iterations = max_iter;
  so.settings.print_level = o.print_level;
  so.settings.exact_hessian = exact;
  so.settings.differenced_hessian = o.differenced_hessian;
  so.settings.reverse_mode_hessian = o.reverse_mode_hessian;
  so.settings.bound_control_interpolant = o.bound_actuator_interpolants;
  if (o.bound_actuator_interpolants) {
    for (int i = 0; i < models::kNumActuators; ++i) {
      so.settings.bound_integrator_states.emplace_back(models::kActuator0 + i,
                                                       i);
    }
  }
  so.settings.mu_strategy = o.mu_strategy;
  so.settings.mumps_pivot_order = o.mumps_pivot_order;
  so.settings.cancel = o.cancel;
  so.settings.deadline = o.deadline;
  so.refine = false;
  so.initial_intervals = std::move(intervals);
  return so;
}

}  // namespace

const char* ToString(VtolStatus s) {
  switch (s) {
    case VtolStatus::kSolved:
      return "solved";
    case VtolStatus::kNotCertified:
      return "not_certified";
    case VtolStatus::kNotConverged:
      return "not_converged";
    case VtolStatus::kInvalidInput:
      return "invalid_input";
    case VtolStatus::kCancelled:
      return "cancelled";
    case VtolStatus::kTimeLimit:
      return "time_limit";
    case VtolStatus::kFailed:
      return "failed";
  }
  return "unknown";
}

std::string VtolSolveOptions::Validate(int num_phases) const {
  if (!intervals.empty()) {
    if (static_cast<int>(intervals.size()) != num_phases) {
      return "intervals: empty or one entry per phase";
    }
    for (int n : intervals) {
      if (n < 2 || n > 500) return "intervals: every entry in [2, 500]";
    }
  }
  if (!(phase_tolerance > 0)) return "phase_tolerance: must be > 0";
  if (!(full_tolerance > 0)) return "full_tolerance: must be > 0";
  if (phase_max_iterations < 1) return "phase_max_iterations: must be >= 1";
  if (full_max_iterations < 1) return "full_max_iterations: must be >= 1";
  if (!(penalty_weight > 0)) return "penalty_weight: must be > 0";
  if (refine_passes < 0 || refine_passes > 10) {
    return "refine_passes: must be in [0, 10]";
  }
  if (!(mesh_tolerance > 0)) return "mesh_tolerance: must be > 0";
  if (!(refine_warm_mu_init > 0)) return "refine_warm_mu_init: must be > 0";
  if (mumps_pivot_order < 0 || mumps_pivot_order > 7 ||
      mumps_pivot_order == 1) {
    return "mumps_pivot_order: must be 0 or 2..7";
  }
  if (!(rate_penalty_w >= 0)) return "rate_penalty_w: must be >= 0";
  if (!(body_rate_penalty_w >= 0)) {
    return "body_rate_penalty_w: must be >= 0";
  }
  if (!(envelope_backoff >= 0 && envelope_backoff <= 0.1)) {
    return "envelope_backoff: must be in [0, 0.1]";
  }
  if (!(row_backoff.load_factor_g >= 0 && row_backoff.load_factor_g <= 0.1)) {
    return "row_backoff.load_factor_g: must be in [0, 0.1]";
  }
  if (!(row_backoff.climb_gradient_mps >= 0 &&
        row_backoff.climb_gradient_mps <= 1.0)) {
    return "row_backoff.climb_gradient_mps: must be in [0, 1]";
  }
  if (!(row_backoff.volume_m >= 0 && row_backoff.volume_m <= 5.0)) {
    return "row_backoff.volume_m: must be in [0, 5]";
  }
  if (!(row_backoff.rate_fraction >= 0 && row_backoff.rate_fraction <= 0.1)) {
    return "row_backoff.rate_fraction: must be in [0, 0.1]";
  }
  if (print_level < 0 || print_level > 12) {
    return "print_level: must be in [0, 12]";
  }
  if (std::string m = certificate.Validate(); !m.empty()) {
    return "certificate." + m;
  }
  return "";
}

VtolResult SolveVtolMission(const VtolMission& mission,
                            const std::vector<ocp::PhaseTrajectory>& guesses,
                            const VtolSolveOptions& options) {
  VtolResult out;
  const Clock::time_point start = Clock::now();
  try {
    if (std::string e = mission.Validate(); !e.empty()) {
      out.status = VtolStatus::kInvalidInput;
      out.message = "mission." + e;
      return out;
    }
    const int np = static_cast<int>(mission.phases.size());
    if (std::string e = options.Validate(np); !e.empty()) {
      out.status = VtolStatus::kInvalidInput;
      out.message = "options." + e;
      return out;
    }
    if (static_cast<int>(guesses.size()) != np) {
      out.status = VtolStatus::kInvalidInput;
      out.message = "guesses: one per phase";
      return out;
    }
    auto model = std::make_shared<const m::TiltwingModel>(mission.vehicle);
    out.guess_energy_j = GuessEnergy(*model, guesses);
    ocp::MultiPhaseProblem full = BuildVtolProblem(
        mission, model, options.rate_penalty_w, options.body_rate_penalty_w,
        options.envelope_backoff, options.row_backoff);
    ScaleFromGuess(guesses, &full);
    std::vector<int> intervals = options.intervals;
    if (intervals.empty()) intervals.assign(np, 12);

    ocp::Trajectory start_guess;
    start_guess.control_interpolation =
        ocp::ControlInterpolation::kPiecewiseLinear;
    for (const auto& g : guesses) start_guess.phases.push_back(g);
    bool near = false;
    if (options.divide_and_conquer) {
      const Clock::time_point t_ph = Clock::now();
      ocp::Trajectory joined;
      joined.control_interpolation = ocp::ControlInterpolation::kHermiteSimpson;
      Eigen::VectorXd x_end;
      double t_end = 0.0;
      for (int p = 0; p < np; ++p) {
        ocp::MultiPhaseProblem one;
        one.name = full.name + "/" + full.phases[p].name;
        one.initial_time = t_end;
        ocp::Phase ph = full.phases[p];
        if (p == 0) {
          ph.initial = full.phases[0].initial;
        } else {
          ph.initial = ocp::BoundaryCondition::Fixed(x_end);
        }
        // End conditions the guess misses become soft; met ones stay hard.
        const Eigen::VectorXd gf =
            (p == 0 ? guesses[p] : JoinGuess(guesses[p], x_end))
                .x.col(guesses[p].num_nodes() - 1);
        for (int j = 0; j < ph.num_states(); ++j) {
          const double lo = ph.final.lower[j], hi = ph.final.upper[j];
          const double tol = 1e-6 * std::max(1.0, ph.state_scale[j]);
          if (gf[j] < lo - tol || gf[j] > hi + tol) {
            ph.final.lower[j] = -std::numeric_limits<double>::infinity();
            ph.final.upper[j] = std::numeric_limits<double>::infinity();
          }
        }
        one.phases.push_back(ph);
        ocp::Trajectory g1;
        g1.control_interpolation = ocp::ControlInterpolation::kPiecewiseLinear;
        g1.phases.push_back(p == 0 ? guesses[p] : JoinGuess(guesses[p], x_end));
        nlp::OcpSolveOptions so = SolveOptions(
            options, options.phase_tolerance, options.phase_max_iterations,
            options.phase_exact_hessian, {intervals[p]});
        auto penalty = std::make_shared<VtolEndPenalty>(
            ph.num_states(), mission.phases[p].end_targets,
            options.penalty_weight);
        so.endpoint_costs = {penalty};
        const Clock::time_point t1 = Clock::now();
        nlp::OcpSolveResult r = nlp::SolveOcp(one, g1, so);
        VtolStage stage;
        stage.name = "phase " + std::to_string(p + 1) + " alone";
        stage.status = r.refinement.final.status;
        stage.iterations = r.refinement.final.iterations;
        stage.objective = r.refinement.final.objective;
        stage.seconds = Seconds(t1);
        stage.variables = r.refinement.final.num_variables;
        stage.constraints = r.refinement.final.num_constraints;
        if (!r.trajectory.phases.empty()) {
          const auto& pt = r.trajectory.phases[0];
          stage.end_violation =
              penalty->MaxScaledViolation(pt.x.col(pt.num_nodes() - 1));
        }
        out.stages.push_back(stage);
        if (r.trajectory.phases.empty() ||
            !r.trajectory.phases[0].x.allFinite()) {
          out.status = FromNlp(r.refinement.final.status);
          if (out.status == VtolStatus::kSolved)
            out.status = VtolStatus::kFailed;
          out.message = stage.name + ": " + r.refinement.message;
          out.times.phases_s = Seconds(t_ph);
          out.times.total_s = Seconds(start);
          return out;
        }
        if (stage.status == nlp::Status::kCancelled ||
            stage.status == nlp::Status::kTimeLimit) {
          out.status = FromNlp(stage.status);
          out.message = stage.name + ": " + r.refinement.final.message;
          out.times.total_s = Seconds(start);
          return out;
        }
        const auto& pt = r.trajectory.phases[0];
        x_end = pt.x.col(pt.num_nodes() - 1);
        t_end = pt.end_time();
        joined.phases.push_back(pt);
      }
      out.times.phases_s = Seconds(t_ph);
      start_guess = joined;
      near = true;
    }

    const Clock::time_point t_full = Clock::now();
    nlp::OcpSolveOptions so = SolveOptions(
        options, options.full_tolerance, options.full_max_iterations,
        options.full_exact_hessian, intervals);
    so.near_solution = near;
    if (options.refine_passes > 0) {
      so.refine = true;
      so.mesh.max_passes = options.refine_passes + 1;
      so.mesh.tolerance = options.mesh_tolerance;
      so.mesh.warm_start_duals = options.refine_warm_start;
      so.settings.warm_start_mu_init = options.refine_warm_mu_init;
      so.settings.warm_start_scaled_termination =
          options.refine_warm_scaled_termination;
    }
    nlp::OcpSolveResult r = nlp::SolveOcp(full, start_guess, so);
    out.times.full_s = Seconds(t_full);
    VtolStage stage;
    stage.name = "full";
    stage.status = r.refinement.final.status;
    // All passes when the mesh is refined (the certificate judges the mesh).
    stage.iterations =
        std::max(r.refinement.total_iterations, r.refinement.final.iterations);
    stage.objective = r.refinement.final.objective;
    stage.seconds = out.times.full_s;
    stage.variables = r.refinement.final.num_variables;
    stage.constraints = r.refinement.final.num_constraints;
    out.stages.push_back(stage);
    out.history = r.refinement.final.history;
    out.mesh_passes = r.refinement.passes;
    out.mesh_converged = options.refine_passes > 0 && r.refinement.is_solved();
    out.trajectory = r.trajectory;
    out.status = FromNlp(r.refinement.final.status);
    out.message = "full: " + std::string(nlp::ToString(stage.status)) +
                  (r.refinement.final.message.empty()
                       ? ""
                       : " (" + r.refinement.final.message + ")");
    if (options.refine_passes > 0 && !out.mesh_converged &&
        nlp::IsSolved(stage.status)) {
      out.message += "; " + r.refinement.message;
    }
    const auto& sol = r.refinement.final.solution;
    if (!sol.phases.empty() && r.trajectory.num_phases() == np) {
      const Clock::time_point t_c = Clock::now();
      out.certificate =
          CertifyVtol(mission, full, sol, options.certificate, &out.phases);
      out.times.certificate_s = Seconds(t_c);
      for (const auto& s : out.phases) out.energy_j += s.energy_j;
      if (out.status == VtolStatus::kSolved && !out.certificate.passed) {
        out.status = VtolStatus::kNotCertified;
      }
      out.message += out.certificate.passed
                         ? "; certified"
                         : "; certificate: " + out.certificate.message;
    }
  } catch (const std::exception& e) {
    out.status = VtolStatus::kFailed;
    out.message = std::string("exception: ") + e.what();
  }
  out.times.total_s = Seconds(start);
  return out;
}

}  // namespace vertiplan::missions
