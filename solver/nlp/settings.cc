#include "solver/nlp/settings.h"

#include <cmath>

namespace vertiplan::nlp {

std::string Settings::Validate() const {
  if (!(tolerance > 0.0)) return "tolerance: must be > 0";
  if (!(constraint_tolerance > 0.0)) return "constraint_tolerance: must be > 0";
  if (!(acceptable_tolerance >= tolerance))
    return "acceptable_tolerance: must be >= tolerance";
  if (max_iterations < 0) return "max_iterations: must be >= 0";
  if (!(max_cpu_seconds > 0.0)) return "max_cpu_seconds: must be > 0";
  if (linear_solver != "mumps")
    return "linear_solver: only \"mumps\" is available in this build";
  if (mu_strategy != "monotone" && mu_strategy != "adaptive") {
    return "mu_strategy: must be \"monotone\" or \"adaptive\"";
  }
  if (!(warm_mu_init > 0.0)) return "warm_mu_init: must be > 0";
  if (!(warm_start_mu_init > 0.0)) return "warm_start_mu_init: must be > 0";
  if (print_level < 0 || print_level > 12)
    return "print_level: must be in [0, 12]";
  if (mumps_pivot_order < 0 || mumps_pivot_order > 7 ||
      mumps_pivot_order == 1) {
    return "mumps_pivot_order: must be 0 or 2..7";
  }
  for (const auto& [state, control] : bound_integrator_states) {
    if (state < 0 || control < 0)
      return "bound_integrator_states: indices must be >= 0";
  }
  return "";
}

std::string MeshRefinementSettings::Validate() const {
  if (!(tolerance > 0.0)) return "mesh.tolerance: must be > 0";
  if (max_passes < 1) return "mesh.max_passes: must be >= 1";
  if (max_pieces < 2) return "mesh.max_pieces: must be >= 2";
  if (max_intervals_per_phase < 1)
    return "mesh.max_intervals_per_phase: must be >= 1";
  return "";
}

}  // namespace vertiplan::nlp
