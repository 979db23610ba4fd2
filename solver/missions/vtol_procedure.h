#pragma once

#include <Eigen/Dense>
#include <string>

namespace vertiplan::missions {

// EASA MOC-2 SC-VTOL procedure volume and obstacle-free volume (Table 2 of
// the take-off/landing paper, recommended values) in the N frame (x along
// the centreline, h = -Z up), applied to the cg.
struct VtolProcedureVolume {
  double d_m = 8.0;          // VTOL dimension D
  double h1_m = 3.0;         // low hover height
  double h2_m = 30.5;        // high hover height
  double slope = 0.125;      // departure / approach surface
  double outer_h_m = 152.0;  // outer edge of the surfaces

  // Half-widths of the procedure volume at height h (x: D(1 + eta), y:
  // D(1 + eta / 2), eta = (h - h1) / (h2 - h1) clamped to [0, 1]).
  double HalfLengthX(double h) const;
  double HalfWidthY(double h) const;
  // Lowest admissible height at along-track x on the departure (x >= 0) or
  // approach (x <= 0) side: h2 + slope (|x| - 2D) beyond 2D.
  double SurfaceHeight(double x) const;
  std::string Validate() const;
};

// Take-off: Table 7 of the paper (4 phases), waypoint of phase 4.
struct VtolTakeoffSpec {
  VtolProcedureVolume volume;
  double v_toss_mps = 11.0;
  double v_fto_mps = 46.0;
  double h_toss_max_m = 41.2;  // V_TOSS at or below h2 + 10.7 m
  double h_climb1_m = 91.5;    // end of the first climb segment
  double h_climb2_m = 335.5;   // end of the second climb segment
  double gradient1 = 0.045;    // first climb segment, tan(gamma) >=
  double gradient2 = 0.025;    // second climb segment
  Eigen::Vector3d waypoint_n{2000.0, 600.0, -350.0};  // X, Y, Z
  double waypoint_heading_rad = M_PI / 2;
  double max_bank_rad = 20.0 * M_PI / 180.0;  // Table 4
  std::string Validate() const;
};

// Landing: Table 8 of the paper (2 phases). The start is at X = -1000 m:
// with psi = 0 (flying +x) and the approach surface on the x <= 0 side,
// Table 8's X = +1000 m would fly away from the pad (mirror image).
struct VtolLandingSpec {
  VtolProcedureVolume volume;
  Eigen::Vector3d start_n{-1000.0, 0.0, -200.0};
  double start_speed_mps = 46.0;
  double h_ldp_m = 50.0;
  double v_ref_mps = 20.0;
  double max_sink_mps = 4.0;  // phase 2
  std::string Validate() const;
};

}  // namespace vertiplan::missions
