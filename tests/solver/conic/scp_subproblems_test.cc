// Conic subproblems of the eVTOL SCP loop (tests/data/conic/scp): solved to
// full accuracy, the optimality conditions checked on the data, and the
// objective against Ipopt on the same problem.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "bench/conic/ipopt_socp.h"
#include "solver/conic/qpsoc_reader.h"
#include "solver/conic/solver.h"
#include "tests/solver/conic/test_support.h"

namespace vertiplan::conic {
namespace {

class ScpSubproblem : public ::testing::TestWithParam<const char*> {};

TEST_P(ScpSubproblem, SolvedCheckedOnTheDataAndAgreesWithIpopt) {
  ProblemFile f;
  ASSERT_EQ(ReadQpsocFile(std::string(VERTIPLAN_TEST_DATA_DIR) + "/conic/scp/" +
                              GetParam(),
                          &f),
            "");
  ASSERT_GT(f.problem.P.nonZeros(), 0);
  Solver solver;
  ASSERT_EQ(solver.Setup(f.problem, Settings()), Status::kUnsolved)
      << solver.info().message;
  // The condensed SOCs and the bounds leave the factored matrix.
  EXPECT_EQ(solver.info().kkt_dim, 1333);
  ASSERT_EQ(solver.Solve(), Status::kSolved) << solver.info().message;
  // Measured 12-14; a regression of the interior-point path shows here.
  EXPECT_LE(solver.info().iterations, 18);
  const testing::OptimalityReport rep =
      testing::CheckOptimality(f.problem, solver.solution());
  EXPECT_LT(rep.primal_eq, 1e-8);
  EXPECT_LT(rep.primal_cone, 1e-8);
  EXPECT_LT(rep.dual, 1e-7);
  EXPECT_LT(rep.s_violation, 1e-9);
  EXPECT_LT(rep.z_violation, 1e-9);
  EXPECT_NEAR(rep.objective, solver.info().objective, 1e-9);
  // What kSolved promises, recomputed on the original data (a factor 2 for
  // the recomputation in unscaled arithmetic). The relative gap is taken,
  // like the solver's, without the objective constant (28.3 here: against
  // the full objective of 1.01 the gap is 1.7e-7).
  const Settings st;
  const testing::StoppingMeasures m =
      testing::RecomputeStoppingMeasures(f.problem, solver.solution());
  EXPECT_LE(m.pres, 2.0 * st.tol_feas);
  EXPECT_LE(m.dres, 2.0 * st.tol_feas);
  EXPECT_LE(m.gap_rel, 2.0 * st.tol_gap_rel);
  bench::IpoptOptions opt;
  opt.tol = 1e-10;
  const auto ip = bench::SolveWithIpopt(f.problem, opt);
  ASSERT_TRUE(ip.ok) << ip.status;
  EXPECT_NEAR(solver.info().objective, ip.objective,
              1e-6 * std::max(1.0, std::abs(ip.objective)));
}

INSTANTIATE_TEST_SUITE_P(CruiseDescentScenario1, ScpSubproblem,
                         ::testing::Values("s1_p5_it1.txt.gz",
                                           "s1_p5_it6.txt.gz",
                                           "s1_p5_it11.txt.gz"),
                         [](const ::testing::TestParamInfo<const char*>& i) {
                           std::string n = i.param;
                           return n.substr(0, n.find('.'));
                         });

}  // namespace
}  // namespace vertiplan::conic
