#include "api/missions/runway_landing.h"

#include <cmath>
#include <exception>

namespace vertiplan::api {
namespace {

using nlohmann::json;
constexpr double kDeg = M_PI / 180.0;

json Num(double v) { return std::isfinite(v) ? json(v) : json(nullptr); }

void Err(ValidationErrors* e, std::string ptr, std::string code,
         std::string msg) {
  e->push_back({std::move(ptr), std::move(code), std::move(msg)});
}

// obj[key] as a finite 3-vector, scaled by `unit`.
void Vec3(const json& obj, const std::string& key, const std::string& ptr,
          double unit, Eigen::Vector3d* out, ValidationErrors* e) {
  if (!obj.contains(key)) return;
  const json& v = obj[key];
  if (!v.is_array() || v.size() != 3) {
    Err(e, ptr + "/" + key, "wrong_type", "must be an array of 3 numbers");
    return;
  }
  for (int i = 0; i < 3; ++i) {
    if (!v[i].is_number() || !std::isfinite(v[i].get<double>())) {
      Err(e, ptr + "/" + key + "/" + std::to_string(i), "wrong_type",
          "must be a finite number");
      return;
    }
    (*out)[i] = v[i].get<double>() * unit;
  }
}

void Number(const json& obj, const std::string& key, const std::string& ptr,
            double lo, double hi, double* out, ValidationErrors* e) {
  if (!obj.contains(key)) return;
  const json& v = obj[key];
  if (!v.is_number()) {
    Err(e, ptr + "/" + key, "wrong_type", "must be a number");
    return;
  }
  const double d = v.get<double>();
  if (!(d >= lo && d <= hi)) {
    Err(e, ptr + "/" + key, "out_of_range",
        "must be in [" + std::to_string(lo) + ", " + std::to_string(hi) +
            "] (got " + v.dump() + ")");
    return;
  }
  *out = d;
}

void Integer(const json& obj, const std::string& key, const std::string& ptr,
             int lo, int hi, int* out, ValidationErrors* e) {
  if (!obj.contains(key)) return;
  const json& v = obj[key];
  if (!v.is_number_integer() || v.get<long long>() < lo ||
      v.get<long long>() > hi) {
    Err(e, ptr + "/" + key, "out_of_range",
        "must be an integer in [" + std::to_string(lo) + ", " +
            std::to_string(hi) + "]");
    return;
  }
  *out = static_cast<int>(v.get<long long>());
}

json PhaseJson(const ocp::PhaseTrajectory& pt, const std::string& name,
               const models::Rcam& m) {
  json ph;
  ph["name"] = name;
  ph["t_s"] = json::array();
  for (int k = 0; k < pt.num_nodes(); ++k) ph["t_s"].push_back(Num(pt.t[k]));
  json states = json::object(), controls = json::object();
  const auto sn = m.state_names(), cn = m.control_names();
  for (int j = 0; j < pt.x.rows(); ++j) {
    json a = json::array();
    for (int k = 0; k < pt.num_nodes(); ++k) a.push_back(Num(pt.x(j, k)));
    states[sn[j]] = a;
  }
  for (int j = 0; j < pt.u.rows(); ++j) {
    json a = json::array();
    for (int k = 0; k < pt.num_nodes(); ++k) a.push_back(Num(pt.u(j, k)));
    controls[cn[j]] = a;
  }
  ph["states"] = states;
  ph["controls"] = controls;
  return ph;
}

}  // namespace

bool RunwayLandingFromRequest(const json& mission, const json& solver,
                              missions::RunwayLandingSpec* spec,
                              ValidationErrors* e) {
  const size_t before = e->size();
  if (!mission.is_object()) {
    Err(e, "/mission", "wrong_type", "must be an object");
    return false;
  }
  missions::RunwayLandingSpec s;
  if (mission.contains("scenario")) {
    const json& sc = mission["scenario"];
    if (!sc.is_string() ||
        !missions::PaperScenario(sc.get<std::string>(), &s)) {
      Err(e, "/mission/scenario", "invalid_value",
          "must be one of \"A\", \"B\", \"C\", \"ct\", \"wind+\", \"wind-\", "
          "\"obstacles\"");
    }
  }
  if (mission.contains("initial_state")) {
    const json& is = mission["initial_state"];
    if (!is.is_object()) {
      Err(e, "/mission/initial_state", "wrong_type", "must be an object");
    } else {
      const std::string p = "/mission/initial_state";
      Vec3(is, "position_m", p, 1.0, &s.position_m, e);
      Vec3(is, "velocity_mps", p, 1.0, &s.velocity_mps, e);
      Vec3(is, "euler_deg", p, kDeg, &s.euler_rad, e);
      Vec3(is, "rates_dps", p, kDeg, &s.rates_radps, e);
    }
  }
  Vec3(mission, "wind_ned_mps", "/mission", 1.0, &s.wind_ned_mps, e);
  if (mission.contains("alignment")) {
    const json& a = mission["alignment"];
    const std::string v = a.is_string() ? a.get<std::string>() : "";
    if (v == "two_phase") {
      s.alignment = missions::AlignmentMode::kTwoPhase;
    } else if (v == "state_triggered") {
      s.alignment = missions::AlignmentMode::kStateTriggered;
    } else if (v == "none") {
      s.alignment = missions::AlignmentMode::kNone;
    } else {
      Err(e, "/mission/alignment", "invalid_value",
          "must be \"two_phase\", \"state_triggered\" or \"none\"");
    }
  }
  for (const char* key : {"continuous_time", "enter_final_at_trigger_altitude",
                          "stc_trigger_gradient"}) {
    if (!mission.contains(key)) continue;
    if (!mission[key].is_boolean()) {
      Err(e, std::string("/mission/") + key, "wrong_type", "must be a boolean");
    } else if (std::string(key) == "continuous_time") {
      s.continuous_time = mission[key].get<bool>();
    } else if (std::string(key) == "stc_trigger_gradient") {
      s.stc_trigger_gradient = mission[key].get<bool>();
    } else {
      s.enter_final_at_trigger_altitude = mission[key].get<bool>();
    }
  }
  if (mission.contains("obstacles")) {
    const json& obs = mission["obstacles"];
    if (!obs.is_array()) {
      Err(e, "/mission/obstacles", "wrong_type", "must be an array");
    } else {
      s.obstacles.clear();
      for (size_t i = 0; i < obs.size(); ++i) {
        const std::string p = "/mission/obstacles/" + std::to_string(i);
        missions::Obstacle o;
        const json& oj = obs[i];
        if (!oj.is_object()) {
          Err(e, p, "wrong_type", "must be an object");
          continue;
        }
        const std::string kind = oj.value("kind", std::string("cylinder"));
        Vec3(oj, "center_m", p, 1.0, &o.center_m, e);
        if (kind == "cylinder") {
          o.kind = missions::Obstacle::Kind::kCylinder;
          Number(oj, "radius_m", p, 1.0, 1e6, &o.radius_m, e);
        } else if (kind == "ellipsoid") {
          o.kind = missions::Obstacle::Kind::kEllipsoid;
          Eigen::Vector3d semi(1000.0, 1000.0, 1000.0);
          Vec3(oj, "semi_axes_m", p, 1.0, &semi, e);
          if ((semi.array() > 0.0).all())
            o.shape = semi.cwiseInverse().asDiagonal();
          else
            Err(e, p + "/semi_axes_m", "out_of_range", "must be > 0");
        } else {
          Err(e, p + "/kind", "invalid_value",
              "must be \"cylinder\" or \"ellipsoid\"");
        }
        s.obstacles.push_back(o);
      }
    }
  }
  if (mission.contains("segments")) {
    const json& sg = mission["segments"];
    if (!sg.is_object()) {
      Err(e, "/mission/segments", "wrong_type", "must be an object");
    } else {
      Integer(sg, "base", "/mission/segments", 2, 200, &s.base_segments, e);
      Integer(sg, "final", "/mission/segments", 1, 200, &s.final_segments, e);
    }
  }
  if (solver.is_object()) {
    Number(solver, "extrapolation", "/solver", 1.0, 3.0, &s.ptr.extrapolation,
           e);
    Number(solver, "w_vc", "/solver", 1e-6, 1e9, &s.ptr.virtual_control_weight,
           e);
    Number(solver, "w_tr", "/solver", 1e-6, 1e9, &s.ptr.trust_region_weight, e);
    Integer(solver, "max_iterations", "/solver", 1, 1000, &s.ptr.max_iterations,
            e);
    if (solver.contains("rules")) {
      const json& v = solver["rules"];
      const std::string r = v.is_string() ? v.get<std::string>() : "";
      if (!missions::ParsePtrRules(r, &s.rules)) {
        Err(e, "/solver/rules", "invalid_value",
            "must be \"paper_then_robust\", \"robust\" or \"paper\"");
      }
    }
  }
  if (e->size() == before) {
    if (const std::string v = s.Validate(); !v.empty())
      Err(e, "/mission", "invalid_value", v);
  }
  *spec = s;
  return e->size() == before;
}

json RunwayLandingHandler::Describe() const {
  return {
      {"kind", "runway_landing"},
      {"vehicle", "rcam"},
      {"description",
       "RCAM 6-DoF approach and landing with runway alignment, xPTR (seed "
       "002)"},
      {"parameters",
       {{"scenario",
         "A|B|C|ct|wind+|wind-|obstacles (paper initial conditions; default "
         "A)"},
        {"initial_state",
         "{position_m [N,E,D], velocity_mps [u,v,w], euler_deg, rates_dps}"},
        {"wind_ned_mps", "[N,E,D] constant wind"},
        {"alignment", "two_phase (default) | state_triggered | none"},
        {"continuous_time", "bool: roll/pitch limits between nodes"},
        {"stc_trigger_gradient",
         "bool, state_triggered only: linearise (20) as (36) (default false: "
         "the cone itself below h_c)"},
        {"obstacles",
         "[{kind: cylinder, center_m, radius_m} | {kind: ellipsoid, center_m, "
         "semi_axes_m}]"},
        {"segments", "{base: 20, final: 10}"},
        {"solver",
         "{extrapolation (gamma, 1..3), w_vc, w_tr, max_iterations, rules: "
         "paper_then_robust (default) | robust | paper}"}}}};
}

void RunwayLandingHandler::Validate(const json& request_json,
                                    ValidationErrors* errors) const {
  missions::RunwayLandingSpec spec;
  const json mission = request_json.contains("mission")
                           ? request_json["mission"]
                           : json::object();
  const json solver =
      request_json.contains("solver") ? request_json["solver"] : json::object();
  RunwayLandingFromRequest(mission, solver, &spec, errors);
}

PlanResponse RunwayLandingHandler::Solve(const PlanRequest& request,
                                         const SolveControl& control) const {
  PlanResponse resp;
  resp.request_id = request.request_id;
  try {
    if (request.solver.method == Method::kNlp) {
      resp.status = PlanStatus::kNotImplemented;
      resp.message =
          "runway_landing: method \"nlp\" is not implemented; use \"scp\" or "
          "\"auto\"";
      return resp;
    }
    json solver = request.solver.extra.is_object() ? request.solver.extra
                                                   : json::object();
    if (request.solver.max_iterations)
      solver["max_iterations"] = *request.solver.max_iterations;
    missions::RunwayLandingSpec spec;
    ValidationErrors errors;
    if (!RunwayLandingFromRequest(request.mission, solver, &spec, &errors)) {
      resp.status = PlanStatus::kInvalidInput;
      resp.message = errors.front().pointer + ": " + errors.front().message;
      return resp;
    }
    scp::PtrControl ctl;
    ctl.should_cancel = control.should_cancel;
    ctl.deadline = control.deadline;
    const missions::RunwayLandingResult r =
        missions::SolveRunwayLanding(spec, ctl);
    const scp::Status st = r.ptr.status;
    if (st == scp::Status::kConverged) {
      resp.status =
          r.certificate.passed ? PlanStatus::kOk : PlanStatus::kNotConverged;
    } else if (st == scp::Status::kMaxIterations) {
      resp.status = PlanStatus::kNotConverged;
    } else if (st == scp::Status::kDeadline) {
      resp.status = PlanStatus::kDeadline;
    } else if (st == scp::Status::kCancelled) {
      resp.status = PlanStatus::kCancelled;
    } else if (st == scp::Status::kInvalidInput) {
      resp.status = PlanStatus::kInvalidInput;
    } else {
      resp.status = PlanStatus::kNoSolution;
    }
    resp.message = r.ptr.message +
                   (st == scp::Status::kConverged
                        ? (r.certificate.passed ? "; certified"
                                                : "; certificate failed: " +
                                                      r.certificate.message)
                        : "");
    if (scp::HasIterate(st) && r.ptr.trajectory.num_phases() > 0) {
      const models::Rcam model(spec.model);
      json phases = json::array();
      for (int p = 0; p < r.ptr.trajectory.num_phases(); ++p) {
        const std::string name = r.ptr.trajectory.num_phases() == 2
                                     ? (p == 0 ? "base_leg" : "final_approach")
                                     : "approach";
        phases.push_back(PhaseJson(r.ptr.trajectory.phases[p], name, model));
      }
      resp.trajectory = {{"phases", phases},
                         {"control_interpolation", "first_order_hold"}};
    }
    json history = json::array();
    for (const auto& h : r.ptr.history) {
      history.push_back({{"iteration", h.iteration},
                         {"objective", Num(h.objective)},
                         {"virtual_control", Num(h.virtual_control)},
                         {"trust_region", Num(h.trust_region)},
                         {"total", Num(h.total)},
                         {"reference_defect", Num(h.reference_defect)},
                         {"w_vc", Num(h.virtual_control_weight)},
                         {"w_tr", Num(h.trust_region_weight)},
                         {"merit_ratio", Num(h.merit_ratio)},
                         {"accepted", h.accepted},
                         {"subproblem_status",
                          std::string(conic::ToString(h.subproblem_status))},
                         {"subproblem_iterations", h.subproblem_iterations},
                         {"discretize_time_s", Num(h.discretize_time_s)},
                         {"subproblem_time_s", Num(h.subproblem_time_s)}});
    }
    resp.report = {
        {"method", "xptr"},
        {"status", std::string(scp::ToString(st))},
        {"iterations", r.ptr.iterations},
        {"objective", Num(r.ptr.objective)},
        {"total_cost", Num(r.ptr.total_cost)},
        {"virtual_control", Num(r.ptr.virtual_control)},
        {"trust_region", Num(r.ptr.trust_region)},
        {"extrapolation", spec.ptr.extrapolation},
        {"rules", std::string(missions::ToString(r.rules_used))},
        {"runs", r.runs},
        {"total_iterations", r.total_iterations},
        {"total_time_s", Num(r.total_time_s)},
        {"alignment", std::string(missions::ToString(spec.alignment))},
        {"switch_time_s", Num(r.switch_time_s)},
        {"timings_s",
         {{"discretize", Num(r.ptr.timings.discretize_s)},
          {"assemble", Num(r.ptr.timings.assemble_s)},
          {"conic_setup", Num(r.ptr.timings.conic_setup_s)},
          {"conic_solve", Num(r.ptr.timings.conic_solve_s)},
          {"total", Num(r.ptr.timings.total_s)}}},
        {"history", history}};
    const auto& c = r.certificate;
    resp.certificate = {
        {"passed", c.passed},
        {"message", c.message},
        {"terminal_error", json::array()},
        {"max_interval_defect", Num(c.max_interval_defect)},
        {"max_interval_defect_position_m",
         Num(c.max_interval_defect_position_m)},
        {"max_roll_excess_rad", Num(c.max_roll_excess_rad)},
        {"max_pitch_excess_rad", Num(c.max_pitch_excess_rad)},
        {"max_alignment_violation_m", Num(c.max_alignment_violation_m)},
        {"max_alignment_violation_nodes_m",
         Num(c.max_alignment_violation_nodes_m)},
        {"min_obstacle_clearance", Num(c.min_obstacle_clearance)},
        {"max_below_ground_m", Num(c.max_below_ground_m)},
        {"dense_points", c.dense_points}};
    for (int j = 0; j < c.reintegration.terminal_error.size(); ++j) {
      resp.certificate["terminal_error"].push_back(
          Num(c.reintegration.terminal_error[j]));
    }
  } catch (const std::exception& ex) {
    resp = {};
    resp.request_id = request.request_id;
    resp.status = PlanStatus::kInternal;
    resp.message = std::string("runway_landing: internal error: ") + ex.what();
  }
  return resp;
}

}  // namespace vertiplan::api
