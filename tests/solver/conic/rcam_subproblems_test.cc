// Conic subproblems of the RCAM xPTR Monte Carlo on which the solver used to
// stop with a numerical error (tests/data/conic/rcam/README.md): they must
// now return a solution, checked independently on the data.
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
};

class RcamSubproblem : public ::testing::TestWithParam<Case> {};

TEST_P(RcamSubproblem, SolvesAndTheOptimumChecksOut) {
  const Case c = GetParam();
  CbfFile f;
  ASSERT_EQ(
      ReadCbfFile(
          std::string(VERTIPLAN_TEST_DATA_DIR) + "/conic/rcam/" + c.file, &f),
      "");
  Solver solver;
  ASSERT_EQ(solver.Setup(f.problem, Settings()), Status::kUnsolved);
  const Status st = solver.Solve();
  if (c.full_accuracy) {
    ASSERT_EQ(st, Status::kSolved) << solver.info().message;
  } else {
    ASSERT_TRUE(IsSolved(st)) << solver.info().message;
  }
  // Checked on the data. The bounds are what holds today, far from the
  // 1e-8 of the test sets: these linearisations of a diverging SCP iterate
  // have entries up to 1e14, and a tighter re-solve or Ipopt (minutes on
  // 4108 rows) does not give a better reference yet. What they guard: the
  // factorisation no longer breaks down, and the point returned is a
  // usable, nearly feasible and nearly optimal one.
  const testing::OptimalityReport rep =
      testing::CheckOptimality(f.problem, solver.solution());
  EXPECT_LT(rep.primal_eq, 1e-9);
  EXPECT_LT(rep.primal_cone, 1e-2);
  EXPECT_LT(rep.dual, 1e-4);
  EXPECT_LT(rep.s_violation, 1e-9);
  EXPECT_LT(rep.z_violation, 1e-9);
  EXPECT_LT(rep.complementarity, 1e-5);
  EXPECT_NEAR(rep.objective, solver.info().objective,
              1e-8 * std::max(1.0, std::abs(rep.objective)));
  EXPECT_GT(solver.info().iterations, 0);
}

INSTANTIATE_TEST_SUITE_P(Dumps, RcamSubproblem,
                         ::testing::Values(Case{"sub_237_it6.cbf.gz", true},
                                           Case{"sub_10_it19.cbf.gz", false},
                                           Case{"sub_19_it42.cbf.gz", false}),
                         [](const ::testing::TestParamInfo<Case>& info) {
                           std::string n = info.param.file;
                           return n.substr(0, n.find('.'));
                         });

}  // namespace
}  // namespace vertiplan::conic
