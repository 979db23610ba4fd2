#include "api/missions/vtol_landing.h"

#include <cmath>

#include "api/missions/vtol_params.h"

namespace vertiplan::api {
namespace {
using nlohmann::json;
constexpr double kDeg = M_PI / 180.0;

const char* kFields[] = {"kind",    "start_m",   "start_speed_mps",
                         "h_ldp_m", "v_ref_mps", "max_sink_mps",
                         "volume",  "guess"};
}  // namespace

bool VtolLandingFromRequest(const json& mission, const json& solver,
                            missions::VtolLandingSpec* spec,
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
                    "unknown vtol_landing parameter (GET /v1/missions lists "
                    "them)"});
    }
  }
  missions::VtolLandingSpec s;
  const std::string p = "/mission";
  VtolVec3(mission, "start_m", p, &s.start_n, e);
  VtolNumber(mission, "start_speed_mps", p, 20.0, 60.0, 1.0, &s.start_speed_mps,
             e);
  VtolNumber(mission, "h_ldp_m", p, 10.0, 500.0, 1.0, &s.h_ldp_m, e);
  VtolNumber(mission, "v_ref_mps", p, 1.0, 40.0, 1.0, &s.v_ref_mps, e);
  VtolNumber(mission, "max_sink_mps", p, 0.5, 10.0, 1.0, &s.max_sink_mps, e);
  VtolVolumeFromJson(mission, &s.volume, e);
  *guess = missions::VtolGuessKind::kFlown;
  VtolGuessFromJson(mission, guess, e);
  // The configuration measured to give a certified plan (docs/tiltwing.md):
  // the full problem straight from the flights on 8 + 8 intervals, six
  // mesh-refinement passes at 2e-3, rate penalties of 8 kW, load factors
  // backed off 0.025 g, the refinement passes warm-started with the previous
  // pass's multipliers and stopped on the scaled KKT error, the actuator rates
  // and positions bounded on their whole interpolants (without them the
  // elevator rate overshot Table 5 between points; measured with the AMF
  // ordering: certified, 400 iterations, 53-57 s CPU). The request's solver
  // fields override.
  *options = missions::VtolSolveOptions{};
  options->divide_and_conquer = false;
  options->intervals = {8, 8};
  options->refine_passes = 6;
  options->mesh_tolerance = 2e-3;
  options->rate_penalty_w = 8000.0;
  options->body_rate_penalty_w = 8000.0;
  options->row_backoff.load_factor_g = 0.025;
  options->refine_warm_start = true;
  options->refine_warm_scaled_termination = true;
  options->bound_actuator_interpolants = true;
  VtolSolverFromJson(solver, 2, options, e);
  if (e->size() == before) VtolSpecError(s.Validate(), "start_n", "start_m", e);
  *spec = s;
  return e->size() == before;
}

json VtolLandingHandler::Describe() const {
  return {
      {"kind", "vtol_landing"},
      {"vehicle", "tiltwing"},
      {"description",
       "Tilt-wing eVTOL approach and vertical landing in 2 phases (Table "
       "8 of seed 001), EASA MOC-2 approach surface and procedure volume, "
       "minimum electric energy; divide and conquer"},
      {"parameters",
       {{"start_m",
         "[X, Y, Z] N frame, Z down (default [-1000, 0, -200]; "
         "the approach side is x < 0)"},
        {"start_speed_mps", "airspeed at the start, wing-borne trim (46)"},
        {"h_ldp_m", "landing decision point height (50)"},
        {"v_ref_mps", "landing reference speed at the LDP (20)"},
        {"max_sink_mps", "sink rate limit in phase 2 (4)"},
        {"volume", "{d_m 8, h1_m 3, h2_m 30.5, slope 0.125, outer_h_m 152}"},
        {"guess",
         "flown (default; the trim-sequence guess while the INDI "
         "approach departs) | straight_line"},
        {"solver", VtolSolverDescription()}}}};
}

void VtolLandingHandler::Validate(const json& request_json,
                                  ValidationErrors* errors) const {
  ValidateVtolRequest<missions::VtolLandingSpec>(
      request_json, VtolLandingFromRequest, errors);
}

PlanResponse VtolLandingHandler::Solve(const PlanRequest& request,
                                       const SolveControl& control) const {
  return SolveVtolRequest<missions::VtolLandingSpec>(
      "vtol_landing", request, control, VtolLandingFromRequest,
      [](const missions::VtolLandingSpec& spec,
         const missions::VtolSolveOptions& options,
         missions::VtolGuessKind guess) {
        return missions::SolveVtolLanding(spec, options, guess);
      });
}

}  // namespace vertiplan::api
