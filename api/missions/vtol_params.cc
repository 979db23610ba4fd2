#include "api/missions/vtol_params.h"

#include <cmath>

#include "solver/models/tiltwing.h"

namespace vertiplan::api {
namespace {

using nlohmann::json;

json Num(double v) { return std::isfinite(v) ? json(v) : json(nullptr); }

void Err(ValidationErrors* e, std::string ptr, std::string code,
         std::string msg) {
  e->push_back({std::move(ptr), std::move(code), std::move(msg)});
}

}  // namespace

void VtolSpecError(const std::string& v, const std::string& spec_vector,
                   const std::string& request_vector, ValidationErrors* e) {
  if (v.empty()) return;
  std::string field = v.substr(0, v.find(':'));
  if (field == spec_vector) field = request_vector;
  if (field.rfind("volume.", 0) == 0) field[6] = '/';
  e->push_back({"/mission/" + field, "invalid_value", v});
}

void VtolNumber(const json& obj, const std::string& key, const std::string& ptr,
                double lo, double hi, double unit, double* out,
                ValidationErrors* e) {
  if (!obj.contains(key)) return;
  const json& v = obj[key];
  if (!v.is_number()) {
    Err(e, ptr + "/" + key, "wrong_type", "must be a number");
    return;
  }
  const double d = v.get<double>();
  if (!(d >= lo && d <= hi)) {
    Err(e, ptr + "/" + key, "out_of_range",
        "must be in [" + json(lo).dump() + ", " + json(hi).dump() + "] (got " +
            v.dump() + ")");
    return;
  }
  *out = d * unit;
}

void VtolVec3(const json& obj, const std::string& key, const std::string& ptr,
              Eigen::Vector3d* out, ValidationErrors* e) {
  if (!obj.contains(key)) return;
  const json& v = obj[key];
  if (!v.is_array() || v.size() != 3) {
    Err(e, ptr + "/" + key, "wrong_type", "must be an array of 3 numbers");
    return;
  }
  Eigen::Vector3d r;
  for (int i = 0; i < 3; ++i) {
    if (!v[i].is_number() || !std::isfinite(v[i].get<double>()) ||
        std::abs(v[i].get<double>()) > 1e5) {
      Err(e, ptr + "/" + key + "/" + std::to_string(i), "out_of_range",
          "must be a finite number with |value| <= 1e5");
      return;
    }
    r[i] = v[i].get<double>();
  }
  *out = r;
}

void VtolVolumeFromJson(const json& mission, missions::VtolProcedureVolume* vol,
                        ValidationErrors* e) {
  if (!mission.contains("volume")) return;
  const json& v = mission["volume"];
  const std::string p = "/mission/volume";
  if (!v.is_object()) {
    Err(e, p, "wrong_type", "must be an object");
    return;
  }
  for (auto it = v.begin(); it != v.end(); ++it) {
    const std::string& k = it.key();
    if (k != "d_m" && k != "h1_m" && k != "h2_m" && k != "slope" &&
        k != "outer_h_m") {
      Err(e, p + "/" + k, "unknown_field",
          "unknown; allowed: d_m, h1_m, h2_m, slope, outer_h_m");
    }
  }
  VtolNumber(v, "d_m", p, 2.0, 50.0, 1.0, &vol->d_m, e);
  VtolNumber(v, "h1_m", p, 0.0, 20.0, 1.0, &vol->h1_m, e);
  VtolNumber(v, "h2_m", p, 5.0, 100.0, 1.0, &vol->h2_m, e);
  VtolNumber(v, "slope", p, 0.02, 0.5, 1.0, &vol->slope, e);
  VtolNumber(v, "outer_h_m", p, 50.0, 1000.0, 1.0, &vol->outer_h_m, e);
}

void VtolGuessFromJson(const json& mission, missions::VtolGuessKind* kind,
                       ValidationErrors* e) {
  if (!mission.contains("guess")) return;
  const json& g = mission["guess"];
  const std::string s = g.is_string() ? g.get<std::string>() : "";
  if (s == "flown") {
    *kind = missions::VtolGuessKind::kFlown;
  } else if (s == "straight_line") {
    *kind = missions::VtolGuessKind::kStraightLine;
  } else {
    Err(e, "/mission/guess", "invalid_value",
        "must be \"flown\" or \"straight_line\"");
  }
}

void VtolSolverFromJson(const json& solver, int num_phases,
                        missions::VtolSolveOptions* o, ValidationErrors* e) {
  if (!solver.is_object()) return;
  const std::string p = "/solver";
  if (solver.contains("intervals")) {
    const json& iv = solver["intervals"];
    if (!iv.is_array() || static_cast<int>(iv.size()) != num_phases) {
      Err(e, p + "/intervals", "wrong_type",
          "must be an array of " + std::to_string(num_phases) +
              " integers (one per phase)");
    } else {
      o->intervals.clear();
      for (size_t i = 0; i < iv.size(); ++i) {
        if (!iv[i].is_number_integer() || iv[i].get<long long>() < 2 ||
            iv[i].get<long long>() > 200) {
          Err(e, p + "/intervals/" + std::to_string(i), "out_of_range",
              "must be an integer in [2, 200]");
          o->intervals.clear();
          break;
        }
        o->intervals.push_back(static_cast<int>(iv[i].get<long long>()));
      }
    }
  }
  VtolNumber(solver, "phase_tolerance", p, 1e-9, 1.0, 1.0, &o->phase_tolerance,
             e);
  VtolNumber(solver, "tolerance", p, 1e-9, 1.0, 1.0, &o->full_tolerance, e);
  if (solver.contains("max_iterations")) {
    const json& v = solver["max_iterations"];
    if (!v.is_number_integer() || v.get<long long>() < 1 ||
        v.get<long long>() > 100000) {
      Err(e, p + "/max_iterations", "out_of_range",
          "must be an integer in [1, 100000]");
    } else {
      o->full_max_iterations = static_cast<int>(v.get<long long>());
    }
  }
  for (const char* key : {"divide_and_conquer", "exact_hessian"}) {
    if (!solver.contains(key)) continue;
    if (!solver[key].is_boolean()) {
      Err(e, p + "/" + key, "wrong_type", "must be a boolean");
    } else if (std::string(key) == "divide_and_conquer") {
      o->divide_and_conquer = solver[key].get<bool>();
    } else {
      o->phase_exact_hessian = o->full_exact_hessian = solver[key].get<bool>();
    }
  }
}

json VtolSolverDescription() {
  return "{intervals: [per phase, 2..200], phase_tolerance (1e-3), tolerance "
         "(1e-5), max_iterations, divide_and_conquer (take-off false: the full "
         "problem "
         "from the flights, refined 3 times at 2e-3 from 8/8/12/10 "
         "intervals; landing false: the same, refined 6 times from 8 + 8 "
         "intervals), exact_hessian "
         "(every stage, default true)}";
}

PlanResponse VtolResponse(const PlanRequest& request,
                          const missions::VtolResult& r) {
  PlanResponse resp;
  resp.request_id = request.request_id;
  using missions::VtolStatus;
  switch (r.status) {
    case VtolStatus::kSolved:
      resp.status = PlanStatus::kOk;
      break;
    case VtolStatus::kNotCertified:
    case VtolStatus::kNotConverged:
      resp.status = PlanStatus::kNotConverged;
      break;
    case VtolStatus::kInvalidInput:
      resp.status = PlanStatus::kInvalidInput;
      break;
    case VtolStatus::kCancelled:
      resp.status = PlanStatus::kCancelled;
      break;
    case VtolStatus::kTimeLimit:
      resp.status = PlanStatus::kDeadline;
      break;
    case VtolStatus::kFailed:
      resp.status = PlanStatus::kNoSolution;
      break;
  }
  resp.message = r.message;
  if (missions::HasTrajectory(r.status) && r.trajectory.num_phases() > 0) {
    const models::TiltwingModel model;
    const auto sn = model.state_names(), cn = model.control_names();
    json phases = json::array();
    for (int p = 0; p < r.trajectory.num_phases(); ++p) {
      const auto& pt = r.trajectory.phases[p];
      json ph;
      ph["name"] = p < static_cast<int>(r.phases.size()) ? r.phases[p].name
                                                         : std::to_string(p);
      ph["t_s"] = json::array();
      for (int k = 0; k < pt.num_nodes(); ++k)
        ph["t_s"].push_back(Num(pt.t[k]));
      json states = json::object(), controls = json::object(),
           mid = json::object();
      for (int j = 0; j < pt.x.rows(); ++j) {
        json a = json::array();
        for (int k = 0; k < pt.num_nodes(); ++k) a.push_back(Num(pt.x(j, k)));
        states[sn[j]] = a;
      }
      for (int j = 0; j < pt.u.rows(); ++j) {
        json a = json::array(), b = json::array();
        for (int k = 0; k < pt.num_nodes(); ++k) a.push_back(Num(pt.u(j, k)));
        for (int k = 0; k < pt.u_mid.cols(); ++k)
          b.push_back(Num(pt.u_mid(j, k)));
        controls[cn[j]] = a;
        mid[cn[j]] = b;
      }
      ph["states"] = states;
      ph["controls"] = controls;
      ph["controls_mid"] = mid;
      phases.push_back(ph);
    }
    resp.trajectory = {{"phases", phases},
                       {"control_interpolation", "hermite_simpson"}};
  }
  json stages = json::array();
  for (const auto& s : r.stages) {
    stages.push_back({{"name", s.name},
                      {"status", nlp::ToString(s.status)},
                      {"iterations", s.iterations},
                      {"objective", Num(s.objective)},
                      {"end_violation", Num(s.end_violation)},
                      {"seconds", Num(s.seconds)},
                      {"variables", s.variables},
                      {"constraints", s.constraints}});
  }
  json phases = json::array();
  for (const auto& p : r.phases) {
    phases.push_back({{"name", p.name},
                      {"t0_s", Num(p.t0_s)},
                      {"tf_s", Num(p.tf_s)},
                      {"duration_s", Num(p.duration_s())},
                      {"energy_j", Num(p.energy_j)},
                      {"energy_kwh", Num(p.energy_kwh())},
                      {"energy_flown_j", Num(p.energy_flown_j)},
                      {"average_power_w", Num(p.average_power_w)},
                      {"peak_power_w", Num(p.peak_power_w)},
                      {"max_wing_alpha_rad", Num(p.max_wing_alpha_rad)},
                      {"max_blown_alpha_rad", Num(p.max_blown_alpha_rad)},
                      {"stall_seconds", Num(p.stall_seconds)}});
  }
  json history = json::array();
  for (const auto& h : r.history) {
    history.push_back({{"iteration", h.iteration},
                       {"objective", Num(h.objective)},
                       {"primal_infeasibility", Num(h.primal_infeasibility)},
                       {"dual_infeasibility", Num(h.dual_infeasibility)}});
  }
  resp.report = {{"method", "nlp_divide_and_conquer"},
                 {"status", missions::ToString(r.status)},
                 {"energy_j", Num(r.energy_j)},
                 {"guess_energy_j", Num(r.guess_energy_j)},
                 {"stages", stages},
                 {"phases", phases},
                 {"timings_s",
                  {{"guess", Num(r.times.guess_s)},
                   {"phases", Num(r.times.phases_s)},
                   {"full", Num(r.times.full_s)},
                   {"certificate", Num(r.times.certificate_s)},
                   {"total", Num(r.times.total_s)}}},
                 {"history", history}};
  const auto& c = r.certificate;
  resp.certificate = {{"passed", c.passed},
                      {"message", c.message},
                      {"max_defect", Num(c.max_defect)},
                      {"worst_defect", c.worst_defect},
                      {"max_violation", Num(c.max_violation)},
                      {"worst_violation", c.worst_violation},
                      {"max_volume_violation_m", Num(c.max_volume_violation_m)},
                      {"max_end_violation", Num(c.max_end_violation)},
                      {"stall_alpha_rad", Num(c.stall_alpha_rad)},
                      {"dense_points", c.dense_points}};
  return resp;
}

}  // namespace vertiplan::api
