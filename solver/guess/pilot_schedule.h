#pragma once

#include <Eigen/Dense>
#include <string>
#include <vector>

#include "solver/guess/flight_sim.h"
#include "solver/missions/vtol_procedure.h"
#include "solver/models/tiltwing.h"

namespace vertiplan::guess {

// One phase's pilot: a guidance law (velocity in the control frame and yaw
// rate as functions of the state) generated from the mission geometry and
// the phase's end conditions, the end condition itself and a time budget.
struct PhasePlan {
  std::string name;
  PilotLaw pilot;
  EndCondition end;
  double max_duration_s = 120.0;
  double roll_limit_rad = 15.0 * M_PI / 180.0;
  double thrust_margin_n = 10.0;  // INDI rotor floor above T_min
};

// Take-off phases 0..3 (Table 7): initial take-off to V_TOSS, first and
// second climb segments, 90-degree turn to the waypoint. Each plan is made
// from the state where the previous phase ended.
PhasePlan TakeoffPhasePlan(int phase, const missions::VtolTakeoffSpec& spec,
                           const Eigen::VectorXd& x_start);
// Landing phases 0..1 (Table 8): approach to the LDP, landing on the pad.
PhasePlan LandingPhasePlan(int phase, const missions::VtolLandingSpec& spec,
                           const Eigen::VectorXd& x_start);

// Start states: at rest on the pad in hover trim; at the landing start in
// the wing-borne level trim at its speed.
Eigen::VectorXd TakeoffInitialState(const models::TiltwingModel& model);
Eigen::VectorXd LandingInitialState(const models::TiltwingModel& model,
                                    const missions::VtolLandingSpec& spec);

// Flies every phase in turn, each from the previous one's final state.
// Stops after a phase that does not reach its end condition.
std::vector<FlightRecord> FlyTakeoff(const models::TiltwingModel& model,
                                     const missions::VtolTakeoffSpec& spec,
                                     const FlightSimOptions& options);
std::vector<FlightRecord> FlyLanding(const models::TiltwingModel& model,
                                     const missions::VtolLandingSpec& spec,
                                     const FlightSimOptions& options);

}  // namespace vertiplan::guess
