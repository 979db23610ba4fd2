// Seeded random problems with known answers: feasible (optimum built in),
// degenerate, badly scaled, primal and dual infeasible (certificates checked
// independently on the original data).
#include <gtest/gtest.h>

#include <cmath>

#include "solver/conic/solver.h"
#include "tests/solver/conic/random_problems.h"
#include "tests/solver/conic/test_support.h"

namespace vertiplan::conic {
namespace {

testing::RandomSpec Spec(uint32_t seed, bool quadratic) {
  testing::RandomSpec s;
  s.seed = seed;
  s.n = 12 + static_cast<int>(seed % 7) * 3;
  s.p = 2 + static_cast<int>(seed % 3);
  s.nonnegative = 6 + static_cast<int>(seed % 5) * 2;
  s.soc = {3, 4, 5 + static_cast<int>(seed % 3), 3};
  s.p_density = quadratic ? 0.3 : 0.0;
  return s;
}

void ExpectOptimal(const testing::Constructed& c, const Settings& settings,
                   double obj_tol) {
  Solver solver;
  ASSERT_EQ(solver.Setup(c.problem, settings), Status::kUnsolved)
      << solver.info().message;
  const Status st = solver.Solve();
  ASSERT_EQ(st, Status::kSolved) << solver.info().message;
  EXPECT_NEAR(solver.info().objective, c.objective,
              obj_tol * std::max(1.0, std::abs(c.objective)));
  const auto rep = testing::CheckOptimality(c.problem, solver.solution());
  EXPECT_NEAR(rep.objective, c.objective,
              obj_tol * std::max(1.0, std::abs(c.objective)));
  EXPECT_LT(rep.primal_eq, 1e-7);
  EXPECT_LT(rep.primal_cone, 1e-7);
  EXPECT_LT(rep.dual, 1e-7);
  EXPECT_LT(rep.s_violation, 1e-9);
  EXPECT_LT(rep.z_violation, 1e-9);
}

class Seeds : public ::testing::TestWithParam<uint32_t> {};

TEST_P(Seeds, FeasibleQpSocp) {
  ExpectOptimal(testing::RandomFeasible(Spec(GetParam(), true)), Settings(),
                1e-7);
}

TEST_P(Seeds, FeasibleLinearSocp) {
  ExpectOptimal(testing::RandomFeasible(Spec(GetParam(), false)), Settings(),
                1e-7);
}

TEST_P(Seeds, DegenerateNoStrictComplementarityAndDuplicatedRows) {
  // Zero s and z in the same pair and a duplicated equality row: IPMs
  // converge more slowly here but must still get the optimum.
  ExpectOptimal(testing::RandomFeasible(Spec(GetParam(), true), true),
                Settings(), 1e-6);
}

TEST_P(Seeds, BadlyScaledSixDecades) {
  const auto base = testing::RandomFeasible(Spec(GetParam(), true));
  const auto scaled = testing::BadlyScaled(base, 3.0, GetParam() + 77);
  ExpectOptimal(scaled, Settings(), 1e-6);
}

TEST_P(Seeds, PrimalInfeasibleWithCertificate) {
  const Problem pr = testing::RandomPrimalInfeasible(Spec(GetParam(), true));
  Solver solver;
  ASSERT_EQ(solver.Setup(pr, Settings()), Status::kUnsolved);
  ASSERT_EQ(solver.Solve(), Status::kPrimalInfeasible)
      << solver.info().message;
  EXPECT_EQ(testing::CheckPrimalCertificate(pr, solver.solution(), 1e-6), "");
}

TEST_P(Seeds, DualInfeasibleWithRay) {
  const Problem pr = testing::RandomDualInfeasible(Spec(GetParam(), true));
  Solver solver;
  ASSERT_EQ(solver.Setup(pr, Settings()), Status::kUnsolved);
  ASSERT_EQ(solver.Solve(), Status::kDualInfeasible) << solver.info().message;
  EXPECT_EQ(testing::CheckDualCertificate(pr, solver.solution(), 1e-6), "");
}

INSTANTIATE_TEST_SUITE_P(Random, Seeds, ::testing::Range(1u, 11u));

TEST(RandomProblems, EqualBackendsGiveEqualAnswers) {
  const auto c = testing::RandomFeasible(Spec(3, true));
  Settings a, b;
  a.kkt_backend = "ldl";
  b.kkt_backend = "eigen";
  Solver sa, sb;
  ASSERT_EQ(sa.Setup(c.problem, a), Status::kUnsolved);
  ASSERT_EQ(sb.Setup(c.problem, b), Status::kUnsolved);
  ASSERT_EQ(sa.Solve(), Status::kSolved);
  ASSERT_EQ(sb.Solve(), Status::kSolved);
  EXPECT_EQ(sa.info().kkt_backend, "ldl");
  EXPECT_EQ(sb.info().kkt_backend, "eigen");
  EXPECT_NEAR(sa.info().objective, sb.info().objective,
              1e-7 * std::max(1.0, std::abs(c.objective)));
  EXPECT_LT((sa.solution().x - sb.solution().x).lpNorm<Eigen::Infinity>(),
            1e-5);
}

TEST(RandomProblems, WithoutEquilibrationAlsoSolves) {
  Settings s;
  s.equilibrate = false;
  ExpectOptimal(testing::RandomFeasible(Spec(5, true)), s, 1e-7);
}

}  // namespace
}  // namespace vertiplan::conic
