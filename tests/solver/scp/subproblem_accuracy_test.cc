#include "solver/scp/subproblem_accuracy.h"

#include <gtest/gtest.h>

#include <vector>

namespace vertiplan::scp {
namespace {

// Interior-point records (primal residual, dual residual, gap, mu, objective)
// copied from the conic solver's per-iteration trace (verbosity 2) of
// cruise/descent subproblems.
struct Row {
  double pres, dres, gap, mu;
};
std::vector<conic::IterationRecord> History(const std::vector<Row>& rows,
                                            double objective) {
  std::vector<conic::IterationRecord> h;
  for (size_t i = 0; i < rows.size(); ++i) {
    conic::IterationRecord r;
    r.iteration = static_cast<int>(i);
    r.primal_residual = rows[i].pres;
    r.dual_residual = rows[i].dres;
    r.gap = rows[i].gap;
    r.mu = rows[i].mu;
    r.primal_objective = objective;
    h.push_back(r);
  }
  return h;
}

// The first iteration at which NearlyInfeasible() fires on the growing
// prefixes of h, or -1.
int FirstFiring(const std::vector<conic::IterationRecord>& h) {
  for (size_t n = 1; n <= h.size(); ++n) {
    const std::vector<conic::IterationRecord> prefix(h.begin(), h.begin() + n);
    if (NearlyInfeasible(prefix, 1e-8, 8)) return prefix.back().iteration;
  }
  return -1;
}

TEST(SubproblemAccuracy, InexactToleranceFollowsTheReferenceDefect) {
  Options o;  // conic tolerances 1e-8
  o.inexact_defect_fraction = 1e-3;
  o.inexact_max_tolerance = 1e-5;
  EXPECT_DOUBLE_EQ(InexactTolerance(o, 0.33), 1e-5);  // capped
  EXPECT_DOUBLE_EQ(InexactTolerance(o, 4e-3), 4e-6);  // fraction * defect
  EXPECT_DOUBLE_EQ(InexactTolerance(o, 2e-5), 2e-8);  // still looser
  EXPECT_EQ(InexactTolerance(o, 1e-5), 0.0);          // 1e-8: the conic's own
  EXPECT_EQ(InexactTolerance(o, 1e-9), 0.0);  // near convergence: in full
  o.conic.tol_feas = 1e-6;                    // looser conic settings win
  EXPECT_EQ(InexactTolerance(o, 4e-4), 0.0);
  o.conic = conic::Settings{};
  o.inexact_defect_fraction = 0.0;  // disabled
  EXPECT_EQ(InexactTolerance(o, 0.33), 0.0);
}

TEST(SubproblemAccuracy, MeetsToleranceOnResidualsAndRelativeGap) {
  conic::IterationRecord r;
  r.primal_residual = 8e-9;
  r.dual_residual = 5e-8;
  r.gap = 3.5e-4;
  r.primal_objective = 1.01;
  EXPECT_FALSE(MeetsTolerance(r, 1e-4));  // the gap is not there yet
  r.gap = 4.8e-5;
  EXPECT_TRUE(MeetsTolerance(r, 1e-4));
  EXPECT_FALSE(MeetsTolerance(r, 1e-5));
  r.primal_objective = 100.0;  // the gap is relative to the objective
  EXPECT_TRUE(MeetsTolerance(r, 1e-5));
  r.dual_residual = 2e-5;
  EXPECT_FALSE(MeetsTolerance(r, 1e-5));
}

// Scenario 2, iteration 13, hard form: the primal residual stalls at 3.7e-8
// while mu falls (the run went on to 40 iterations and a primal
// infeasibility certificate at reduced accuracy).
TEST(SubproblemAccuracy, NearlyInfeasibleFiresOnAStalledPrimalResidual) {
  const auto h = History({{8.96e-2, 3.19e-2, 1.40e3, 1.32e1},
                          {7.07e-3, 2.40e-3, 6.87e1, 1.46e0},
                          {4.73e-4, 1.62e-4, 3.90e0, 1.15e-1},
                          {4.22e-5, 1.45e-5, 3.01e-1, 1.18e-2},
                          {5.07e-6, 1.77e-6, 2.78e-2, 1.85e-3},
                          {4.11e-7, 1.44e-7, 1.38e-3, 2.44e-4},
                          {9.30e-8, 3.24e-8, 2.91e-4, 5.94e-5},
                          {5.50e-8, 1.91e-8, 1.69e-4, 3.59e-5},
                          {1.05e-7, 9.92e-9, 1.33e-4, 2.49e-5},
                          {3.81e-8, 5.86e-10, 2.43e-5, 2.96e-6},
                          {3.76e-8, 1.93e-11, 1.13e-4, 2.76e-7},
                          {3.80e-8, 1.98e-12, 1.42e-3, 2.09e-8},
                          {3.73e-8, 2.40e-13, 1.08e-2, 2.49e-9}},
                         1.0386);
  EXPECT_EQ(FirstFiring(h), 12);
  // Not before min_iterations.
  EXPECT_FALSE(NearlyInfeasible(h, 1e-8, 13));
  // Not once the residual is within tol_feas.
  EXPECT_FALSE(NearlyInfeasible(h, 1e-7, 8));
}

// Scenario 1, Problem 4, iteration 10, hard form: the primal residual falls
// to 1.6e-9 and then grows while mu keeps falling (the run went on to 34
// iterations and stopped "solved to reduced accuracy").
TEST(SubproblemAccuracy, NearlyInfeasibleFiresOnAGrowingPrimalResidual) {
  const auto h = History({{1.61e-1, 8.49e-1, 1.66e3, 1.74e1},
                          {2.54e-2, 1.29e-1, 1.52e2, 3.64e0},
                          {2.02e-3, 1.06e-2, 9.74e0, 3.59e-1},
                          {2.46e-4, 1.32e-3, 1.06e0, 4.93e-2},
                          {5.88e-5, 3.30e-4, 1.86e-1, 1.62e-2},
                          {8.63e-6, 4.99e-5, 2.07e-2, 3.13e-3},
                          {1.45e-6, 8.60e-6, 3.17e-3, 5.79e-4},
                          {8.84e-8, 5.37e-7, 1.84e-4, 3.70e-5},
                          {7.35e-8, 3.91e-7, 1.53e-4, 3.09e-5},
                          {2.82e-8, 1.47e-7, 5.74e-5, 1.21e-5},
                          {2.03e-8, 1.10e-7, 4.09e-5, 8.82e-6},
                          {1.19e-8, 6.65e-8, 2.39e-5, 5.25e-6},
                          {1.59e-9, 8.93e-9, 3.20e-6, 7.07e-7},
                          {2.10e-9, 2.17e-9, 7.86e-7, 1.74e-7},
                          {2.71e-8, 4.04e-10, 1.48e-7, 3.20e-8},
                          {7.24e-7, 1.03e-10, 3.83e-8, 8.82e-9}},
                         1.0856);
  EXPECT_EQ(FirstFiring(h), 15);
}

// Scenario 1, Problem 5, iteration 6: a healthy solve with a stretch of
// short steps (0.037 at iteration 7) and a slowly falling residual; solved
// after 15 iterations. Never fires.
TEST(SubproblemAccuracy, NearlyInfeasibleLeavesAHealthySolveAlone) {
  const auto h = History({{1.49e-1, 1.31e0, 2.67e3, 3.01e1},
                          {1.70e-2, 1.49e-1, 1.71e2, 4.58e0},
                          {2.40e-3, 2.28e-2, 1.46e1, 1.06e0},
                          {3.11e-4, 2.76e-3, 1.38e0, 1.89e-1},
                          {6.74e-5, 6.95e-4, 2.69e-1, 4.54e-2},
                          {5.23e-6, 5.58e-5, 1.98e-2, 3.73e-3},
                          {1.99e-6, 2.19e-5, 7.47e-3, 1.43e-3},
                          {2.00e-6, 1.93e-5, 7.53e-3, 1.42e-3},
                          {1.55e-6, 1.75e-5, 5.83e-3, 1.12e-3},
                          {9.77e-7, 1.13e-5, 3.66e-3, 7.04e-4},
                          {9.15e-7, 9.43e-6, 3.45e-3, 6.56e-4},
                          {3.40e-7, 3.75e-6, 1.27e-3, 2.46e-4},
                          {6.57e-8, 7.36e-7, 2.53e-4, 4.98e-5},
                          {4.98e-9, 5.69e-8, 2.43e-5, 4.77e-6},
                          {5.94e-10, 6.85e-9, 3.72e-6, 7.14e-7},
                          {1.93e-11, 2.24e-10, 2.16e-7, 4.04e-8}},
                         1.0824);
  EXPECT_EQ(FirstFiring(h), -1);
}

TEST(SubproblemAccuracy, OptionsAreValidated) {
  Options o;
  o.trust_region_state = {Eigen::VectorXd::Ones(1)};
  o.trust_region_duration = {1.0};
  o.tolerance_state = {Eigen::VectorXd::Ones(1)};
  o.tolerance_duration = {1.0};
  EXPECT_EQ(o.Validate(1), "");
  o.inexact_max_tolerance = 0.1;
  EXPECT_NE(o.Validate(1).find("inexact_max_tolerance"), std::string::npos);
  o.inexact_max_tolerance = 1e-5;
  o.inexact_defect_fraction = -1.0;
  EXPECT_NE(o.Validate(1).find("inexact_defect_fraction"), std::string::npos);
  o.inexact_defect_fraction = 1e-3;
  o.nearly_infeasible_min_iterations = -1;
  EXPECT_NE(o.Validate(1).find("nearly_infeasible_min_iterations"),
            std::string::npos);
}

}  // namespace
}  // namespace vertiplan::scp
