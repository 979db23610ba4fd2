#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "solver/missions/runway_landing.h"

namespace vertiplan::missions {

// Outcome labels of Algorithm 2 of the landing paper, and kInfeasible: the
// case has no touchdown (TouchdownInfeasibility), so nothing was solved.
enum class StudyOutcome {
  kSuccess,
  kFailDivergence,
  kFailMaxIterations,
  kInfeasible
};
std::string_view ToString(StudyOutcome outcome);

struct StudyCase {
  int index = 0;
  char origin = 'A';  // nominal initial condition perturbed
  RunwayLandingSpec spec;
};

struct StudyRun {
  StudyOutcome outcome = StudyOutcome::kFailDivergence;
  int attempts = 0;
  double cost = 0.0;       // J^d of the successful attempt
  int iterations = 0;      // of the successful attempt
  double time_s = 0.0;     // all attempts, wall
  double cpu_s = 0.0;      // all attempts, this thread's CPU time
  bool certified = false;  // certificate of the successful attempt
};

// The Monte Carlo of Section IV.D: per_origin samples around each of A, B, C
// (53): position +-(5, 5, 0.5) km, u +-10 m/s, attitude +-(15, 15, 90) deg,
// wind uniform in the ball of radius 5 m/s; seeded, reproducible.
std::vector<StudyCase> MonteCarloCases(int per_origin, std::uint64_t seed);

// Algorithm 2: up to two attempts from w_vc, w_tr; after a max-iteration
// attempt double w_vc if J_vc >= eps_vc and w_tr if J_tr >= eps_tr; after a
// failed subproblem double w_tr.
StudyRun RunAlgorithm2(const RunwayLandingSpec& spec, double w_vc, double w_tr);

struct StudyRow {
  double gamma = 1.0;
  int cases = 0, success = 0, fail_divergence = 0, fail_max_iterations = 0;
  // Cases without a touchdown (TouchdownInfeasibility): counted in `cases`,
  // neither successes nor failures of the solver.
  int infeasible = 0;
  int first_attempt = 0;      // successes on Algorithm 2's first attempt
  int resolved_on_retry = 0;  // failures solved again from (10 w_vc, 10 w_tr)
  int certified = 0;
  double mean_cost = 0.0, mean_iterations = 0.0, mean_time_s = 0.0;
  // Over the successes too: thread CPU time, the figure for one dedicated
  // core when the machine is shared.
  double mean_cpu_s = 0.0;
  // Case indices (StudyCase::index) Algorithm 2 failed on, and the subset
  // the (10 w_vc, 10 w_tr) re-run did not solve either.
  std::vector<int> failed, unresolved;
  std::vector<int> uncertified;  // successes whose certificate failed
};

// Table 4 for each gamma over the cases, on `threads` worker threads (each
// solve runs on one thread).
std::vector<StudyRow> RunMonteCarlo(const std::vector<StudyCase>& cases,
                                    const std::vector<double>& gammas,
                                    int threads);

}  // namespace vertiplan::missions
