#include "solver/transcription/collocation_problem.h"

#include <cmath>

namespace vertiplan::transcription {
namespace {

std::string CheckPair(const std::string& where, const char* name,
                      const Eigen::VectorXd& lo, const Eigen::VectorXd& hi,
                      int n) {
  if (lo.size() != n || hi.size() != n) {
    return where + "." + name + ": lower and upper must both have size " +
           std::to_string(n);
  }
  for (int i = 0; i < n; ++i) {
    if (std::isnan(lo[i]) || std::isnan(hi[i]) || lo[i] > hi[i]) {
      return where + "." + name + "[" + std::to_string(i) +
             "]: need lower <= upper, not NaN";
    }
  }
  return "";
}

}  // namespace

std::string CollocationProblem::Validate() const {
  if (phases.empty()) return "phases: at least one phase is required";
  for (size_t p = 0; p < phases.size(); ++p) {
    const CollocationPhase& ph = phases[p];
    const std::string where = "phases[" + std::to_string(p) + "]";
    if (!ph.functions) return where + ".functions: required";
    const int nx = ph.num_states(), nu = ph.num_controls(), ng = ph.num_path();
    if (nx <= 0) return where + ".functions: need at least one state";
    if (nu < 0 || ng < 0)
      return where + ".functions: negative control or path count";
    for (auto msg : {CheckPair(where, "x", ph.x_lower, ph.x_upper, nx),
                     CheckPair(where, "u", ph.u_lower, ph.u_upper, nu),
                     CheckPair(where, "g", ph.g_lower, ph.g_upper, ng),
                     CheckPair(where, "x0", ph.x0_lower, ph.x0_upper, nx),
                     CheckPair(where, "xf", ph.xf_lower, ph.xf_upper, nx)}) {
      if (!msg.empty()) return msg;
    }
    if (!(ph.duration_lower > 0.0) ||
        !(ph.duration_upper >= ph.duration_lower) ||
        !std::isfinite(ph.duration_upper)) {
      return where + ".duration: need 0 < lower <= upper < inf";
    }
    if (ph.mayer && ph.mayer->num_states() != nx) {
      return where + ".mayer: number of states differs from the dynamics";
    }
    if (ph.x_scale.size() != 0 && ph.x_scale.size() != nx)
      return where + ".x_scale: size nx";
    if (ph.u_scale.size() != 0 && ph.u_scale.size() != nu)
      return where + ".u_scale: size nu";
    if (ph.g_scale.size() != 0 && ph.g_scale.size() != ng)
      return where + ".g_scale: size ng";
  }
  const int np = static_cast<int>(phases.size());
  for (size_t l = 0; l < linkages.size(); ++l) {
    const StateLinkage& k = linkages[l];
    const std::string where = "linkages[" + std::to_string(l) + "]";
    if (k.from_phase < 0 || k.from_phase >= np || k.to_phase < 0 ||
        k.to_phase >= np || k.from_phase == k.to_phase) {
      return where + ": phases must be distinct and exist";
    }
    for (int i : k.states) {
      if (i < 0 || i >= phases[k.from_phase].num_states() ||
          i >= phases[k.to_phase].num_states()) {
        return where + ".states: index out of range";
      }
    }
  }
  for (size_t r = 0; r < duration_rows.size(); ++r) {
    const DurationRow& d = duration_rows[r];
    const std::string where = "duration_rows[" + std::to_string(r) + "]";
    if (static_cast<int>(d.coefficients.size()) != np)
      return where + ": one coefficient per phase";
    if (std::isnan(d.lower) || std::isnan(d.upper) || d.lower > d.upper) {
      return where + ": need lower <= upper";
    }
  }
  return "";
}

void CollocationProblem::LinkAllStates() {
  linkages.clear();
  for (size_t p = 0; p + 1 < phases.size(); ++p) {
    StateLinkage k{static_cast<int>(p), static_cast<int>(p) + 1, {}};
    for (int i = 0; i < phases[p].num_states(); ++i) k.states.push_back(i);
    linkages.push_back(k);
  }
}

}  // namespace vertiplan::transcription
