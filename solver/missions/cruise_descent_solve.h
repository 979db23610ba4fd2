#pragma once

#include <functional>
#include <optional>
#include <string>

#include "solver/missions/cruise_descent.h"
#include "solver/scp/engine.h"
#include "solver/verify/certificate.h"

namespace vertiplan::missions {

enum class TranscriptionKind { kTrapezoidal, kFirstOrderHold };
std::string_view ToString(TranscriptionKind kind);

// How to solve a cruise_descent mission by SCP. Defaults: the robust mode on
// the first-order-hold transcription with continuous-time state bounds; the
// paper mode on the paper's trapezoidal collocation.
struct CruiseDescentSolveOptions {
  scp::Mode mode = scp::Mode::kRobust;
  std::optional<TranscriptionKind> transcription;  // default by mode
  int max_iterations = 50;
  double radius_factor = 1.0;  // trust region as a multiple of the paper's
  // Stopping tolerance (65): all components set to this value when given
  // (m, m/s, s); else the paper's epsilon.
  std::optional<double> tolerance;
  conic::Settings conic;
  // Robust mode: solve every subproblem to `conic`'s tolerances and let a
  // hard subproblem run to its iteration limit (scp::Options
  // inexact_defect_fraction = 0, nearly_infeasible_min_iterations = 0): the
  // loop as it was before those, for comparison. Default false.
  bool exact_subproblems = false;
  // Applied last to the engine options this function sets up (benchmarks:
  // earlier defaults as in-run baselines). Empty: none.
  std::function<void(scp::Options*)> adjust_engine;
  // A converged plan of a similar request (same phases), re-meshed and
  // rescaled onto this one as the initial guess (solver/guess/remesh.h).
  const ocp::Trajectory* warm_start = nullptr;

  std::string Validate() const;
  TranscriptionKind transcription_or_default() const {
    if (transcription) return *transcription;
    return mode == scp::Mode::kPaper ? TranscriptionKind::kTrapezoidal
                                     : TranscriptionKind::kFirstOrderHold;
  }
};

struct CruiseDescentOutcome {
  scp::Result scp;
  verify::Certificate certificate;
  // Mission judgement of the certificate: integrator ok, |position error| <
  // 1 m, |velocity error| < 0.1 m/s, no bound violated by more than 1e-6
  // relative.
  bool certified = false;
  double terminal_position_error_m = 0.0;
  double terminal_velocity_error_mps = 0.0;
  // Problem 4 only: largest (u3 - u1^2 - u2^2)/Tmax^2 (0 for Problem 5).
  double relaxation_gap = 0.0;
  bool relaxation_lossless = true;
  // The paper's Table 9 figure: integral of T^2 dt (= 2 J).
  double thrust_squared_integral = 0.0;
  double transition_time_s = 0.0;
  TranscriptionKind transcription = TranscriptionKind::kTrapezoidal;
  // Whether options.warm_start seeded the solve, else why not ("" when none
  // was given).
  bool warm_started = false;
  std::string warm_start_message;
};

// The cruise/descent problem without the control bounds its cones already
// imply (Problem 5: all four; Problem 4: all but u3 <= Tmax^2). The
// feasible set is the same; the SCP subproblems have fewer rows.
ocp::MultiPhaseProblem WithoutImpliedControlBounds(
    const ocp::MultiPhaseProblem& problem, bool relaxed);

// Builds, solves and verifies. Never throws; spec errors come back as
// scp status kInvalidInput with the message.
CruiseDescentOutcome SolveCruiseDescent(
    const CruiseDescentSpec& spec, const CruiseDescentSolveOptions& options,
    const scp::Control& control = {});

}  // namespace vertiplan::missions
