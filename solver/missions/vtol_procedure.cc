#include "solver/missions/vtol_procedure.h"

#include <algorithm>
#include <cmath>

namespace vertiplan::missions {

double VtolProcedureVolume::HalfLengthX(double h) const {
  const double eta = std::clamp((h - h1_m) / (h2_m - h1_m), 0.0, 1.0);
  return d_m * (1.0 + eta);
}

double VtolProcedureVolume::HalfWidthY(double h) const {
  const double eta = std::clamp((h - h1_m) / (h2_m - h1_m), 0.0, 1.0);
  return d_m * (1.0 + 0.5 * eta);
}

double VtolProcedureVolume::SurfaceHeight(double x) const {
  return h2_m + slope * std::max(0.0, std::abs(x) - 2.0 * d_m);
}

std::string VtolProcedureVolume::Validate() const {
  if (!(d_m > 0)) return "d_m: must be > 0";
  if (!(h1_m >= 0 && h2_m > h1_m)) return "h2_m: must be > h1_m >= 0";
  if (!(slope > 0)) return "slope: must be > 0";
  if (!(outer_h_m > h2_m)) return "outer_h_m: must be > h2_m";
  return "";
}

std::string VtolTakeoffSpec::Validate() const {
  if (auto s = volume.Validate(); !s.empty()) return "volume." + s;
  if (!(v_toss_mps > 0 && v_fto_mps > v_toss_mps)) {
    return "v_fto_mps: must be > v_toss_mps > 0";
  }
  if (!(h_toss_max_m > volume.h2_m)) return "h_toss_max_m: must be > h2";
  if (!(h_climb1_m > h_toss_max_m && h_climb2_m > h_climb1_m)) {
    return "h_climb2_m: need h_toss_max_m < h_climb1_m < h_climb2_m";
  }
  if (!(-waypoint_n.z() >= h_climb2_m)) {
    return "waypoint_n: height (-Z) must be >= h_climb2_m (no descent)";
  }
  if (!(waypoint_n.x() > 0)) return "waypoint_n: X must be > 0 (departure)";
  if (!(max_bank_rad > 0 && max_bank_rad < 0.6)) {
    return "max_bank_rad: must be in (0, 0.6)";
  }
  return "";
}

std::string VtolLandingSpec::Validate() const {
  if (auto s = volume.Validate(); !s.empty()) return "volume." + s;
  if (!(start_n.x() < 0)) return "start_n: X must be < 0 (approach side)";
  if (!(-start_n.z() > h_ldp_m)) return "start_n: height must exceed h_ldp";
  if (!(-start_n.z() >= volume.SurfaceHeight(start_n.x()))) {
    return "start_n: below the approach surface";
  }
  if (!(h_ldp_m > volume.h2_m)) return "h_ldp_m: must be > h2";
  if (!(v_ref_mps > 0 && start_speed_mps > v_ref_mps)) {
    return "v_ref_mps: must be in (0, start_speed_mps)";
  }
  if (!(max_sink_mps > 0)) return "max_sink_mps: must be > 0";
  return "";
}

}  // namespace vertiplan::missions
