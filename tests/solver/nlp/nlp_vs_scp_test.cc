// Seed 000, Table 9's comparison done here: the NLP solution of Problem 1 in
// (T, theta) against the SCP solution of Problem 5 in (u1, u2), both measured
// as int T^2 dt on the returned trajectory.

#include <gtest/gtest.h>

#include "solver/missions/cruise_descent_nlp.h"
#include "solver/scp/engine.h"
#include "solver/transcription/trapezoidal.h"

namespace vertiplan::missions {
namespace {

scp::Result RunScp(const CruiseDescentSpec& spec) {
  const auto setup = BuildCruiseDescent(spec);
  transcription::Trapezoidal tr(setup.problem, setup.mesh);
  scp::Options o;
  o.trust_region_state = setup.trust_region_state;
  o.trust_region_duration = setup.trust_region_duration;
  o.tolerance_state = setup.tolerance_state;
  o.tolerance_duration = setup.tolerance_duration;
  return scp::Solve(tr, tr.FromTrajectory(setup.guess), o);
}

class NlpVsScp : public ::testing::TestWithParam<int> {};

TEST_P(NlpVsScp, ObjectivesAgree) {
  const CruiseDescentSpec spec = GetParam() == 1
                                     ? CruiseDescentSpec::Scenario1()
                                     : CruiseDescentSpec::Scenario2();
  const scp::Result s = RunScp(spec);
  ASSERT_TRUE(scp::IsConverged(s.status)) << s.message;
  const double j_scp =
      ThrustSquaredIntegral(s.trajectory, /*thrust_pitch=*/false);

  // Refined Hermite-Simpson: a different discretisation of the same problem.
  CruiseDescentNlpOptions hs;
  hs.mesh.tolerance = 1e-4;
  const auto a = SolveCruiseDescentNlp(spec, hs);
  ASSERT_TRUE(a.is_solved()) << a.refinement.message;
  EXPECT_NEAR(a.thrust_squared_integral, j_scp, 0.01 * j_scp);
  EXPECT_NEAR(a.transition_time, s.trajectory.phases[0].duration(),
              0.01 * spec.rta_s);

  // The same discretisation as SCP (trapezoidal, the paper's mesh): the two
  // methods must land on the same optimum, to far better than 1 %.
  CruiseDescentNlpOptions same;
  same.settings.scheme = transcription::CollocationScheme::kTrapezoidal;
  same.refine = false;
  same.cruise_intervals = spec.cruise_segments;
  same.descent_intervals = spec.descent_segments;
  const auto b = SolveCruiseDescentNlp(spec, same);
  ASSERT_TRUE(b.is_solved()) << b.refinement.message;
  EXPECT_NEAR(b.thrust_squared_integral, j_scp, 5e-4 * j_scp);

  // Warm start from the SCP trajectory (re-meshed onto the NLP mesh).
  CruiseDescentNlpOptions warm = hs;
  warm.warm_start = &s.trajectory;
  const auto c = SolveCruiseDescentNlp(spec, warm);
  ASSERT_TRUE(c.is_solved()) << c.refinement.message;
  EXPECT_NEAR(c.thrust_squared_integral, a.thrust_squared_integral,
              1e-5 * a.thrust_squared_integral);
}

INSTANTIATE_TEST_SUITE_P(Scenarios, NlpVsScp, ::testing::Values(1, 2),
                         [](const auto& info) {
                           return "scenario" + std::to_string(info.param);
                         });

}  // namespace
}  // namespace vertiplan::missions
