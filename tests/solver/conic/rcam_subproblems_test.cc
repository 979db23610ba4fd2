// Conic subproblems of the RCAM xPTR Monte Carlo on which the solver used to
// stop with a numerical error (tests/data/conic/rcam/README.md): they must
// now return a solution, with and without the bound rows eliminated from the
// KKT matrix, checked independently on the data.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "solver/conic/cbf_reader.h"
#include "solver/conic/solver.h"
#include "tests/solver/conic/test_support.h"

namespace vertiplan::conic {
namespace {

struct Case {
  const char* file;
  // Full accuracy, or the reduced-accuracy status (tolerances x 1e4) that
  // SCP accepts as well.
  bool full_accuracy;
  bool eliminate_bounds;  // Settings::eliminate_bounds
};

class RcamSubproblem : public ::testing::TestWithParam<Case> {};

TEST_P(RcamSubproblem, SolvesAndTheReportedAccuracyChecksOut) {
  const Case c = GetParam();
  CbfFile f;
  ASSERT_EQ(
      ReadCbfFile(
          std::string(VERTIPLAN_TEST_DATA_DIR) + "/conic/rcam/" + c.file, &f),
      "");
  Settings settings;
  settings.eliminate_bounds = c.eliminate_bounds;
  Solver solver;
  ASSERT_EQ(solver.Setup(f.problem, settings), Status::kUnsolved);
  const Status st = solver.Solve();
  if (c.full_accuracy) {
    ASSERT_EQ(st, Status::kSolved) << solver.info().message;
  } else {
    ASSERT_TRUE(IsSolved(st)) << solver.info().message;
  }
  // These linearisations of a diverging SCP iterate have entries up to 1e14
  // and ||b|| ~ 1e14, so in double precision only normwise accuracy is
  // attainable: a row with small entries can keep an absolute residual of
  // 1e3. Which point the last iterations reach is decided by roundoff (a
  // 1e-7 relative change of the static regularisation moves the objective of
  // sub_19_it42 by 2 %), so the test asserts what the status promises,
  // recomputed on the data from the returned point, not the figures of one
  // run: the stopping measures within the (reduced) tolerances, with a
  // factor 2 for the recomputation in unscaled arithmetic, and the reported
  // residuals true.
  const double factor =
      2.0 * (st == Status::kSolved ? 1.0 : settings.reduced_tol_factor);
  const testing::StoppingMeasures m =
      testing::RecomputeStoppingMeasures(f.problem, solver.solution());
  EXPECT_LE(m.pres, factor * settings.tol_feas);
  EXPECT_LE(m.dres, factor * settings.tol_feas);
  EXPECT_LE(m.gap_rel, factor * settings.tol_gap_rel);
  EXPECT_LE(m.pres, 10.0 * solver.info().primal_residual + 1e-14);
  EXPECT_LE(m.dres, 10.0 * solver.info().dual_residual + 1e-14);
  const testing::OptimalityReport rep =
      testing::CheckOptimality(f.problem, solver.solution());
  EXPECT_LT(rep.s_violation, 1e-9);
  EXPECT_LT(rep.z_violation, 1e-9);
  EXPECT_NEAR(rep.objective, solver.info().objective,
              1e-8 * std::max(1.0, std::abs(rep.objective)));
  EXPECT_GT(solver.info().iterations, 0);
}

INSTANTIATE_TEST_SUITE_P(
    Dumps, RcamSubproblem,
    ::testing::Values(Case{"sub_237_it6.cbf.gz", true, false},
                      Case{"sub_10_it19.cbf.gz", false, false},
                      Case{"sub_19_it42.cbf.gz", false, false},
                      Case{"sub_237_it6.cbf.gz", true, true},
                      Case{"sub_10_it19.cbf.gz", false, true},
                      Case{"sub_19_it42.cbf.gz", false, true}),
    [](const ::testing::TestParamInfo<Case>& info) {
      std::string n = info.param.file;
      return n.substr(0, n.find('.')) +
             (info.param.eliminate_bounds ? "_elim" : "");
    });

}  // namespace
}  // namespace vertiplan::conic
