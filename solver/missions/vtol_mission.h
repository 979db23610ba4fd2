#pragma once

#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "solver/missions/vtol_phase.h"
#include "solver/models/tiltwing.h"
#include "solver/ocp/multi_phase_problem.h"
#include "solver/ocp/trajectory.h"

namespace vertiplan::missions {

// A VTOL mission as the optimiser sees it: the start, the phases in order
// (all 19 states linked between consecutive phases) and the volume.
struct VtolMission {
  std::string name;
  models::TiltwingParameters vehicle;
  models::TiltwingLimits limits;
  VtolProcedureVolume volume;
  // Start state (19). The rigid-body part (12) is fixed; the actuator
  // states are free within their limits (the paper fixes only those 12).
  Eigen::VectorXd initial_state;
  std::vector<VtolPhaseDefinition> phases;

  std::string Validate() const;
};

// The full multi-phase problem (objective: electric energy, free
// durations; plus rate_penalty_w (W) times the summed squared scaled
// actuator rates and body_rate_penalty_w times the body rates', see
// TiltwingElectricPower); Table 4 bounds tightened by the fraction
// envelope_backoff (VtolTable4Envelope), the load-factor rows by
// row_backoff (TiltwingPathConstraint). `model` must outlive the
// problem.
ocp::MultiPhaseProblem BuildVtolProblem(
    const VtolMission& mission,
    std::shared_ptr<const models::TiltwingModel> model,
    double rate_penalty_w = 0.0, double body_rate_penalty_w = 0.0,
    double envelope_backoff = 0.0, const VtolRowBackoff& row_backoff = {});

// Piecewise-linear straight line per phase between the given end states
// (phase p from ends[p] to ends[p + 1]), controls zero: the baseline guess.
std::vector<ocp::PhaseTrajectory> StraightLineGuess(
    const std::vector<Eigen::VectorXd>& ends,
    const std::vector<double>& durations, int nodes);

// Replaces the controls (actuator rates) by central differences of the
// actuator states between nodes: a flight recorded at the controller rate
// holds bang-like rates that, sampled at a few nodes, contradict the
// sampled actuator states.
void RatesFromActuatorStates(ocp::PhaseTrajectory* phase);

// The guess of a phase moved onto the state where the previous phase's
// solution ended: X, Y shifted, every other state corrected by the start
// difference fading linearly to zero at the end.
ocp::PhaseTrajectory JoinGuess(const ocp::PhaseTrajectory& guess,
                               const Eigen::VectorXd& start);

}  // namespace vertiplan::missions
