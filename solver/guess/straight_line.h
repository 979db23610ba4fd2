#pragma once

#include <Eigen/Dense>
#include <vector>

#include "solver/ocp/multi_phase_problem.h"
#include "solver/ocp/trajectory.h"

namespace vertiplan::guess {

// What a straight-line guess needs per phase: the states at both ends, the
// duration and a constant control.
struct PhaseEnds {
  Eigen::VectorXd start_state, end_state, control;
  double duration = 0.0;
};

// States linearly interpolated between the phase ends on `nodes` uniform
// nodes per phase, controls constant (step 1 of the paper's SCP: "simple
// linear interpolation between the initial and final states").
ocp::Trajectory StraightLine(const ocp::MultiPhaseProblem& problem,
                             const std::vector<PhaseEnds>& ends,
                             const std::vector<int>& nodes);

}  // namespace vertiplan::guess
