#include "solver/conic/settings.h"

#include <cmath>
#include <sstream>

namespace vertiplan::conic {

namespace {

std::string Bad(const char* field, double value, const char* rule) {
  std::ostringstream os;
  os << "Settings." << field << " = " << value << ": " << rule;
  return os.str();
}

bool PositiveFinite(double v) { return std::isfinite(v) && v > 0.0; }

}  // namespace

bool IsKnownKktBackend(const std::string& name) {
  return name == "auto" || name == "ldl" || name == "eigen";
}

std::string Settings::Validate() const {
  if (max_iterations < 1) {
    return Bad("max_iterations", max_iterations, "must be >= 1");
  }
  if (!std::isfinite(time_limit_s) || time_limit_s < 0.0) {
    return Bad("time_limit_s", time_limit_s, "must be finite and >= 0");
  }
  if (!PositiveFinite(tol_feas)) {
    return Bad("tol_feas", tol_feas, "must be finite and > 0");
  }
  if (!PositiveFinite(tol_gap_abs)) {
    return Bad("tol_gap_abs", tol_gap_abs, "must be finite and > 0");
  }
  if (!PositiveFinite(tol_gap_rel)) {
    return Bad("tol_gap_rel", tol_gap_rel, "must be finite and > 0");
  }
  if (!PositiveFinite(tol_infeas)) {
    return Bad("tol_infeas", tol_infeas, "must be finite and > 0");
  }
  if (!std::isfinite(reduced_tol_factor) || reduced_tol_factor < 1.0) {
    return Bad("reduced_tol_factor", reduced_tol_factor,
               "must be finite and >= 1");
  }
  if (equilibrate_iterations < 0) {
    return Bad("equilibrate_iterations", equilibrate_iterations,
               "must be >= 0");
  }
  if (!std::isfinite(static_regularization) || static_regularization < 0.0) {
    return Bad("static_regularization", static_regularization,
               "must be finite and >= 0");
  }
  if (!std::isfinite(dynamic_regularization_eps) ||
      dynamic_regularization_eps < 0.0) {
    return Bad("dynamic_regularization_eps", dynamic_regularization_eps,
               "must be finite and >= 0");
  }
  if (!PositiveFinite(dynamic_regularization_delta)) {
    return Bad("dynamic_regularization_delta", dynamic_regularization_delta,
               "must be finite and > 0");
  }
  if (refinement_steps < 0) {
    return Bad("refinement_steps", refinement_steps, "must be >= 0");
  }
  if (!IsKnownKktBackend(kkt_backend)) {
    return "Settings.kkt_backend = \"" + kkt_backend +
           "\": must be one of \"auto\", \"ldl\", \"eigen\"";
  }
  if (!(step_fraction > 0.0 && step_fraction < 1.0)) {
    return Bad("step_fraction", step_fraction, "must be in (0, 1)");
  }
  if (!(min_step >= 0.0 && min_step < 1.0)) {
    return Bad("min_step", min_step, "must be in [0, 1)");
  }
  if (soc_expansion_min_dim < 3) {
    return Bad("soc_expansion_min_dim", soc_expansion_min_dim, "must be >= 3");
  }
  if (!(refinement_abs_tol >= 0.0) || !(refinement_rel_tol >= 0.0)) {
    return Bad("refinement_abs_tol", refinement_abs_tol,
               "refinement tolerances must be >= 0");
  }
  if (!(refinement_inexact_fraction >= 0.0 &&
        refinement_inexact_fraction < 1.0)) {
    return Bad("refinement_inexact_fraction", refinement_inexact_fraction,
               "must be in [0, 1)");
  }
  if (verbosity < 0 || verbosity > 2) {
    return Bad("verbosity", verbosity, "must be 0, 1 or 2");
  }
  return "";
}

}  // namespace vertiplan::conic
