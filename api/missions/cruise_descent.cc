#include "api/missions/cruise_descent.h"

#include "solver/missions/cruise_descent_nlp.h"

#include <cmath>
#include <exception>
#include <functional>
#include <numbers>
#include <set>

namespace vertiplan::api {
namespace {

using nlohmann::json;

// Non-finite numbers have no JSON form: null.
json Num(double v) { return std::isfinite(v) ? json(v) : json(nullptr); }

json Vec(const Eigen::VectorXd& v) {
  json a = json::array();
  for (int i = 0; i < v.size(); ++i) a.push_back(Num(v[i]));
  return a;
}

void Err(ValidationErrors* e, std::string ptr, std::string code,
         std::string msg) {
  e->push_back({std::move(ptr), std::move(code), std::move(msg)});
}

// Reads an optional number at obj[key] into *out with lo < v (or <=) <= hi.
void Number(const json& obj, const std::string& key, const std::string& ptr,
            double lo, double hi, bool lo_open, double* out,
            ValidationErrors* e) {
  if (!obj.contains(key)) return;
  const json& v = obj[key];
  const std::string p = ptr + "/" + key;
  if (!v.is_number()) {
    Err(e, p, "wrong_type", "must be a number");
    return;
  }
  const double d = v.get<double>();
  if (!std::isfinite(d) || (lo_open ? !(d > lo) : !(d >= lo)) || !(d <= hi)) {
    Err(e, p, "out_of_range",
        "must be in " + std::string(lo_open ? "(" : "[") + std::to_string(lo) +
            ", " + std::to_string(hi) + "] (got " + v.dump() + ")");
    return;
  }
  *out = d;
}

void Integer(const json& obj, const std::string& key, const std::string& ptr,
             int lo, int hi, int* out, ValidationErrors* e) {
  if (!obj.contains(key)) return;
  const json& v = obj[key];
  const std::string p = ptr + "/" + key;
  if (!v.is_number_integer()) {
    Err(e, p, "wrong_type", "must be an integer");
    return;
  }
  const long long i = v.get<long long>();
  if (i < lo || i > hi) {
    Err(e, p, "out_of_range",
        "must be in [" + std::to_string(lo) + ", " + std::to_string(hi) +
            "] (got " + v.dump() + ")");
    return;
  }
  *out = static_cast<int>(i);
}

bool Object(const json& parent, const std::string& key, const std::string& ptr,
            const std::set<std::string>& known, ValidationErrors* e) {
  if (!parent.contains(key)) return false;
  const json& o = parent[key];
  if (!o.is_object()) {
    Err(e, ptr + "/" + key, "wrong_type", "must be an object");
    return false;
  }
  for (const auto& [k, v] : o.items()) {
    if (!known.count(k)) {
      Err(e, ptr + "/" + key + "/" + k, "unknown_field",
          "not a parameter of cruise_descent");
    }
  }
  return true;
}

bool Choice(const json& obj, const std::string& key, const std::string& ptr,
            const std::vector<std::string>& allowed, std::string* out,
            ValidationErrors* e) {
  if (!obj.contains(key)) return false;
  const json& v = obj[key];
  const std::string p = ptr + "/" + key;
  if (!v.is_string()) {
    Err(e, p, "wrong_type", "must be a string");
    return false;
  }
  for (const auto& a : allowed) {
    if (v.get<std::string>() == a) {
      *out = a;
      return true;
    }
  }
  std::string list;
  for (const auto& a : allowed) list += (list.empty() ? "" : ", ") + a;
  Err(e, p, "invalid_value",
      "must be one of " + list + " (got " + v.dump() + ")");
  return false;
}

PlanStatus MapStatus(const missions::CruiseDescentOutcome& out) {
  switch (out.scp.status) {
    case scp::Status::kConverged:
      return out.certified ? PlanStatus::kOk : PlanStatus::kNoSolution;
    case scp::Status::kMaxIterations:
    case scp::Status::kTrustRegionCollapsed:
      return PlanStatus::kNotConverged;
    case scp::Status::kDeadline:
      return PlanStatus::kDeadline;
    case scp::Status::kCancelled:
      return PlanStatus::kCancelled;
    case scp::Status::kInfeasible:  // the mission cannot be flown as posed
    case scp::Status::kSubproblemInfeasible:
    case scp::Status::kSubproblemFailed:
      return PlanStatus::kNoSolution;
    case scp::Status::kInvalidInput:
      return PlanStatus::kInvalidInput;
    case scp::Status::kNotRun:
      return PlanStatus::kInternal;
  }
  return PlanStatus::kInternal;
}

}  // namespace

bool CruiseDescentFromRequest(const json& mission, const json& solver,
                              missions::CruiseDescentSpec* spec,
                              missions::CruiseDescentSolveOptions* opt,
                              ValidationErrors* e) {
  const size_t before = e->size();
  const std::string m = "/mission";
  if (!mission.is_object()) {
    Err(e, m, "wrong_type", "must be an object");
    return false;
  }
  static const std::set<std::string> kTop = {
      "kind",          "scenario",    "convexification", "rta_s",  "tod",
      "initial_state", "final_state", "vehicle",         "limits", "segments"};
  for (const auto& [k, v] : mission.items()) {
    if (!kTop.count(k)) {
      Err(e, m + "/" + k, "unknown_field", "not a parameter of cruise_descent");
    }
  }
  int scenario = 1;
  Integer(mission, "scenario", m, 1, 2, &scenario, e);
  *spec = scenario == 2 ? missions::CruiseDescentSpec::Scenario2()
                        : missions::CruiseDescentSpec::Scenario1();
  std::string conv;
  if (Choice(mission, "convexification", m, {"relaxed", "quadratic"}, &conv,
             e)) {
    spec->convexification = conv == "relaxed"
                                ? missions::Convexification::kRelaxed
                                : missions::Convexification::kQuadratic;
  }
  const double big = 1e7;
  Number(mission, "rta_s", m, 0.0, 86400.0, true, &spec->rta_s, e);
  if (Object(mission, "tod", m, {"x_m", "z_m"}, e)) {
    Number(mission["tod"], "x_m", m + "/tod", -big, big, false, &spec->tod_x_m,
           e);
    Number(mission["tod"], "z_m", m + "/tod", -big, big, false, &spec->tod_z_m,
           e);
  }
  for (const char* which : {"initial_state", "final_state"}) {
    if (!Object(mission, which, m, {"x_m", "z_m", "vx_mps", "vz_mps"}, e)) {
      continue;
    }
    Eigen::Vector4d& s = std::string(which) == "initial_state"
                             ? spec->initial_state
                             : spec->final_state;
    const std::string p = m + "/" + which;
    const char* keys[4] = {"x_m", "z_m", "vx_mps", "vz_mps"};
    for (int i = 0; i < 4; ++i) {
      Number(mission[which], keys[i], p, -big, big, false, &s[i], e);
    }
  }
  if (Object(mission, "vehicle", m,
             {"mass_kg", "front_area_m2", "top_area_m2", "drag_coefficient",
              "air_density_kgpm3", "gravity_mps2", "drag_law"},
             e)) {
    const json& v = mission["vehicle"];
    const std::string p = m + "/vehicle";
    auto& veh = spec->vehicle;
    Number(v, "mass_kg", p, 0.0, 1e5, true, &veh.mass_kg, e);
    Number(v, "front_area_m2", p, 0.0, 1e3, true, &veh.front_area_m2, e);
    Number(v, "top_area_m2", p, 0.0, 1e3, true, &veh.top_area_m2, e);
    Number(v, "drag_coefficient", p, 0.0, 100.0, true, &veh.drag_coefficient,
           e);
    Number(v, "air_density_kgpm3", p, 0.0, 10.0, true, &veh.air_density_kgpm3,
           e);
    Number(v, "gravity_mps2", p, 0.0, 100.0, true, &veh.gravity_mps2, e);
    std::string law;
    if (Choice(v, "drag_law", p, {"paper", "opposing"}, &law, e)) {
      veh.drag_law =
          law == "paper" ? models::DragLaw::kPaper : models::DragLaw::kOpposing;
    }
  }
  if (Object(
          mission, "limits", m,
          {"x_max_m", "z_max_m", "v_max_mps", "thrust_max_n", "pitch_max_deg"},
          e)) {
    const json& v = mission["limits"];
    const std::string p = m + "/limits";
    Number(v, "x_max_m", p, 0.0, big, true, &spec->x_max_m, e);
    Number(v, "z_max_m", p, 0.0, big, true, &spec->z_max_m, e);
    Number(v, "v_max_mps", p, 0.0, 1000.0, true, &spec->v_max_mps, e);
    Number(v, "thrust_max_n", p, 0.0, 1e7, true, &spec->thrust_max_n, e);
    Number(v, "pitch_max_deg", p, 0.0, 89.0, true, &spec->pitch_max_deg, e);
  }
  if (Object(mission, "segments", m, {"cruise", "descent"}, e)) {
    Integer(mission["segments"], "cruise", m + "/segments", 2, 2000,
            &spec->cruise_segments, e);
    Integer(mission["segments"], "descent", m + "/segments", 2, 2000,
            &spec->descent_segments, e);
  }
  // Solver options: mode, transcription, trust_region_factor (extra).
  *opt = {};
  if (solver.is_object()) {
    const std::string s = "/solver";
    Integer(solver, "max_iterations", s, 1, 10000, &opt->max_iterations, e);
    double tol = 0.0;
    Number(solver, "tolerance", s, 0.0, 1e3, true, &tol, e);
    if (tol > 0.0) opt->tolerance = tol;
    std::string mode;
    if (Choice(solver, "mode", s, {"robust", "paper"}, &mode, e)) {
      opt->mode = mode == "paper" ? scp::Mode::kPaper : scp::Mode::kRobust;
    }
    std::string tr;
    if (Choice(solver, "transcription", s, {"trapezoidal", "first_order_hold"},
               &tr, e)) {
      opt->transcription = tr == "trapezoidal"
                               ? missions::TranscriptionKind::kTrapezoidal
                               : missions::TranscriptionKind::kFirstOrderHold;
    }
    Number(solver, "trust_region_factor", s, 0.0, 1e3, true,
           &opt->radius_factor, e);
  }
  if (e->size() == before) {
    const std::string why = spec->Validate();
    if (!why.empty()) {
      Err(e, m, "infeasible_input", why);
    }
  }
  return e->size() == before;
}

json CruiseDescentHandler::Describe() const {
  const missions::CruiseDescentSpec d;
  return {
      {"summary",
       "EHang 184 cruise then descent/landing with a fixed arrival time "
       "(two phases, free transition time), by sequential convex "
       "programming."},
      {"scenario",
       {{"type", "integer"},
        {"enum", {1, 2}},
        {"default", 1},
        {"description",
         "preset: 1 vertical descent above the vertiport "
         "(TOD 20000 m, N 50/50), 2 TOD halfway (10000 m, N "
         "50/70); other parameters override it"}}},
      {"convexification",
       {{"enum", {"quadratic", "relaxed"}},
        {"default", "quadratic"},
        {"description",
         "quadratic: Problem 5 (u1, u2); relaxed: Problem 4 (u1, u2, u3 with "
         "u1^2 + u2^2 <= u3)"}}},
      {"rta_s",
       {{"unit", "s"}, {"default", d.rta_s}, {"minimum_exclusive", 0}}},
      {"tod", {{"x_m", d.tod_x_m}, {"z_m", d.tod_z_m}}},
      {"initial_state",
       {{"x_m", d.initial_state[0]},
        {"z_m", d.initial_state[1]},
        {"vx_mps", d.initial_state[2]},
        {"vz_mps", d.initial_state[3]}}},
      {"final_state",
       {{"x_m", d.final_state[0]},
        {"z_m", d.final_state[1]},
        {"vx_mps", d.final_state[2]},
        {"vz_mps", d.final_state[3]}}},
      {"vehicle",
       {{"mass_kg", d.vehicle.mass_kg},
        {"front_area_m2", d.vehicle.front_area_m2},
        {"top_area_m2", d.vehicle.top_area_m2},
        {"drag_coefficient", d.vehicle.drag_coefficient},
        {"air_density_kgpm3", d.vehicle.air_density_kgpm3},
        {"gravity_mps2", d.vehicle.gravity_mps2},
        {"drag_law", {{"enum", {"paper", "opposing"}}, {"default", "paper"}}}}},
      {"limits",
       {{"x_max_m", d.x_max_m},
        {"z_max_m", d.z_max_m},
        {"v_max_mps", d.v_max_mps},
        {"thrust_max_n", d.thrust_max_n},
        {"pitch_max_deg", d.pitch_max_deg}}},
      {"segments",
       {{"cruise", d.cruise_segments}, {"descent", d.descent_segments}}},
      {"solver",
       {{"method",
         {{"enum", {"scp", "nlp", "auto"}},
          {"nlp",
           "Problem 1 in (T, theta) by Ipopt collocation, mesh-refined"}}},
        {"mode", {{"enum", {"robust", "paper"}}, {"default", "robust"}}},
        {"transcription",
         {{"enum", {"first_order_hold", "trapezoidal"}},
          {"default", "first_order_hold (robust), trapezoidal (paper)"}}},
        {"trust_region_factor", {{"default", 1.0}}},
        {"max_iterations", {{"default", 50}}},
        {"tolerance",
         {{"description",
           "stopping tolerance (65) on every state (m, m/s) and duration "
           "(s); default the paper's [0.5, 0.5, 0.3, 0.3, 0.8]"}}}}}};
}

void CruiseDescentHandler::Validate(const json& request_json,
                                    ValidationErrors* errors) const {
  missions::CruiseDescentSpec spec;
  missions::CruiseDescentSolveOptions opt;
  const json mission = request_json.value("mission", json::object());
  const json solver = request_json.value("solver", json::object());
  CruiseDescentFromRequest(mission, solver, &spec, &opt, errors);
}

namespace {

// The phases of a cruise/descent plan: name, time and the four states, plus
// the controls of the method that made it (`controls`).
json PhasesJson(
    const ocp::Trajectory& t,
    const std::function<void(const ocp::PhaseTrajectory&, json&)>& controls) {
  json phases = json::array();
  const char* names[2] = {"cruise", "descent"};
  const char* st[4] = {"x", "z", "Vx", "Vz"};
  for (int p = 0; p < t.num_phases(); ++p) {
    const ocp::PhaseTrajectory& ph = t.phases[p];
    json j;
    j["name"] = p < 2 ? names[p] : std::to_string(p);
    j["t"] = Vec(ph.t);
    for (int i = 0; i < 4 && i < ph.x.rows(); ++i) {
      j[st[i]] = Vec(ph.x.row(i).transpose());
    }
    controls(ph, j);
    phases.push_back(std::move(j));
  }
  return phases;
}

json UnitsJson() {
  return {{"t", "s"},    {"x", "m"}, {"z", "m"},          {"Vx", "m/s"},
          {"Vz", "m/s"}, {"T", "N"}, {"theta_deg", "deg"}};
}

// The certificate object of both methods (the same re-integration check);
// `passed` is the method's verdict on it.
json CertificateJson(const verify::Certificate& c, bool passed,
                     double bound_tolerance_rel) {
  json te, nd;
  const char* st[4] = {"x", "z", "Vx", "Vz"};
  for (int i = 0; i < 4; ++i) {
    te[st[i]] = i < c.terminal_error.size() ? Num(c.terminal_error[i]) : json();
    nd[st[i]] =
        i < c.max_node_deviation.size() ? Num(c.max_node_deviation[i]) : json();
  }
  double pos = 0.0, vel = 0.0;
  if (c.terminal_error.size() >= 4) {
    pos = std::hypot(c.terminal_error[0], c.terminal_error[1]);
    vel = std::hypot(c.terminal_error[2], c.terminal_error[3]);
  }
  return {{"passed", passed},
          {"message", c.message},
          {"terminal_position_error_m", Num(pos)},
          {"terminal_velocity_error_mps", Num(vel)},
          {"max_bound_violation_rel", Num(c.max_bound_violation_rel)},
          {"worst_constraint", c.worst_constraint},
          {"max_bound_violation_planned_rel",
           Num(c.max_bound_violation_planned_rel)},
          {"terminal_error", te},
          {"max_node_deviation", nd},
          {"dense_points", c.dense_points},
          {"integrator",
           {{"method", "dormand_prince_5_4"},
            {"steps", c.integrator.steps},
            {"rejected", c.integrator.rejected},
            {"ok", c.integrator.ok}}},
          {"thresholds",
           {{"terminal_position_m", 1.0},
            {"terminal_velocity_mps", 0.1},
            {"bound_violation_rel", bound_tolerance_rel}}}};
}

}  // namespace

json CruiseDescentTrajectoryJson(const missions::CruiseDescentOutcome& out) {
  json phases = PhasesJson(
      out.scp.trajectory, [](const ocp::PhaseTrajectory& ph, json& j) {
        Eigen::VectorXd T(ph.num_nodes()), th(ph.num_nodes());
        for (int k = 0; k < ph.num_nodes(); ++k) {
          T[k] = std::hypot(ph.u(0, k), ph.u(1, k));
          th[k] = std::atan2(ph.u(0, k), ph.u(1, k)) * 180.0 / std::numbers::pi;
        }
        j["T"] = Vec(T);
        j["theta_deg"] = Vec(th);
        j["u1"] = Vec(ph.u.row(0).transpose());
        j["u2"] = Vec(ph.u.row(1).transpose());
        if (ph.u.rows() > 2) j["u3"] = Vec(ph.u.row(2).transpose());
      });
  json units = UnitsJson();
  units["u1"] = "N";
  units["u2"] = "N";
  units["u3"] = "N^2";
  return {{"phases", phases},
          {"units", units},
          {"control_interpolation", "piecewise_linear"}};
}

json CruiseDescentReportJson(const missions::CruiseDescentSpec& spec,
                             const missions::CruiseDescentSolveOptions& opt,
                             const missions::CruiseDescentOutcome& out) {
  const scp::Result& r = out.scp;
  json hist = json::array();
  for (const scp::IterationRecord& h : r.history) {
    json step, active;
    const char* st[4] = {"x", "z", "Vx", "Vz"};
    for (int i = 0; i < 4 && i < h.step_state.size(); ++i) {
      step[st[i]] = Num(h.step_state[i]);
      active[st[i]] = h.trust_region_active_state[i];
    }
    step["sigma"] = Vec(h.step_duration);
    json sig_active = json::array();
    for (int i = 0; i < h.trust_region_active_duration.size(); ++i) {
      sig_active.push_back(h.trust_region_active_duration[i]);
    }
    active["sigma"] = sig_active;
    hist.push_back(
        {{"iteration", h.iteration},
         {"objective", Num(h.model_objective)},
         {"cost", Num(h.cost)},
         {"merit", Num(h.merit)},
         {"step", step},
         {"trust_region_active_nodes", active},
         {"radius_factor", Num(h.radius_factor)},
         {"rho", Num(h.rho)},
         {"accepted", h.accepted},
         {"virtual_control_l1", Num(h.virtual_control_l1)},
         {"max_defect", Num(h.max_defect)},
         {"max_dynamics_defect", Num(h.max_dynamics_defect)},
         {"max_path_violation", Num(h.max_path_violation)},
         {"relaxation_gap", Num(h.relaxation_gap)},
         {"soft_defects", h.soft_defects},
         {"soft_path_rows", h.soft_path_rows},
         {"subproblem",
          {{"status", std::string(conic::ToString(h.subproblem_status))},
           {"iterations", h.subproblem_iterations},
           {"time_s", Num(h.subproblem_time_s)},
           {"assemble_time_s", Num(h.assemble_time_s)}}}});
  }
  const bool relaxed =
      spec.convexification == missions::Convexification::kRelaxed;
  json report = {
      {"method", "scp"},
      {"mode", std::string(scp::ToString(opt.mode))},
      {"transcription", std::string(missions::ToString(out.transcription))},
      {"convexification", relaxed ? "relaxed" : "quadratic"},
      {"scp_status", std::string(scp::ToString(r.status))},
      {"message", r.message},
      {"iterations", r.iterations},
      {"objective", Num(r.cost)},
      {"objective_definition", "J = integral of T^2/2 dt (trapezoid on nodes)"},
      {"thrust_squared_integral", Num(out.thrust_squared_integral)},
      {"transition_time_s", Num(out.transition_time_s)},
      {"max_defect", Num(r.max_defect)},
      {"timings_s",
       {{"linearize_assemble", Num(r.timings.linearize_assemble_s)},
        {"conic_setup", Num(r.timings.conic_setup_s)},
        {"conic_solve", Num(r.timings.conic_solve_s)},
        {"evaluate", Num(r.timings.evaluate_s)},
        {"total", Num(r.timings.total_s)}}},
      {"history", hist}};
  if (relaxed) {
    report["relaxation"] = {
        {"gap", Num(out.relaxation_gap)},
        {"lossless", out.relaxation_lossless},
        {"definition", "max over nodes of (u3 - u1^2 - u2^2) / Tmax^2"}};
  }
  return report;
}

json CruiseDescentCertificateJson(const missions::CruiseDescentOutcome& out) {
  // The SCP's verdict adds the terminal thresholds to the certificate's own.
  return CertificateJson(out.certificate, out.certified, 1e-6);
}

namespace {

// The "trajectory" of a cached cruise_descent response back into the
// engine's form, for a warm start. "" or why it cannot be used.
std::string TrajectoryFromJson(const json& j, ocp::Trajectory* out) {
  if (!j.is_object() || !j.contains("phases") || !j["phases"].is_array()) {
    return "cached plan has no phases";
  }
  auto row = [](const json& ph, const char* key, Eigen::VectorXd* v) {
    if (!ph.contains(key) || !ph[key].is_array()) return false;
    v->resize(static_cast<Eigen::Index>(ph[key].size()));
    for (size_t i = 0; i < ph[key].size(); ++i) {
      if (!ph[key][i].is_number()) return false;
      (*v)[static_cast<Eigen::Index>(i)] = ph[key][i].get<double>();
    }
    return true;
  };
  ocp::Trajectory t;
  for (const auto& ph : j["phases"]) {
    ocp::PhaseTrajectory p;
    Eigen::VectorXd v;
    if (!row(ph, "t", &p.t)) return "cached plan has no times";
    const int n = p.num_nodes();
    p.x.resize(4, n);
    const char* st[4] = {"x", "z", "Vx", "Vz"};
    for (int i = 0; i < 4; ++i) {
      if (!row(ph, st[i], &v) || v.size() != n) {
        return std::string("cached plan lacks ") + st[i];
      }
      p.x.row(i) = v.transpose();
    }
    const int nu = ph.contains("u3") ? 3 : 2;
    p.u.resize(nu, n);
    const char* uc[3] = {"u1", "u2", "u3"};
    for (int i = 0; i < nu; ++i) {
      if (!row(ph, uc[i], &v) || v.size() != n) {
        return std::string("cached plan lacks ") + uc[i];
      }
      p.u.row(i) = v.transpose();
    }
    t.phases.push_back(std::move(p));
  }
  t.control_interpolation = ocp::ControlInterpolation::kPiecewiseLinear;
  *out = std::move(t);
  return "";
}

PlanStatus MapNlpStatus(const missions::CruiseDescentNlpResult& r) {
  switch (r.refinement.status) {
    case nlp::Status::kSolved:
    case nlp::Status::kSolvedAcceptable:
      return r.certificate.passed ? PlanStatus::kOk : PlanStatus::kNoSolution;
    case nlp::Status::kMaxIterations:
    case nlp::Status::kMeshNotConverged:
      return PlanStatus::kNotConverged;
    case nlp::Status::kTimeLimit:
      return PlanStatus::kDeadline;
    case nlp::Status::kCancelled:
      return PlanStatus::kCancelled;
    case nlp::Status::kInfeasible:
    case nlp::Status::kNumericalFailure:
      return PlanStatus::kNoSolution;
    case nlp::Status::kInvalidInput:
      return PlanStatus::kInvalidInput;
    case nlp::Status::kNotRun:
      return PlanStatus::kInternal;
  }
  return PlanStatus::kInternal;
}

// Problem 1 in its original controls (T, theta) by Ipopt collocation with
// mesh refinement, judged by the same re-integration certificate.
PlanResponse SolveByNlp(const PlanRequest& request,
                        const missions::CruiseDescentSpec& spec,
                        const SolveControl& control) {
  PlanResponse resp;
  resp.request_id = request.request_id;
  missions::CruiseDescentNlpOptions opt;
  opt.settings.cancel = control.should_cancel;
  opt.settings.deadline = control.deadline;
  if (request.solver.tolerance) opt.mesh.tolerance = *request.solver.tolerance;
  opt.verify.terminal_tolerance = Eigen::Vector4d(1.0, 1.0, 0.1, 0.1);
  std::string bad = opt.Validate();
  if (!bad.empty()) {
    resp.status = PlanStatus::kInvalidInput;
    resp.message = "/solver: " + bad;
    return resp;
  }
  const missions::CruiseDescentNlpResult r =
      missions::SolveCruiseDescentNlp(spec, opt);
  resp.status = MapNlpStatus(r);
  resp.message = r.refinement.message;
  if (r.is_solved()) {
    resp.message += r.certificate.passed
                        ? "; certified by re-integration"
                        : "; the certificate failed: " + r.certificate.message;
  }
  if (r.is_solved() || !r.trajectory.phases.empty()) {
    json phases =
        PhasesJson(r.trajectory, [](const ocp::PhaseTrajectory& ph, json& j) {
          if (ph.u.rows() < 2) return;
          j["T"] = Vec(ph.u.row(0).transpose());
          j["theta_deg"] =
              Vec(ph.u.row(1).transpose() * (180.0 / std::numbers::pi));
        });
    resp.trajectory = {{"phases", phases},
                       {"units", UnitsJson()},
                       {"control_interpolation", "hermite_simpson"}};
  }
  json passes = json::array();
  for (const auto& pass : r.refinement.passes) {
    passes.push_back(json{{"iterations", pass.nlp_iterations},
                          {"intervals", pass.intervals},
                          {"max_error", Num(pass.max_error)}});
  }
  resp.report = {
      {"method", "nlp"},
      {"nlp_status", std::string(nlp::ToString(r.refinement.status))},
      {"message", r.refinement.message},
      {"iterations", r.refinement.total_iterations},
      {"objective", Num(r.half_thrust_squared)},
      {"objective_definition", "J = integral of T^2/2 dt (collocation)"},
      {"thrust_squared_integral", Num(r.thrust_squared_integral)},
      {"transition_time_s", Num(r.transition_time)},
      {"mesh",
       {{"max_error", Num(r.refinement.max_error)},
        {"tolerance", opt.mesh.tolerance},
        {"passes", passes}}},
      {"timings_s", {{"total", Num(r.refinement.total_seconds)}}}};
  resp.certificate = CertificateJson(r.certificate, r.certificate.passed,
                                     opt.verify.bound_tolerance_rel);
  return resp;
}

}  // namespace

PlanResponse CruiseDescentHandler::Solve(const PlanRequest& request,
                                         const SolveControl& control) const {
  PlanResponse resp;
  resp.request_id = request.request_id;
  try {
    missions::CruiseDescentSpec spec;
    missions::CruiseDescentSolveOptions opt;
    ValidationErrors errors;
    json solver = request.solver.extra.is_object() ? request.solver.extra
                                                   : json::object();
    if (request.solver.max_iterations) {
      solver["max_iterations"] = *request.solver.max_iterations;
    }
    if (request.solver.tolerance)
      solver["tolerance"] = *request.solver.tolerance;
    if (!CruiseDescentFromRequest(request.mission, solver, &spec, &opt,
                                  &errors)) {
      resp.status = PlanStatus::kInvalidInput;
      resp.message = errors.front().pointer + ": " + errors.front().message;
      return resp;
    }
    if (request.solver.method == Method::kNlp) {
      return SolveByNlp(request, spec, control);
    }
    ocp::Trajectory warm;
    std::string warm_note;
    if (control.warm_start != nullptr) {
      warm_note = TrajectoryFromJson(*control.warm_start, &warm);
      if (warm_note.empty()) opt.warm_start = &warm;
    }
    scp::Control ctl;
    ctl.should_cancel = control.should_cancel;
    ctl.deadline = control.deadline;
    if (control.on_progress) {
      ctl.on_iteration = [&](const scp::IterationRecord& h) {
        control.on_progress({h.iteration, h.cost});
      };
    }
    const missions::CruiseDescentOutcome out =
        missions::SolveCruiseDescent(spec, opt, ctl);
    resp.status = MapStatus(out);
    resp.message = out.scp.message;
    if (out.scp.status == scp::Status::kConverged && !out.certified) {
      resp.message += "; the certificate failed: " + out.certificate.message;
    } else if (out.certified) {
      resp.message += "; certified by re-integration";
    }
    if (spec.convexification == missions::Convexification::kRelaxed &&
        !out.relaxation_lossless && scp::HasIterate(out.scp.status)) {
      resp.message +=
          "; the relaxation u1^2 + u2^2 <= u3 is NOT lossless "
          "(gap " +
          std::to_string(out.relaxation_gap) + ")";
    }
    if (scp::HasIterate(out.scp.status)) {
      resp.trajectory = CruiseDescentTrajectoryJson(out);
    }
    resp.report = CruiseDescentReportJson(spec, opt, out);
    if (control.warm_start != nullptr) {
      resp.report["warm_start"] = {
          {"used", out.warm_started},
          {"message",
           out.warm_started
               ? std::string("re-meshed cached plan")
               : (warm_note.empty() ? out.warm_start_message : warm_note)}};
    }
    resp.certificate = CruiseDescentCertificateJson(out);
  } catch (const std::exception& ex) {
    resp = {};
    resp.request_id = request.request_id;
    resp.status = PlanStatus::kInternal;
    resp.message = std::string("cruise_descent: ") + ex.what();
  }
  return resp;
}

}  // namespace vertiplan::api
