#pragma once

#include <cstdint>

#include "solver/conic/problem.h"
#include "solver/conic/solution.h"

namespace vertiplan::conic::testing {

struct RandomSpec {
  int n = 20;
  int p = 5;
  int nonnegative = 15;
  std::vector<int> soc = {3, 4, 3};
  double p_density = 0.3;  // of the factor B in P = B'B (0: an LP/SOCP)
  double density = 0.4;    // of A and G
  uint32_t seed = 1;
  // No SOC slack at the cone apex in the constructed optimum (keeps the
  // smooth NLP form s0^2 >= ||s1||^2 regular for the Ipopt comparison).
  bool avoid_apex = false;
};

// Feasible problem with a known primal-dual optimum built from complementary
// (s*, z*): q = -(P x* + A'y* + G'z*), b = A x*, h = G x* + s*.
// `degenerate`: some pairs have s_i = z_i = 0 (no strict complementarity),
// and one equality row is duplicated (scaled).
struct Constructed {
  Problem problem;
  Solution optimum;
  double objective = 0.0;
};
Constructed RandomFeasible(const RandomSpec& spec, bool degenerate = false);

// Primal infeasible by construction (Farkas certificate built in).
Problem RandomPrimalInfeasible(const RandomSpec& spec);
// Primal feasible with a recession direction d: P d = 0, A d = 0, G d in -K,
// q'd < 0 (so dual infeasible).
Problem RandomDualInfeasible(const RandomSpec& spec);
// The constructed problem rescaled: x = D x', rows of A and G (one factor per
// SOC) and the columns by factors 10^U(-decades, decades). Same optimum value.
Constructed BadlyScaled(const Constructed& c, double decades, uint32_t seed);

}  // namespace vertiplan::conic::testing
