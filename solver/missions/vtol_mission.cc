#include "solver/missions/vtol_mission.h"

#include <algorithm>

namespace vertiplan::missions {

std::string VtolMission::Validate() const {
  if (std::string m = vehicle.Validate(); !m.empty()) return "vehicle." + m;
  if (std::string m = limits.Validate(); !m.empty()) return "limits." + m;
  if (std::string m = volume.Validate(); !m.empty()) return "volume." + m;
  if (initial_state.size() != models::kNumTiltwingStates) {
    return "initial_state: must have 19 entries";
  }
  if (!initial_state.allFinite()) return "initial_state: must be finite";
  if (phases.empty()) return "phases: at least one";
  for (size_t p = 0; p < phases.size(); ++p) {
    const auto& d = phases[p];
    const std::string at = "phases[" + std::to_string(p) + "]";
    if (!(d.duration.lower > 0 && d.duration.upper >= d.duration.lower)) {
      return at + ".duration: need 0 < lower <= upper";
    }
    if (d.final.lower.size() != models::kNumTiltwingStates ||
        d.final.upper.size() != models::kNumTiltwingStates) {
      return at + ".final: must have 19 entries";
    }
    for (const auto& t : d.end_targets) {
      if (!(t.scale > 0) || !(t.lower <= t.upper)) {
        return at + ".end_targets: need scale > 0 and lower <= upper";
      }
    }
  }
  return "";
}

ocp::MultiPhaseProblem BuildVtolProblem(
    const VtolMission& mission,
    std::shared_ptr<const models::TiltwingModel> model, double rate_penalty_w,
    double body_rate_penalty_w, double envelope_backoff,
    const VtolRowBackoff& row_backoff) {
  ocp::MultiPhaseProblem prob;
  prob.name = mission.name;
  const int nx = models::kNumTiltwingStates;
  for (const auto& d : mission.phases) {
    prob.phases.push_back(MakeVtolPhase(model, mission.limits, mission.volume,
                                        d, rate_penalty_w, body_rate_penalty_w,
                                        envelope_backoff, row_backoff));
  }
  ocp::BoundaryCondition& init = prob.phases.front().initial;
  for (int i = 0; i < models::kActuator0; ++i) {
    init.lower[i] = init.upper[i] = mission.initial_state[i];
  }
  std::vector<int> all(nx);
  for (int i = 0; i < nx; ++i) all[i] = i;
  for (int p = 0; p + 1 < prob.num_phases(); ++p) {
    prob.linkages.push_back({p, p + 1, all});
  }
  return prob;
}

std::vector<ocp::PhaseTrajectory> StraightLineGuess(
    const std::vector<Eigen::VectorXd>& ends,
    const std::vector<double>& durations, int nodes) {
  std::vector<ocp::PhaseTrajectory> out;
  double t0 = 0.0;
  for (size_t p = 0; p + 1 < ends.size(); ++p) {
    ocp::PhaseTrajectory pt;
    pt.t.resize(nodes);
    pt.x.resize(ends[p].size(), nodes);
    pt.u = Eigen::MatrixXd::Zero(models::kNumActuators, nodes);
    for (int k = 0; k < nodes; ++k) {
      const double s = static_cast<double>(k) / (nodes - 1);
      pt.t[k] = t0 + s * durations[p];
      pt.x.col(k) = (1.0 - s) * ends[p] + s * ends[p + 1];
    }
    t0 += durations[p];
    out.push_back(std::move(pt));
  }
  return out;
}

void RatesFromActuatorStates(ocp::PhaseTrajectory* ph) {
  const int n = ph->num_nodes();
  if (n < 2) return;
  for (int k = 0; k < n; ++k) {
    const int a = std::max(0, k - 1), b = std::min(n - 1, k + 1);
    const double dt = std::max(1e-9, ph->t[b] - ph->t[a]);
    for (int i = 0; i < models::kNumActuators; ++i) {
      ph->u(i, k) = (ph->x(models::kActuator0 + i, b) -
                     ph->x(models::kActuator0 + i, a)) /
                    dt;
    }
  }
}

ocp::PhaseTrajectory JoinGuess(const ocp::PhaseTrajectory& guess,
                               const Eigen::VectorXd& start) {
  ocp::PhaseTrajectory out = guess;
  const int n = out.num_nodes();
  const Eigen::VectorXd d = start - guess.x.col(0);
  for (int k = 0; k < n; ++k) {
    const double fade = n > 1 ? 1.0 - static_cast<double>(k) / (n - 1) : 1.0;
    for (int j = 0; j < d.size(); ++j) {
      const bool shift = j == models::kX || j == models::kY;
      out.x(j, k) += (shift ? 1.0 : fade) * d[j];
    }
  }
  return out;
}

}  // namespace vertiplan::missions
