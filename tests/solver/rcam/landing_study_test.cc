#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "solver/missions/runway_landing_study.h"

namespace vertiplan::missions {
namespace {

// The seeded cases lie in the paper's ranges around A, B and C, and repeat
// for the same seed.
TEST(LandingStudy, CasesAreSeededAndInRange) {
  const std::vector<StudyCase> a = MonteCarloCases(4, 7),
                               b = MonteCarloCases(4, 7);
  ASSERT_EQ(a.size(), 12u);
  for (size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a[i].index, static_cast<int>(i));
    EXPECT_EQ(a[i].origin, "ABC"[i / 4]);
    EXPECT_EQ(a[i].spec.position_m, b[i].spec.position_m);
    EXPECT_EQ(a[i].spec.wind_ned_mps, b[i].spec.wind_ned_mps);
    RunwayLandingSpec nominal;
    ASSERT_TRUE(PaperScenario(std::string(1, a[i].origin), &nominal));
    const Eigen::Vector3d dp = a[i].spec.position_m - nominal.position_m;
    EXPECT_LE(std::abs(dp.x()), 5000.0);
    EXPECT_LE(std::abs(dp.y()), 5000.0);
    EXPECT_LE(std::abs(dp.z()), 500.0);
    EXPECT_LE(std::abs(a[i].spec.velocity_mps.x() - nominal.velocity_mps.x()),
              10.0);
    EXPECT_LE(a[i].spec.wind_ned_mps.norm(), 5.0);
    EXPECT_EQ(a[i].spec.Validate(), "") << i;
  }
  EXPECT_NE(MonteCarloCases(4, 8)[0].spec.position_m, a[0].spec.position_m);
}

// Algorithm 2 over three cases of the 300-case study: an updraft case is
// counted apart without a solve; the others succeed on the first attempt,
// certified, and the row's counts add up.
TEST(LandingStudy, TableCountsAddUpAndUpdraftCasesStandApart) {
  const std::vector<StudyCase> all = MonteCarloCases(100, 1);
  std::vector<StudyCase> picked = {all[1], all[36], all[101]};
  ASSERT_NE(TouchdownInfeasibility(all[36].spec), "");
  ASSERT_EQ(TouchdownInfeasibility(all[1].spec), "");
  ASSERT_EQ(TouchdownInfeasibility(all[101].spec), "");
  const StudyRun none = RunAlgorithm2(all[36].spec, 1e2, 1.0);
  EXPECT_EQ(none.outcome, StudyOutcome::kInfeasible);
  EXPECT_EQ(none.attempts, 1);

  const std::vector<StudyRow> rows = RunMonteCarlo(picked, {1.0}, 2);
  ASSERT_EQ(rows.size(), 1u);
  const StudyRow& r = rows[0];
  EXPECT_EQ(r.cases, 3);
  EXPECT_EQ(r.infeasible, 1);
  EXPECT_EQ(r.success, 2);
  EXPECT_EQ(r.first_attempt, 2);
  EXPECT_EQ(
      r.success + r.fail_divergence + r.fail_max_iterations + r.infeasible,
      r.cases);
  EXPECT_TRUE(r.failed.empty());
  EXPECT_TRUE(r.unresolved.empty());
  EXPECT_EQ(r.certified, 2);
  EXPECT_TRUE(r.uncertified.empty());
  EXPECT_GT(r.mean_iterations, 1.0);
  EXPECT_GT(r.mean_cost, 5.0);
  EXPECT_LT(r.mean_cost, 20.0);
  EXPECT_GT(r.mean_cpu_s, 0.0);
}

}  // namespace
}  // namespace vertiplan::missions
