#include "solver/ocp/multi_phase_problem.h"

#include "solver/ocp/autodiff.h"

#include <algorithm>
#include <cmath>
#include <string>

namespace vertiplan::ocp {
namespace {

std::string Field(int p, const std::string& f) {
  return "phases[" + std::to_string(p) + "]." + f;
}

bool SizeIs(const Eigen::VectorXd& v, int n) { return v.size() == n; }

std::string CheckRange(const Eigen::VectorXd& lo, const Eigen::VectorXd& hi,
                       int n, const std::string& name) {
  if (!SizeIs(lo, n) || !SizeIs(hi, n)) {
    return name + ": lower/upper must have size " + std::to_string(n);
  }
  for (int i = 0; i < n; ++i) {
    if (std::isnan(lo[i]) || std::isnan(hi[i]) || lo[i] > hi[i]) {
      return name + "[" + std::to_string(i) +
             "]: need lower <= upper and no NaN";
    }
  }
  return "";
}

std::string CheckPhase(const Phase& ph, int p) {
  if (!ph.model) return Field(p, "model") + ": must be set";
  const int nx = ph.num_states();
  const int nu = ph.num_controls();
  // Derivatives are taken over a node (nx + nu inputs) and over a Mayer term
  // (both ends and the duration, 2 nx + 1); the AD scalars have fixed
  // capacity and release builds would not check it.
  if (!CheckAdCapacity(std::max(nx + nu, 2 * nx + 1))) {
    return Field(p, "model") + ": " + std::to_string(nx) + " states and " +
           std::to_string(nu) +
           " controls exceed the derivative capacity (nx + nu and 2 nx + 1 "
           "must be at most " +
           std::to_string(kAdMaxDerivatives) + ")";
  }
  if (ph.parameters.size() != ph.model->num_parameters()) {
    return Field(p, "parameters") + ": size must equal model parameters";
  }
  const Duration& d = ph.duration;
  if (!(d.lower > 0.0) || !(d.upper >= d.lower) || !std::isfinite(d.upper)) {
    return Field(p, "duration") + ": need 0 < lower <= upper < inf";
  }
  if (!(d.guess >= d.lower && d.guess <= d.upper)) {
    return Field(p, "duration.guess") + ": must lie in [lower, upper]";
  }
  for (auto* e : {&ph.initial, &ph.final}) {
    const std::string n = e == &ph.initial ? "initial" : "final";
    if (auto s = CheckRange(e->lower, e->upper, nx, Field(p, n)); !s.empty()) {
      return s;
    }
  }
  if (auto s = CheckRange(ph.state_lower, ph.state_upper, nx,
                          Field(p, "state bounds"));
      !s.empty()) {
    return s;
  }
  if (auto s = CheckRange(ph.control_lower, ph.control_upper, nu,
                          Field(p, "control bounds"));
      !s.empty()) {
    return s;
  }
  for (const auto& c : ph.linear_constraints) {
    const int r = c.rows();
    if (c.Cx.rows() != r || c.Cx.cols() != nx || c.Cu.rows() != r ||
        c.Cu.cols() != nu || c.upper.size() != r) {
      return Field(p, "linear_constraints[" + c.name + "]") +
             ": Cx must be rows x nx, Cu rows x nu";
    }
  }
  for (const auto& c : ph.soc_constraints) {
    const int k = c.dim();
    if (k < 1 || c.Ax.rows() != k || c.Ax.cols() != nx || c.Au.rows() != k ||
        c.Au.cols() != nu || c.cx.size() != nx || c.cu.size() != nu) {
      return Field(p, "soc_constraints[" + c.name + "]") +
             ": Ax k x nx, Au k x nu, cx nx, cu nu, k >= 1";
    }
  }
  if (const auto* q = ph.running_cost ? ph.running_cost->quadratic() : nullptr;
      q) {
    const int n = nx + nu;
    if (q->W.rows() != n || q->W.cols() != n || q->w.size() != n) {
      return Field(p, "running_cost") + ": quadratic form must be (nx+nu)";
    }
  }
  if (ph.mayer.final_state_weights.size() != 0 &&
      ph.mayer.final_state_weights.size() != nx) {
    return Field(p, "mayer.final_state_weights") + ": size nx or empty";
  }
  if (ph.state_scale.size() != 0 &&
      (ph.state_scale.size() != nx || !(ph.state_scale.array() > 0).all())) {
    return Field(p, "state_scale") + ": size nx, all > 0, or empty";
  }
  if (ph.control_scale.size() != 0 && (ph.control_scale.size() != nu ||
                                       !(ph.control_scale.array() > 0).all())) {
    return Field(p, "control_scale") + ": size nu, all > 0, or empty";
  }
  if (!(ph.duration_scale > 0.0)) {
    return Field(p, "duration_scale") + ": must be > 0";
  }
  return "";
}

}  // namespace

std::string MultiPhaseProblem::Validate() const {
  if (phases.empty()) return "phases: need at least one phase";
  for (int p = 0; p < num_phases(); ++p) {
    if (auto s = CheckPhase(phases[p], p); !s.empty()) return s;
  }
  for (size_t k = 0; k < linkages.size(); ++k) {
    const Linkage& l = linkages[k];
    const std::string f = "linkages[" + std::to_string(k) + "]";
    if (l.from_phase < 0 || l.to_phase >= num_phases() ||
        l.to_phase != l.from_phase + 1) {
      return f + ": must join consecutive phases (to = from + 1)";
    }
    for (int i : l.states) {
      if (i < 0 || i >= phases[l.from_phase].num_states() ||
          i >= phases[l.to_phase].num_states()) {
        return f + ".states: index out of range";
      }
    }
  }
  for (size_t k = 0; k < duration_constraints.size(); ++k) {
    const DurationConstraint& c = duration_constraints[k];
    const std::string f = "duration_constraints[" + std::to_string(k) + "]";
    if (static_cast<int>(c.coefficients.size()) != num_phases()) {
      return f + ".coefficients: one per phase";
    }
    if (!(c.lower <= c.upper)) return f + ": need lower <= upper";
  }
  return "";
}

}  // namespace vertiplan::ocp
