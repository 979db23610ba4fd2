// Small SOCPs solved by our solver and by Ipopt (as a smooth NLP): the
// objectives must agree.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>

#include "bench/conic/ipopt_socp.h"
#include "bench/conic/ocp_problems.h"
#include "solver/conic/qpsoc_reader.h"
#include "solver/conic/solver.h"
#include "tests/solver/conic/random_problems.h"

namespace vertiplan::conic {
namespace {

void Agree(const Problem& pr, double rel_tol) {
  Solver solver;
  ASSERT_EQ(solver.Setup(pr, Settings()), Status::kUnsolved);
  ASSERT_EQ(solver.Solve(), Status::kSolved) << solver.info().message;
  bench::IpoptOptions opt;
  opt.tol = 1e-10;
  const auto ip = bench::SolveWithIpopt(pr, opt);
  ASSERT_TRUE(ip.ok) << ip.status;
  EXPECT_NEAR(solver.info().objective, ip.objective,
              rel_tol * std::max(1.0, std::abs(ip.objective)));
}

// (Seed 20 is left out: Ipopt, started at x = 0, declares that instance
// locally infeasible -- a limitation of the NLP baseline, not of the problem.)
class RandomSocp : public ::testing::TestWithParam<uint32_t> {};

TEST_P(RandomSocp, ObjectiveAgreesWithIpopt) {
  testing::RandomSpec s;
  s.seed = GetParam();
  s.n = 10;
  s.p = 2;
  s.nonnegative = 4;
  s.soc = {3, 4, 3};
  s.p_density = GetParam() % 2 ? 0.3 : 0.0;
  s.avoid_apex = true;
  const auto c = testing::RandomFeasible(s);
  Agree(c.problem, 1e-6);
  // Both also match the optimum built into the problem.
  Solver solver;
  ASSERT_EQ(solver.Setup(c.problem, Settings()), Status::kUnsolved);
  ASSERT_EQ(solver.Solve(), Status::kSolved);
  EXPECT_NEAR(solver.info().objective, c.objective,
              1e-7 * std::max(1.0, std::abs(c.objective)));
}

INSTANTIATE_TEST_SUITE_P(Seeds, RandomSocp, ::testing::Range(21u, 29u));

TEST(IpoptAgreement, OcpShapedSocp) {
  Agree(bench::MakeOcpSocp({30, 4, 3, 9}), 1e-7);
}

class FileSocp : public ::testing::TestWithParam<std::string> {};

TEST_P(FileSocp, ObjectiveAgreesWithIpopt) {
  ProblemFile f;
  ASSERT_EQ(ReadQpsocFile(std::string(VERTIPLAN_TEST_DATA_DIR) +
                              "/testsets/" + GetParam(),
                          &f),
            "");
  Agree(f.problem, 1e-6);
}

INSTANTIATE_TEST_SUITE_P(
    Files, FileSocp,
    ::testing::Values("socp_unit/qoco_cvxpy_socp_1.txt",
                      "socp_unit/qoco_cvxpy_socp_3ax0.txt",
                      "cblib/sambal.qpsoc.txt", "ocp_generated/pdg_N20.txt"),
    [](const ::testing::TestParamInfo<std::string>& i) {
      std::string s = std::filesystem::path(i.param).stem().string();
      for (char& c : s) {
        if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
      }
      return s;
    });

}  // namespace
}  // namespace vertiplan::conic
