#include "solver/scp/ptr_options.h"

#include <cmath>
#include <sstream>

namespace vertiplan::scp {
namespace {

std::string Bad(const char* field, double v, const char* rule) {
  std::ostringstream os;
  os << "PtrOptions." << field << " = " << v << ": " << rule;
  return os.str();
}

bool NonNegative(const Eigen::VectorXd& v) {
  return v.allFinite() && (v.array() >= 0.0).all();
}

}  // namespace

std::string PtrOptions::Validate(int nx, int nu) const {
  if (max_iterations < 1)
    return Bad("max_iterations", max_iterations, "must be >= 1");
  if (!(virtual_control_weight > 0.0) ||
      !std::isfinite(virtual_control_weight)) {
    return Bad("virtual_control_weight", virtual_control_weight,
               "must be finite and > 0");
  }
  if (!(trust_region_weight > 0.0) || !std::isfinite(trust_region_weight)) {
    return Bad("trust_region_weight", trust_region_weight,
               "must be finite and > 0");
  }
  if (!(virtual_control_growth >= 1.0) ||
      !std::isfinite(virtual_control_growth)) {
    return Bad("virtual_control_growth", virtual_control_growth,
               "must be finite and >= 1 (1: fixed weight)");
  }
  if (!(virtual_control_weight_max >= virtual_control_weight) ||
      !std::isfinite(virtual_control_weight_max)) {
    return Bad("virtual_control_weight_max", virtual_control_weight_max,
               "must be finite and >= virtual_control_weight");
  }
  if (!(duration_step_ratio == 0.0 || duration_step_ratio > 1.0) ||
      !std::isfinite(duration_step_ratio)) {
    return Bad("duration_step_ratio", duration_step_ratio,
               "must be 0 (off) or finite and > 1");
  }
  if (!(acceptance_ratio >= 0.0) || !(acceptance_ratio < 1.0))
    return Bad("acceptance_ratio", acceptance_ratio, "must lie in [0, 1)");
  if (!(acceptance_ratio_good >= acceptance_ratio) ||
      !(acceptance_ratio_good <= acceptance_ratio_very_good)) {
    return Bad("acceptance_ratio_good", acceptance_ratio_good,
               "must lie in [acceptance_ratio, acceptance_ratio_very_good]");
  }
  if (!(acceptance_ratio_very_good < 1.0))
    return Bad("acceptance_ratio_very_good", acceptance_ratio_very_good,
               "must be < 1");
  if (!(trust_region_growth > 1.0) || !std::isfinite(trust_region_growth)) {
    return Bad("trust_region_growth", trust_region_growth,
               "must be finite and > 1");
  }
  if (!(trust_region_weight_max >= trust_region_weight) ||
      !std::isfinite(trust_region_weight_max)) {
    return Bad("trust_region_weight_max", trust_region_weight_max,
               "must be finite and >= trust_region_weight");
  }
  if (!(extrapolation >= 1.0) || !(extrapolation <= 3.0)) {
    return Bad("extrapolation", extrapolation, "must lie in [1, 3]");
  }
  if (!(tolerance_virtual_control > 0.0)) {
    return Bad("tolerance_virtual_control", tolerance_virtual_control,
               "must be > 0");
  }
  if (!(tolerance_trust_region > 0.0)) {
    return Bad("tolerance_trust_region", tolerance_trust_region, "must be > 0");
  }
  if (substeps < 0) return Bad("substeps", substeps, "must be >= 0");
  if (!(max_substep_s > 0.0))
    return Bad("max_substep_s", max_substep_s, "must be > 0");
  for (int i : continuous_time_states) {
    if (i < 0 || i >= nx)
      return Bad("continuous_time_states[]", i, "state index out of range");
  }
  const PtrObjective& o = objective;
  if (!(o.time_weight >= 0.0) || !std::isfinite(o.time_weight)) {
    return Bad("objective.time_weight", o.time_weight,
               "must be finite and >= 0");
  }
  if (o.state_square_weights.size() && (o.state_square_weights.size() != nx ||
                                        !NonNegative(o.state_square_weights))) {
    return "PtrOptions.objective.state_square_weights: size nx, all >= 0";
  }
  if (o.control_square_weights.size() &&
      (o.control_square_weights.size() != nu ||
       !NonNegative(o.control_square_weights))) {
    return "PtrOptions.objective.control_square_weights: size nu, all >= 0";
  }
  if (o.control_difference_weights.size() &&
      (o.control_difference_weights.size() != nu ||
       !NonNegative(o.control_difference_weights))) {
    return "PtrOptions.objective.control_difference_weights: size nu, all >= 0";
  }
  return conic.Validate();
}

}  // namespace vertiplan::scp
