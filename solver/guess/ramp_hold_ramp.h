#pragma once

#include <utility>
#include <vector>

#include "solver/guess/straight_line.h"

namespace vertiplan::guess {

// Like StraightLine, but along every (position, velocity) state pair the
// velocity ramps linearly from its start value to a hold value, holds, and
// ramps to its end value, the hold value chosen so that the position (the
// exact integral) covers the phase's displacement. Ramps last
// |dv| / ramp_accel, at least min_ramp_fraction of the phase, at most a
// quarter. A kinematically consistent guess that respects a speed plateau,
// which a tight box trust region (47) needs from the first subproblem on.
ocp::Trajectory RampHoldRamp(
    const ocp::MultiPhaseProblem& problem, const std::vector<PhaseEnds>& ends,
    const std::vector<int>& nodes,
    const std::vector<std::pair<int, int>>& position_velocity,
    double ramp_accel = 0.25, double min_ramp_fraction = 0.02);

}  // namespace vertiplan::guess
