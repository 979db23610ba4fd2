#pragma once

#include "solver/conic/problem.h"

namespace vertiplan::conic::bench {

// Median per-call CPU times [us] of the KKT kernels of one problem at the
// identity cone scaling (the matrix of the initial point; same pattern and
// ordering as in the iterations): numeric factorisation, one solve with the
// default refinement, two fused solves, and one solve without refinement
// (LDL' solve, one residual mat-vec, permutations).
struct KernelTimes {
  int dim = 0;
  long factor_nnz = 0;
  int supernodes = 0;  // supernodes of L
  double factor_us = 0, solve_us = 0, solve2_us = 0, solve_norefine_us = 0;
  double refinements = 0;  // steps taken by the refined single solve
};
// eliminate_bounds, expansion_min_dim, condense_socs: the KktSystem::Options
// of that name.
KernelTimes TimeKernels(const Problem& problem, int reps,
                        bool eliminate_bounds = false,
                        int expansion_min_dim = 3, bool condense_socs = false);

}  // namespace vertiplan::conic::bench
