#pragma once

#include <string>
#include <vector>

#include "solver/missions/vtol_mission.h"
#include "solver/missions/vtol_procedure.h"
#include "solver/missions/vtol_solve.h"

namespace vertiplan::missions {

// Table 7 as a VtolMission: (1) initial take-off to V_TOSS below
// h_toss_max inside the procedure volume, (2) first climb segment
// (V >= V_TOSS, gradient, departure surface) to h_climb1, (3) second climb
// segment (gradient) to h_climb2 and V_FTO, (4) turn to the waypoint
// (V >= V_FTO, climbing). V = V_TOSS at the end of phase 1 and V >= V_FTO
// at the end of phase 3 hold through the next phase's path rows (with
// V <= V_TOSS on phase 1, which ends when V_TOSS is reached).
VtolMission TakeoffMission(const VtolTakeoffSpec& spec,
                           const models::TiltwingParameters& vehicle = {},
                           const models::TiltwingLimits& limits = {});

// Where the guesses come from.
enum class VtolGuessKind {
  kFlown,         // INDI flights of the pilot schedules (solver/guess)
  kStraightLine,  // linear between phase end states, hover actuators
};

struct VtolGuess {
  bool ok = false;
  std::string message;
  std::vector<ocp::PhaseTrajectory> phases;
  double seconds = 0.0;
};

// Each phase flown by the INDI controller from where the previous flight
// ended (FlyTakeoff) and resampled on `nodes` nodes.
VtolGuess TakeoffFlownGuess(const VtolTakeoffSpec& spec,
                            const models::TiltwingParameters& vehicle,
                            int nodes);
VtolGuess TakeoffStraightLineGuess(const VtolTakeoffSpec& spec,
                                   const models::TiltwingParameters& vehicle,
                                   int nodes);

// Guess, divide and conquer, full solve, certificate. Never throws.
VtolResult SolveVtolTakeoff(const VtolTakeoffSpec& spec,
                            const VtolSolveOptions& options,
                            VtolGuessKind guess = VtolGuessKind::kFlown,
                            const models::TiltwingParameters& vehicle = {});

}  // namespace vertiplan::missions
