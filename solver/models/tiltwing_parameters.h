#pragma once

#include <array>
#include <string>

namespace vertiplan::models {

// Vehicle data of the Vahana-like tilt-wing eVTOL (Table 3 of the take-off and
// landing paper; geometry, aerodynamics and propeller data the paper leaves
// out as calibrated in docs/tiltwing.md, section "Vehicle data"). SI units,
// angles in rad. Body frame FRD with origin at the cg.
struct TiltwingParameters {
  double mass_kg = 575.0;
  double gravity_mps2 = 9.81;
  double air_density_kgpm3 = 1.225;

  // Two identical wings (S_ref = 2 b c = 8.04 m^2).
  double wing_span_m = 6.0;
  double wing_chord_m = 0.67;
  double oswald = 0.68;
  double cd0_wing = 0.012;
  double cl0 = 0.0;
  double cl_alpha = 3.85;  // calibrated: CL_max 0.935 -> V_s = 35 m/s
  double cd_max = 1.26;    // flat plate at 90 deg
  double blend_alpha_rad = 0.3141592653589793;  // 18 deg
  double blend_steepness = 40.0;                // 1/rad
  double flap_effectiveness = 0.5;              // tau
  std::array<double, 3> front_pivot_m = {1.50, 0.0, 0.30};
  std::array<double, 3> rear_pivot_m = {-1.70, 0.0, -0.60};
  std::array<double, 4> hub_y_m = {-2.85, -1.35, 1.35, 2.85};
  double root_strip_y_m = 0.3;
  double blown_fraction = 0.8;
  double slipstream_factor = 1.6;
  double hub_offset_m = 0.6;  // pivot (c/4) to hub along the thrust axis

  // Fuselage drag areas (x, y, z) and the vertical fin.
  std::array<double, 3> fuselage_drag_area_m2 = {0.35, 2.0, 2.0};
  double fin_area_m2 = 0.6;
  double fin_cl_alpha = 3.0;
  std::array<double, 3> fin_position_m = {-1.7, 0.0, -0.9};

  // Propellers (8, in 4 speed groups FL, FR, RL, RR).
  double prop_diameter_m = 1.5;
  double ct0 = 0.0887;  // n-based static thrust coefficient
  double j0 = 1.3;      // advance ratio of zero thrust
  double kappa = 1.2;   // induced-power factor
  double solidity = 0.127;
  double blade_cd0 = 0.0163;  // calibrated: Q(2800 rpm, static) = 102 Nm
  double normal_force_factor = 0.168;
  double motor_efficiency = 0.85;
  double prop_inertia_kgm2 = 0.15;
  std::array<double, 4> spin = {+1.0, -1.0, -1.0, +1.0};  // per group

  // Rigid-body inertia about the cg (constant; I_xz = int xz dm).
  double ixx = 805.0, iyy = 875.0, izz = 1416.0, ixz = 124.0;

  // Smoothing constants (keep every expression C1 at hover and at rest).
  double speed_epsilon_mps = 0.1;
  double angle_epsilon_mps = 1.0;    // strip angle of attack in reversed flow
  double omega_epsilon_radps = 1.0;  // Q = P w / (w^2 + eps^2)
  double thrust_loading_epsilon = 1.0;      // m^2/s^2, soft max(T/(rho A), 0)
  bool allow_regeneration = false;          // else P_el uses a soft max(P, 0)
  double regeneration_smoothing_w = 200.0;  // width of that soft max

  double wing_area_m2() const { return wing_span_m * wing_chord_m; }
  double reference_area_m2() const { return 2.0 * wing_area_m2(); }
  double disk_area_m2() const;

  // Empty when valid; otherwise "<field> = <value>: <rule>".
  std::string Validate() const;
};

// Limits of Tables 5 and 6 of the paper (rates of the actuator states are the
// NLP controls).
struct TiltwingLimits {
  double omega_max_radps = 293.21531433504737;  // 2800 rpm
  double omega_rate_max = 250.0;                // rad/s^2
  double tilt_max_rad = 1.5707963267948966;     // 90 deg
  double tilt_rate_max = 1.0471975511965976;    // 60 deg/s
  double flap_max_rad = 0.3490658503988659;     // 20 deg
  double flap_rate_max = 1.5707963267948966;    // 90 deg/s
  double torque_max_nm = 102.0;
  double prop_power_max_w = 30.0e3;
  double total_power_max_w = 204.0e3;
  double thrust_min_n = 20.0;

  std::string Validate() const;
};

}  // namespace vertiplan::models
