#include "solver/scp/options.h"

#include <cmath>
#include <sstream>

namespace vertiplan::scp {

std::string_view ToString(Mode mode) {
  return mode == Mode::kPaper ? "paper" : "robust";
}

std::string Options::Validate(int num_phases) const {
  std::ostringstream os;
  auto bad = [&](const char* f, double v, const char* rule) {
    os << "Options." << f << " = " << v << ": " << rule;
    return os.str();
  };
  if (max_iterations < 1) return bad("max_iterations", max_iterations, ">= 1");
  const size_t np = static_cast<size_t>(num_phases);
  if (trust_region_state.size() != np || trust_region_duration.size() != np) {
    return bad("trust_region_state/duration", trust_region_state.size(),
               "one entry per phase");
  }
  if (tolerance_state.size() != np || tolerance_duration.size() != np) {
    return bad("tolerance_state/duration", tolerance_state.size(),
               "one entry per phase");
  }
  for (size_t p = 0; p < np; ++p) {
    if (!(trust_region_state[p].array() > 0).all() ||
        !(trust_region_duration[p] > 0)) {
      return bad("trust_region", static_cast<double>(p), "all radii > 0");
    }
    if (!(tolerance_state[p].array() > 0).all() ||
        !(tolerance_duration[p] > 0)) {
      return bad("tolerance", static_cast<double>(p), "all tolerances > 0");
    }
  }
  if (!(radius_factor > 0)) return bad("radius_factor", radius_factor, "> 0");
  if (!(virtual_control_weight > 0)) {
    return bad("virtual_control_weight", virtual_control_weight, "> 0");
  }
  if (!(defect_tolerance > 0)) {
    return bad("defect_tolerance", defect_tolerance, "> 0");
  }
  if (!(merit_tolerance >= 0)) {
    return bad("merit_tolerance", merit_tolerance, ">= 0");
  }
  if (!(rho0 <= rho1 && rho1 <= rho2)) {
    return bad("rho1", rho1, "need rho0 <= rho1 <= rho2");
  }
  if (!(shrink > 0 && shrink < 1)) return bad("shrink", shrink, "in (0, 1)");
  if (!(grow >= 1)) return bad("grow", grow, ">= 1");
  if (!(min_radius_factor > 0 && min_radius_factor <= max_radius_factor)) {
    return bad("min_radius_factor", min_radius_factor,
               "in (0, max_radius_factor]");
  }
  if (!(rejection_exponent >= 0)) {
    return bad("rejection_exponent", rejection_exponent, ">= 0");
  }
  if (!(rejection_target_rho > rho0 && rejection_target_rho < 1)) {
    return bad("rejection_target_rho", rejection_target_rho, "in (rho0, 1)");
  }
  if (!(proximal_weight >= 0)) {
    return bad("proximal_weight", proximal_weight, ">= 0");
  }
  if (!(endgame_defect >= 0)) {
    return bad("endgame_defect", endgame_defect, ">= 0");
  }
  if (!(endgame_safety > 0 && endgame_safety <= 1)) {
    return bad("endgame_safety", endgame_safety, "in (0, 1]");
  }
  if (!(infeasible_defect > defect_tolerance)) {
    return bad("infeasible_defect", infeasible_defect, "> defect_tolerance");
  }
  if (stall_iterations < 0) {
    return bad("stall_iterations", stall_iterations, ">= 0");
  }
  if (!(stall_tolerance >= 0)) {
    return bad("stall_tolerance", stall_tolerance, ">= 0");
  }
  if (!(inexact_defect_fraction >= 0)) {
    return bad("inexact_defect_fraction", inexact_defect_fraction, ">= 0");
  }
  if (!(inexact_max_tolerance > 0 && inexact_max_tolerance <= 1e-2)) {
    return bad("inexact_max_tolerance", inexact_max_tolerance, "in (0, 1e-2]");
  }
  if (!(warm_start_weight >= 0 && warm_start_weight < 1)) {
    return bad("warm_start_weight", warm_start_weight, "in [0, 1)");
  }
  if (nearly_infeasible_min_iterations < 0) {
    return bad("nearly_infeasible_min_iterations",
               nearly_infeasible_min_iterations, ">= 0");
  }
  if (!(cost_scale >= 0)) return bad("cost_scale", cost_scale, ">= 0");
  return conic.Validate();
}

}  // namespace vertiplan::scp
