#pragma once

#include <string>

#include "solver/nlp/solver.h"
#include "solver/ocp/multi_phase_problem.h"
#include "solver/ocp/trajectory.h"
#include "solver/transcription/collocation_problem.h"
#include "solver/transcription/collocation_solution.h"

namespace vertiplan::nlp {

// The engine's problem description as a collocation problem. Per node:
// f = the model, L = the running cost, g = [linear rows; SOC rows written
// smoothly as |A z + a|^2 - (c'z + d)^2 <= 0 (plus c'z + d >= 0 when c != 0);
// nonconvex rows]. Linear Mayer terms become endpoint functions.
// `out` keeps pointers into `problem`'s models: `problem` must outlive it.
// Returns "" or a message naming what is not representable.
std::string ToCollocationProblem(const ocp::MultiPhaseProblem& problem,
                                 transcription::CollocationProblem& out);

// Mesh points as nodes (Hermite-Simpson midpoint controls in u_mid, control
// interpolation kHermiteSimpson), times shifted by initial_time. With
// all_points every collocation point (midpoints too) is a node and controls
// are piecewise linear: they then stay inside convex control bounds between
// nodes, which the quadratic Hermite-Simpson interpolant need not.
ocp::Trajectory ToTrajectory(const transcription::CollocationSolution& solution,
                             double initial_time, bool all_points = false);

// Samples a trajectory (e.g. an SCP solution) as a guess on any mesh: states
// linear between its nodes, controls by its interpolation.
InitialGuess GuessFromTrajectory(const ocp::Trajectory& trajectory);

}  // namespace vertiplan::nlp
