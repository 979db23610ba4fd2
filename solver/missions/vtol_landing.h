#pragma once

#include <string>
#include <vector>

#include "solver/missions/vtol_mission.h"
#include "solver/missions/vtol_procedure.h"
#include "solver/missions/vtol_solve.h"
#include "solver/missions/vtol_takeoff.h"

namespace vertiplan::missions {

// Table 8 as a VtolMission: (1) approach from the start (wing-borne trim at
// start_speed) to the LDP height above the approach surface, (2) landing on
// the pad at rest inside the procedure volume with the sink rate at most
// max_sink. V <= V_REF at the LDP holds through phase 2's path row
// V <= V_REF.
VtolMission LandingMission(const VtolLandingSpec& spec,
                           const models::TiltwingParameters& vehicle = {},
                           const models::TiltwingLimits& limits = {});

// The landing guess built backwards from the pad: a path above the
// approach surface (start -> LDP at x_ldp -> hover above the pad at h2 ->
// vertical descent), a speed schedule along it, and at every node the
// quasi-steady level trim for that speed and path angle (continued from
// the pad outwards: differential-thrust branch below 36 m/s, elevator
// branch above); actuator rates by differences. Dynamically it is only
// approximately feasible (trims, not a flight).
VtolGuess LandingTrimGuess(const VtolLandingSpec& spec,
                           const models::TiltwingParameters& vehicle,
                           int nodes);
// The INDI flights of the landing pilot schedules (fails while the
// approach conversion departs; see docs/tiltwing.md).
VtolGuess LandingFlownGuess(const VtolLandingSpec& spec,
                            const models::TiltwingParameters& vehicle,
                            int nodes);
VtolGuess LandingStraightLineGuess(const VtolLandingSpec& spec,
                                   const models::TiltwingParameters& vehicle,
                                   int nodes);

// kFlown: the INDI flights if both phases fly, else the trim guess (the
// result's message says which). Never throws.
VtolResult SolveVtolLanding(const VtolLandingSpec& spec,
                            const VtolSolveOptions& options,
                            VtolGuessKind guess = VtolGuessKind::kFlown,
                            const models::TiltwingParameters& vehicle = {});

}  // namespace vertiplan::missions
