#include "api/missions/vtol_takeoff.h"

#include <cmath>

#include "api/missions/vtol_params.h"

namespace vertiplan::api {
namespace {
using nlohmann::json;
constexpr double kDeg = M_PI / 180.0;

const char* kFields[] = {"kind",       "waypoint_m",   "waypoint_heading_deg",
                         "v_toss_mps", "v_fto_mps",    "h_toss_max_m",
                         "h_climb1_m", "h_climb2_m",   "gradient1",
                         "gradient2",  "max_bank_deg", "volume",
                         "guess"};
}  // namespace

bool VtolTakeoffFromRequest(const json& mission, const json& solver,
                            missions::VtolTakeoffSpec* spec,
                            missions::VtolGuessKind* guess,
                            missions::VtolSolveOptions* options,
                            ValidationErrors* e) {
  const size_t before = e->size();
  if (!mission.is_object()) {
    e->push_back({"/mission", "wrong_type", "must be an object"});
    return false;
  }
  for (auto it = mission.begin(); it != mission.end(); ++it) {
    bool known = false;
    for (const char* f : kFields) known = known || it.key() == f;
    if (!known) {
      e->push_back({"/mission/" + it.key(), "unknown_field",
                    "unknown vtol_takeoff parameter (GET /v1/missions lists "
                    "them)"});
    }
  }
  missions::VtolTakeoffSpec s;
  const std::string p = "/mission";
  VtolVec3(mission, "waypoint_m", p, &s.waypoint_n, e);
  VtolNumber(mission, "waypoint_heading_deg", p, -180.0, 180.0, kDeg,
             &s.waypoint_heading_rad, e);
  VtolNumber(mission, "v_toss_mps", p, 1.0, 30.0, 1.0, &s.v_toss_mps, e);
  VtolNumber(mission, "v_fto_mps", p, 20.0, 60.0, 1.0, &s.v_fto_mps, e);
  VtolNumber(mission, "h_toss_max_m", p, 5.0, 200.0, 1.0, &s.h_toss_max_m, e);
  VtolNumber(mission, "h_climb1_m", p, 10.0, 1000.0, 1.0, &s.h_climb1_m, e);
  VtolNumber(mission, "h_climb2_m", p, 20.0, 3000.0, 1.0, &s.h_climb2_m, e);
  VtolNumber(mission, "gradient1", p, 0.0, 0.5, 1.0, &s.gradient1, e);
  VtolNumber(mission, "gradient2", p, 0.0, 0.5, 1.0, &s.gradient2, e);
  VtolNumber(mission, "max_bank_deg", p, 1.0, 30.0, kDeg, &s.max_bank_rad, e);
  VtolVolumeFromJson(mission, &s.volume, e);
  *guess = missions::VtolGuessKind::kFlown;
  VtolGuessFromJson(mission, guess, e);
  // The configuration measured to give a certified plan (docs/tiltwing.md):
  // the full problem straight from the flights on 8/8/12/10 intervals, three
  // mesh-refinement passes at 2e-3, 8 kW rate penalties, rows backed off
  // (0.025 g, 0.05 m/s of climb, 2 m of volume), the refinement passes
  // warm-started with the previous pass's multipliers and stopped on the
  // scaled KKT error, the actuator rates and positions bounded on their whole
  // interpolants, exact Hessians by forward-over-reverse (certified, 141
  // iterations, 9.9-10.1 s against 15.2 s with the differenced Hessians in
  // the same minutes). The request's solver fields override.
  *options = missions::VtolSolveOptions{};
  options->divide_and_conquer = false;
  options->intervals = {8, 8, 12, 10};
  options->refine_passes = 3;
  options->mesh_tolerance = 2e-3;
  options->rate_penalty_w = 8000.0;
  options->body_rate_penalty_w = 8000.0;
  options->row_backoff = missions::VtolRowBackoff{0.025, 0.05, 2.0};
  options->refine_warm_start = true;
  options->refine_warm_scaled_termination = true;
  options->bound_actuator_interpolants = true;
  options->reverse_mode_hessian = true;
  VtolSolverFromJson(solver, 4, options, e);
  if (e->size() == before)
    VtolSpecError(s.Validate(), "waypoint_n", "waypoint_m", e);
  *spec = s;
  return e->size() == before;
}

json VtolTakeoffHandler::Describe() const {
  return {
      {"kind", "vtol_takeoff"},
      {"vehicle", "tiltwing"},
      {"description",
       "Tilt-wing eVTOL vertical take-off in 4 phases (Table 7 of seed "
       "001), EASA MOC-2 procedure volume, minimum electric energy; "
       "divide and conquer from INDI-flown guesses"},
      {"parameters",
       {{"waypoint_m",
         "[X, Y, Z] N frame, Z down (default [2000, 600, "
         "-350])"},
        {"waypoint_heading_deg", "heading at the waypoint (90)"},
        {"v_toss_mps", "V_TOSS (11)"},
        {"v_fto_mps", "V_FTO (46)"},
        {"h_toss_max_m", "V_TOSS reached at or below (41.2)"},
        {"h_climb1_m", "end of the first climb segment (91.5)"},
        {"h_climb2_m", "end of the second climb segment (335.5)"},
        {"gradient1", "first segment tan(gamma) >= (0.045)"},
        {"gradient2", "second segment tan(gamma) >= (0.025)"},
        {"max_bank_deg", "bank limit of the guess's turn (20)"},
        {"volume", "{d_m 8, h1_m 3, h2_m 30.5, slope 0.125, outer_h_m 152}"},
        {"guess", "flown (default) | straight_line"},
        {"solver", VtolSolverDescription()}}}};
}

void VtolTakeoffHandler::Validate(const json& request_json,
                                  ValidationErrors* errors) const {
  ValidateVtolRequest<missions::VtolTakeoffSpec>(
      request_json, VtolTakeoffFromRequest, errors);
}

PlanResponse VtolTakeoffHandler::Solve(const PlanRequest& request,
                                       const SolveControl& control) const {
  return SolveVtolRequest<missions::VtolTakeoffSpec>(
      "vtol_takeoff", request, control, VtolTakeoffFromRequest,
      [](const missions::VtolTakeoffSpec& spec,
         const missions::VtolSolveOptions& options,
         missions::VtolGuessKind guess) {
        return missions::SolveVtolTakeoff(spec, options, guess);
      });
}

}  // namespace vertiplan::api
