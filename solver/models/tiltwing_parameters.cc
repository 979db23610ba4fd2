#include "solver/models/tiltwing_parameters.h"

#include <cmath>
#include <sstream>
#include <utility>

namespace vertiplan::models {
namespace {

std::string Positive(const char* field, double v) {
  if (std::isfinite(v) && v > 0.0) return "";
  std::ostringstream os;
  os << field << " = " << v << ": must be finite and > 0";
  return os.str();
}

}  // namespace

double TiltwingParameters::disk_area_m2() const {
  return M_PI * 0.25 * prop_diameter_m * prop_diameter_m;
}

std::string TiltwingParameters::Validate() const {
  for (auto [f, v] : {std::pair{"mass_kg", mass_kg},
                      {"gravity_mps2", gravity_mps2},
                      {"air_density_kgpm3", air_density_kgpm3},
                      {"wing_span_m", wing_span_m},
                      {"wing_chord_m", wing_chord_m},
                      {"oswald", oswald},
                      {"cl_alpha", cl_alpha},
                      {"cd_max", cd_max},
                      {"blend_alpha_rad", blend_alpha_rad},
                      {"blend_steepness", blend_steepness},
                      {"prop_diameter_m", prop_diameter_m},
                      {"ct0", ct0},
                      {"j0", j0},
                      {"kappa", kappa},
                      {"solidity", solidity},
                      {"motor_efficiency", motor_efficiency},
                      {"ixx", ixx},
                      {"iyy", iyy},
                      {"izz", izz},
                      {"speed_epsilon_mps", speed_epsilon_mps},
                      {"angle_epsilon_mps", angle_epsilon_mps},
                      {"omega_epsilon_radps", omega_epsilon_radps},
                      {"thrust_loading_epsilon", thrust_loading_epsilon},
                      {"regeneration_smoothing_w", regeneration_smoothing_w}}) {
    if (auto s = Positive(f, v); !s.empty()) return s;
  }
  if (!(blown_fraction > 0.0 && blown_fraction < 1.0)) {
    return "blown_fraction = " + std::to_string(blown_fraction) +
           ": must be in (0, 1)";
  }
  if (!(motor_efficiency <= 1.0)) {
    return "motor_efficiency = " + std::to_string(motor_efficiency) +
           ": must be <= 1";
  }
  if (!(ixx * izz > ixz * ixz)) {
    return "ixz = " + std::to_string(ixz) +
           ": inertia tensor must be positive definite (ixx izz > ixz^2)";
  }
  for (double s : spin) {
    if (s != 1.0 && s != -1.0) return "spin: each entry must be +1 or -1";
  }
  return "";
}

std::string TiltwingLimits::Validate() const {
  for (auto [f, v] : {std::pair{"omega_max_radps", omega_max_radps},
                      {"omega_rate_max", omega_rate_max},
                      {"tilt_max_rad", tilt_max_rad},
                      {"tilt_rate_max", tilt_rate_max},
                      {"flap_max_rad", flap_max_rad},
                      {"flap_rate_max", flap_rate_max},
                      {"torque_max_nm", torque_max_nm},
                      {"prop_power_max_w", prop_power_max_w},
                      {"total_power_max_w", total_power_max_w},
                      {"thrust_min_n", thrust_min_n}}) {
    if (auto s = Positive(f, v); !s.empty()) return s;
  }
  return "";
}

}  // namespace vertiplan::models
