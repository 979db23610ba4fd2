#pragma once

#include <string>

#include "solver/ocp/trajectory.h"

namespace vertiplan::guess {

// Warm start across requests: re-meshes a converged trajectory of a similar
// mission onto the nodes of `target` (a guess for the new request with the
// same phases), rescaling each phase duration so the total matches the
// target's, and shifting the states by a correction that blends linearly in
// normalised time from the target's first-node state to its last-node state,
// so the boundary conditions of the new request hold exactly. Controls are
// sampled under the source's interpolation (u3 = u1^2 + u2^2 is added or
// dropped when the control counts are 2 and 3). Returns "" and overwrites
// *target, or why it could not (target untouched).
std::string RemeshOnto(const ocp::Trajectory& source, ocp::Trajectory* target);

}  // namespace vertiplan::guess
