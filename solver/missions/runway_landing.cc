#include "solver/missions/runway_landing.h"

#include <cmath>
#include <cstdio>
#include <limits>
#include <utility>

#include "solver/models/rcam_trim.h"

namespace vertiplan::missions {
namespace {

using I = models::RcamIndex;
constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kDeg = M_PI / 180.0;

Eigen::VectorXd StateScale() {
  Eigen::VectorXd s(I::kNumStates);
  // About twice each state's operating range: the trust-region penalty (45)
  // and the tolerances act on these units. Much smaller scales make xPTR
  // crawl (tiny steps per iteration); much larger ones make it diverge.
  s << 20000.0, 20000.0, 2000.0, 80.0, 16.0, 40.0, 1.0, 1.0, 6.0, 0.7, 0.7, 0.7,
      0.34;
  return s;
}

Eigen::VectorXd ControlScale() {
  Eigen::VectorXd s(I::kNumControls);
  s << 1.74, 1.2, 2.1, 0.34;
  return s;
}

ocp::Phase BasePhase(const RunwayLandingSpec& spec,
                     const std::shared_ptr<const models::Rcam>& model) {
  const RunwayLandingLimits& L = spec.limits;
  ocp::Phase ph;
  ph.model = model;
  ph.parameters = Eigen::VectorXd(0);
  ph.state_lower = Eigen::VectorXd::Constant(I::kNumStates, -kInf);
  ph.state_upper = Eigen::VectorXd::Constant(I::kNumStates, kInf);
  ph.state_upper[I::kPd] = 0.0;  // (8) altitude >= 0
  ph.state_lower.segment(I::kU, 3) = L.v_min;
  ph.state_upper.segment(I::kU, 3) = L.v_max;
  ph.state_lower[I::kPhi] = -L.roll_max_rad;
  ph.state_upper[I::kPhi] = L.roll_max_rad;
  ph.state_lower[I::kTheta] = -L.pitch_max_rad;
  ph.state_upper[I::kTheta] = L.pitch_max_rad;
  ph.state_lower.segment(I::kP, 3).setConstant(-L.rate_max_radps);
  ph.state_upper.segment(I::kP, 3).setConstant(L.rate_max_radps);
  ph.state_lower[I::kDeltaT] = L.throttle_min;
  ph.state_upper[I::kDeltaT] = L.throttle_max;
  ph.control_lower = L.u_min;
  ph.control_upper = L.u_max;
  // (11) angle of attack: u tan(a_min) <= w <= u tan(a_max).
  ocp::LinearPathConstraint aoa;
  aoa.name = "angle_of_attack";
  aoa.Cx = Eigen::MatrixXd::Zero(2, I::kNumStates);
  aoa.Cu = Eigen::MatrixXd::Zero(2, I::kNumControls);
  aoa.Cx(0, I::kW) = 1.0;
  aoa.Cx(0, I::kU) = -std::tan(L.alpha_max_rad);
  aoa.Cx(1, I::kW) = -1.0;
  aoa.Cx(1, I::kU) = std::tan(L.alpha_min_rad);
  aoa.lower = Eigen::Vector2d(-kInf, -kInf);
  aoa.upper = Eigen::Vector2d(0.0, 0.0);
  ph.linear_constraints.push_back(aoa);
  // (13b) throttle rate: (eta_T - delta_T) / tau_T in [-rate, rate].
  ocp::LinearPathConstraint rate;
  rate.name = "throttle_rate";
  rate.Cx = Eigen::MatrixXd::Zero(1, I::kNumStates);
  rate.Cu = Eigen::MatrixXd::Zero(1, I::kNumControls);
  const double tau = spec.model.engine_time_constant_s;
  rate.Cx(0, I::kDeltaT) = -1.0 / tau;
  rate.Cu(0, I::kThrottleCmd) = 1.0 / tau;
  rate.lower = Eigen::VectorXd::Constant(1, -L.throttle_rate_max);
  rate.upper = Eigen::VectorXd::Constant(1, L.throttle_rate_max);
  ph.linear_constraints.push_back(rate);
  for (size_t i = 0; i < spec.obstacles.size(); ++i) {
    ph.nonconvex_constraints.push_back(std::make_shared<ObstacleConstraint>(
        "obstacle_" + std::to_string(i), spec.obstacles[i].H(),
        spec.obstacles[i].center_m));
  }
  ph.initial = ocp::BoundaryCondition::Free(I::kNumStates);
  ph.final = ocp::BoundaryCondition::Free(I::kNumStates);
  ph.state_scale = StateScale();
  ph.control_scale = ControlScale();
  return ph;
}

ocp::LinearPathConstraint AlignmentRows(const AlignmentCone& c) {
  ocp::LinearPathConstraint a;
  a.name = "runway_alignment";
  a.Cx = Eigen::MatrixXd::Zero(5, I::kNumStates);
  a.Cu = Eigen::MatrixXd::Zero(5, I::kNumControls);
  a.Cx(0, I::kPe) = -1.0;
  a.Cx(0, I::kPn) = std::tan(c.lat_max_rad);
  a.Cx(1, I::kPe) = 1.0;
  a.Cx(1, I::kPn) = -std::tan(c.lat_min_rad);
  a.Cx(2, I::kPd) = -1.0;
  a.Cx(2, I::kPn) = std::tan(c.ver_max_rad);
  a.Cx(3, I::kPd) = 1.0;
  a.Cx(3, I::kPn) = -std::tan(c.ver_min_rad);
  a.Cx(4, I::kPd) = -1.0;  // -pD <= h_c
  a.lower = Eigen::VectorXd::Constant(5, -kInf);
  a.upper = Eigen::VectorXd::Zero(5);
  a.upper[4] = c.trigger_altitude_m;
  return a;
}

}  // namespace

scp::PtrOptions DefaultPtrOptions() {
  scp::PtrOptions o;
  o.max_substep_s = 0.5;
  return o;
}

std::string_view ToString(AlignmentMode mode) {
  switch (mode) {
    case AlignmentMode::kTwoPhase:
      return "two_phase";
    case AlignmentMode::kStateTriggered:
      return "state_triggered";
    case AlignmentMode::kNone:
      return "none";
  }
  return "unknown";
}

std::string_view ToString(PtrRules rules) {
  switch (rules) {
    case PtrRules::kPaperThenRobust:
      return "paper_then_robust";
    case PtrRules::kRobust:
      return "robust";
    case PtrRules::kPaper:
      return "paper";
  }
  return "unknown";
}

bool ParsePtrRules(std::string_view name, PtrRules* rules) {
  for (PtrRules r :
       {PtrRules::kPaperThenRobust, PtrRules::kRobust, PtrRules::kPaper}) {
    if (name == ToString(r)) {
      *rules = r;
      return true;
    }
  }
  return false;
}

Eigen::Matrix3d Obstacle::H() const {
  if (kind == Kind::kEllipsoid) return shape;
  Eigen::Matrix3d h = Eigen::Matrix3d::Zero();
  h(0, 0) = h(1, 1) = 1.0 / radius_m;
  return h;
}

std::string RunwayLandingSpec::Validate() const {
  if (!position_m.allFinite() || !velocity_mps.allFinite() ||
      !euler_rad.allFinite() || !rates_radps.allFinite() ||
      !wind_ned_mps.allFinite()) {
    return "initial state and wind: must be finite";
  }
  if (!(position_m[2] < 0.0))
    return "position_m[2]: must be < 0 (above the ground)";
  if (!(velocity_mps[0] > 0.0)) return "velocity_mps[0]: must be > 0";
  if (base_segments < 2 || base_segments > 200)
    return "base_segments: must lie in [2, 200]";
  if (paper_attempt_iterations < 1)
    return "paper_attempt_iterations: must be >= 1";
  if (final_segments < 1 || final_segments > 200)
    return "final_segments: must lie in [1, 200]";
  for (size_t i = 0; i < obstacles.size(); ++i) {
    const Obstacle& o = obstacles[i];
    if (!o.center_m.allFinite() ||
        (o.kind == Obstacle::Kind::kCylinder && !(o.radius_m > 0.0)) ||
        !o.shape.allFinite()) {
      return "obstacles[" + std::to_string(i) + "]: finite centre, radius > 0";
    }
  }
  if (!(w_time >= 0.0 && w_thrust >= 0.0 && w_rate >= 0.0 && w_omega >= 0.0)) {
    return "weights: w_time, w_thrust, w_rate, w_omega must be >= 0";
  }
  if (!(limits.v_min.array() < limits.v_max.array()).all())
    return "limits.v_min: must be < v_max";
  if (auto s = model.Validate(); !s.empty()) return "model." + s;
  return ptr.Validate(I::kNumStates, I::kNumControls);
}

bool PaperScenario(const std::string& name, RunwayLandingSpec* spec) {
  RunwayLandingSpec s;
  if (name == "A" || name == "obstacles") {
    s.position_m = {-50000.0, -30000.0, -5000.0};
  } else if (name == "B") {
    s.position_m = {-10000.0, 30000.0, -5000.0};
    s.euler_rad = {0.0, 0.0, -90.0 * kDeg};
  } else if (name == "C") {
    s.position_m = {30000.0, -10000.0, -5000.0};
    s.euler_rad = {0.0, 0.0, 90.0 * kDeg};
  } else if (name == "ct") {
    s.position_m = {-54000.0, -34000.0, -4700.0};
    s.euler_rad = {-14.0 * kDeg, 0.0, -50.0 * kDeg};
    s.continuous_time = true;
  } else if (name == "wind+" || name == "wind-") {
    s.position_m = {-50000.0, 0.0, -5000.0};
    s.wind_ned_mps = {0.0, name == "wind+" ? 5.0 : -5.0, 0.0};
  } else {
    return false;
  }
  if (name == "obstacles") {
    Obstacle a, b;
    a.center_m = {-36000.0, -22000.0, 0.0};
    a.radius_m = 3000.0;
    b.center_m = {-20000.0, -11000.0, 0.0};
    b.radius_m = 2500.0;
    s.obstacles = {a, b};
  }
  *spec = s;
  return true;
}

RunwayLandingProblem BuildRunwayLanding(const RunwayLandingSpec& spec) {
  RunwayLandingProblem out;
  models::RcamParameters mp = spec.model;
  mp.wind_ned_mps = spec.wind_ned_mps;
  out.model = std::make_shared<models::Rcam>(mp);
  ocp::MultiPhaseProblem& prob = out.problem;
  prob.name = "runway_landing";
  const bool two = spec.alignment == AlignmentMode::kTwoPhase;
  const int n_total = spec.base_segments + spec.final_segments;

  // Boundary conditions (14)-(15).
  Eigen::VectorXd x_i = Eigen::VectorXd::Zero(I::kNumStates);
  x_i.segment(I::kPn, 3) = spec.position_m;
  x_i.segment(I::kU, 3) = spec.velocity_mps;
  x_i.segment(I::kPhi, 3) = spec.euler_rad;
  x_i.segment(I::kP, 3) = spec.rates_radps;
  ocp::BoundaryCondition initial = ocp::BoundaryCondition::Free(I::kNumStates);
  for (int j = 0; j < I::kDeltaT; ++j)
    initial.lower[j] = initial.upper[j] = x_i[j];
  ocp::BoundaryCondition final = ocp::BoundaryCondition::Free(I::kNumStates);
  for (int j : {I::kPn, I::kPe, I::kPd, I::kPhi, I::kTheta, I::kPsi, I::kP,
                I::kQ, I::kR}) {
    final.lower[j] = final.upper[j] = 0.0;
  }
  final.lower.segment(I::kU, 3) = -spec.limits.v_final;
  final.upper.segment(I::kU, 3) = spec.limits.v_final;

  // Time guess (52), read as the mean of the straight-line flight times at
  // the slowest and the fastest airspeed.
  const double dist = spec.position_m.norm();
  const double s_total = 0.5 * dist / spec.limits.v_min.norm() +
                         0.5 * dist / spec.limits.v_max.norm();

  ocp::Phase base = BasePhase(spec, out.model);
  if (spec.alignment == AlignmentMode::kStateTriggered) {
    base.nonconvex_constraints.push_back(
        std::make_shared<StateTriggeredAlignment>(spec.cone,
                                                  spec.stc_trigger_gradient));
  }
  if (two) {
    ocp::Phase fin = BasePhase(spec, out.model);
    base.name = "base_leg";
    fin.name = "final_approach";
    fin.linear_constraints.push_back(AlignmentRows(spec.cone));
    base.initial = initial;
    fin.final = final;
    if (spec.enter_final_at_trigger_altitude) {
      fin.initial.lower[I::kPd] = fin.initial.upper[I::kPd] =
          -spec.cone.trigger_altitude_m;
    }
    const double g1 = s_total * spec.base_segments / n_total;
    const double g2 = s_total * spec.final_segments / n_total;
    base.duration = ocp::Duration::Free(1.0, 5000.0, g1);
    fin.duration = ocp::Duration::Free(1.0, 2000.0, g2);
    base.duration_scale = 2000.0;
    fin.duration_scale = 200.0;
    prob.phases = {base, fin};
    ocp::Linkage link;
    link.from_phase = 0;
    link.to_phase = 1;
    for (int j = 0; j < I::kNumStates; ++j) link.states.push_back(j);
    prob.linkages = {link};
    out.mesh =
        transcription::Mesh::Uniform({spec.base_segments, spec.final_segments});
  } else {
    base.name = "approach";
    base.initial = initial;
    base.final = final;
    base.duration = ocp::Duration::Free(1.0, 7000.0, s_total);
    base.duration_scale = 2000.0;
    prob.phases = {base};
    out.mesh = transcription::Mesh::Uniform({n_total});
  }

  // Straight-line guess (51) over the distinct nodes, inputs at level trim.
  const models::RcamTrim trim =
      models::TrimWingsLevel(*out.model, spec.velocity_mps.norm(), 0.0);
  Eigen::VectorXd x_f = Eigen::VectorXd::Zero(I::kNumStates);
  x_f.segment(I::kU, 3) = spec.limits.v_final;
  x_i[I::kDeltaT] = trim.throttle;
  x_f[I::kDeltaT] = trim.throttle;
  transcription::VariableLayout lay(prob, out.mesh);
  out.z0 = Eigen::VectorXd::Zero(lay.size());
  int global = 0;
  for (int p = 0; p < prob.num_phases(); ++p) {
    for (int k = 0; k < lay.num_nodes(p); ++k) {
      const int g = (p == 0) ? k : global + k;
      const double a = static_cast<double>(g) / n_total;
      out.z0.segment(lay.state(p, k), I::kNumStates) =
          (1.0 - a) * x_i + a * x_f;
      out.z0.segment(lay.control(p, k), I::kNumControls) = trim.u;
    }
    global += lay.num_nodes(p) - 1;
    out.z0[lay.duration(p)] = prob.phases[p].duration.guess;
  }

  // The SCP options: the paper's objective (46)-(48).
  out.options = spec.ptr;
  scp::PtrObjective& obj = out.options.objective;
  obj.time_weight = spec.w_time;
  obj.state_square_weights = Eigen::VectorXd::Zero(I::kNumStates);
  obj.state_square_weights.segment(I::kP, 3).setConstant(spec.w_omega);
  obj.control_square_weights = Eigen::VectorXd::Zero(I::kNumControls);
  obj.control_square_weights[I::kThrottleCmd] = spec.w_thrust;
  obj.control_difference_weights = Eigen::VectorXd::Zero(I::kNumControls);
  obj.control_difference_weights.head(3).setConstant(spec.w_rate);
  out.options.continuous_time_states.clear();
  if (spec.continuous_time)
    out.options.continuous_time_states = {I::kPhi, I::kTheta};
  return out;
}

verify::RunwayChecks RunwayChecksFor(const RunwayLandingSpec& spec) {
  verify::RunwayChecks c;
  c.region = spec.alignment == AlignmentMode::kTwoPhase
                 ? verify::RunwayChecks::Region::kFinalPhase
             : spec.alignment == AlignmentMode::kStateTriggered
                 ? verify::RunwayChecks::Region::kBelowTrigger
                 : verify::RunwayChecks::Region::kNowhere;
  c.lat_min_rad = spec.cone.lat_min_rad;
  c.lat_max_rad = spec.cone.lat_max_rad;
  c.ver_min_rad = spec.cone.ver_min_rad;
  c.ver_max_rad = spec.cone.ver_max_rad;
  c.trigger_altitude_m = spec.cone.trigger_altitude_m;
  for (const Obstacle& o : spec.obstacles)
    c.obstacles.push_back({o.H(), o.center_m});
  c.roll_index = I::kPhi;
  c.pitch_index = I::kTheta;
  c.attitude_continuous = spec.continuous_time;
  return c;
}

verify::RunwayCertificateOptions RunwayCertificateOptionsFor(
    const RunwayLandingSpec&) {
  verify::RunwayCertificateOptions o;
  o.reintegration.integrator.rtol = 1e-10;
  o.reintegration.samples_per_interval = 16;
  Eigen::VectorXd tol(I::kNumStates);
  tol << 20.0, 20.0, 20.0, 0.5, 0.5, 0.5, 0.01, 0.01, 0.01, 0.01, 0.01, 0.01,
      0.01;
  o.reintegration.terminal_tolerance = tol;
  // Bounds are judged by the runway checks (nodes, or dense where the
  // formulation claims continuous time); the generic figure is reported.
  o.reintegration.bound_tolerance_rel = std::numeric_limits<double>::infinity();
  // The integral form (40) penalises the squared excess, so at J_vc < eps_vc
  // an excess of order sqrt(eps_vc / dt) remains between nodes: 0.01 rad.
  o.attitude_tolerance_rad = 0.01;
  return o;
}

std::string TouchdownInfeasibility(const RunwayLandingSpec& spec) {
  // At touchdown phi = theta = 0 (15b), so the ground's vertical speed is
  // dp_D/dt = w + wind_D, and the approach from above (p_D <= 0, (8)) needs
  // dp_D/dt >= 0 there: w >= -wind_D, against |w| <= v_f,w (15a).
  const double updraft = -spec.wind_ned_mps[2];
  const double w_max = spec.limits.v_final[2];
  if (!(updraft > w_max)) return "";
  char buf[400];
  std::snprintf(buf, sizeof buf,
                "infeasible: an updraft of %.3g m/s (wind_ned_mps[2] = %.3g) "
                "exceeds the touchdown limit on the body-axis airspeed w "
                "(v_final[2] = %.3g m/s): with zero attitude at touchdown the "
                "aircraft would be climbing there, so every plan would have "
                "to pass below the runway first",
                updraft, spec.wind_ned_mps[2], w_max);
  return buf;
}

RunwayLandingResult SolveRunwayLanding(const RunwayLandingSpec& spec,
                                       const scp::PtrControl& control) {
  RunwayLandingResult r;
  r.error = spec.Validate();
  if (!r.error.empty()) {
    r.ptr.status = scp::Status::kInvalidInput;
    r.ptr.message = r.error;
    return r;
  }
  if (std::string why = TouchdownInfeasibility(spec); !why.empty()) {
    r.ptr.status = scp::Status::kInfeasible;
    r.ptr.message = std::move(why);
    return r;
  }
  const RunwayLandingProblem b = BuildRunwayLanding(spec);
  auto run = [&](PtrRules rules) {
    scp::PtrOptions o = b.options;
    if (rules == PtrRules::kPaper) o.UsePaperRules();
    if (rules == PtrRules::kPaper && spec.rules == PtrRules::kPaperThenRobust) {
      o.max_iterations =
          std::min(o.max_iterations, spec.paper_attempt_iterations);
      o.stop_when_stalled = true;
    }
    r.rules_used = rules;
    r.certificate = {};
    r.ptr = scp::SolvePtr(b.problem, b.mesh, b.z0, o, control);
    ++r.runs;
    r.total_time_s += r.ptr.timings.total_s;
    r.total_iterations += r.ptr.iterations;
    if (scp::HasIterate(r.ptr.status) && r.ptr.trajectory.num_phases() > 0) {
      if (r.ptr.z.allFinite()) {
        r.certificate = verify::VerifyRunwayLanding(
            b.problem, r.ptr.trajectory, RunwayChecksFor(spec),
            RunwayCertificateOptionsFor(spec));
      } else {
        r.certificate.message = "not verified: the iterate is not finite";
      }
      if (r.ptr.trajectory.num_phases() > 1)
        r.switch_time_s = r.ptr.trajectory.phases[1].start_time();
    }
  };
  if (spec.rules == PtrRules::kRobust) {
    run(PtrRules::kRobust);
    return r;
  }
  run(PtrRules::kPaper);
  const bool interrupted = r.ptr.status == scp::Status::kCancelled ||
                           r.ptr.status == scp::Status::kDeadline;
  const bool good =
      r.ptr.status == scp::Status::kConverged && r.certificate.passed;
  if (spec.rules == PtrRules::kPaperThenRobust && !good && !interrupted) {
    scp::PtrResult first = std::move(r.ptr);  // run() overwrites both
    verify::RunwayCertificate first_cert = std::move(r.certificate);
    const double first_switch = r.switch_time_s;
    run(PtrRules::kRobust);
    // A converged paper run beats an unconverged robust one.
    if (first.status == scp::Status::kConverged &&
        r.ptr.status != scp::Status::kConverged) {
      r.ptr = std::move(first);
      r.certificate = std::move(first_cert);
      r.switch_time_s = first_switch;
      r.rules_used = PtrRules::kPaper;
    }
  }
  return r;
}

}  // namespace vertiplan::missions
