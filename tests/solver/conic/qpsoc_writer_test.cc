// QPSOC writer: write -> read is exact (the quadratic objective included),
// on seeded random problems and on every QPSOC file of the test sets.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "solver/conic/qpsoc_reader.h"
#include "solver/conic/qpsoc_writer.h"
#include "tests/solver/conic/random_problems.h"

namespace vertiplan::conic {
namespace {

Eigen::MatrixXd Dense(const SparseMatrix& m) { return Eigen::MatrixXd(m); }
Eigen::MatrixXd Upper(const SparseMatrix& m) {
  return Eigen::MatrixXd(m).triangularView<Eigen::Upper>();
}

ProblemFile RoundTrip(const ProblemFile& in) {
  std::string text;
  EXPECT_EQ(WriteQpsoc(in, &text), "");
  std::istringstream s(text);
  ProblemFile out;
  EXPECT_EQ(ReadQpsoc(s, &out), "");
  return out;
}

void ExpectSame(const Problem& a, const Problem& b) {
  ASSERT_EQ(a.num_variables(), b.num_variables());
  EXPECT_EQ(a.cones.nonnegative, b.cones.nonnegative);
  EXPECT_EQ(a.cones.soc, b.cones.soc);
  EXPECT_EQ(a.q, b.q);
  EXPECT_EQ(a.b, b.b);
  EXPECT_EQ(a.h, b.h);
  EXPECT_EQ(a.objective_constant, b.objective_constant);
  EXPECT_EQ(Dense(a.A), Dense(b.A));
  EXPECT_EQ(Dense(a.G), Dense(b.G));
  if (a.P.nonZeros() + b.P.nonZeros() > 0) {
    EXPECT_EQ(Upper(a.P), Upper(b.P));
  }
}

TEST(QpsocWriter, RandomProblemsRoundTripBitForBit) {
  for (uint32_t seed : {1u, 2u, 3u, 4u}) {
    testing::RandomSpec spec;
    spec.seed = seed;
    spec.p_density = seed % 2 ? 0.3 : 0.0;
    ProblemFile f;
    f.name = "random" + std::to_string(seed);
    f.problem = testing::RandomFeasible(spec).problem;
    f.problem.objective_constant = 0.1 / seed;
    f.expected_status = "optimal";
    f.reference_objective = 1.0 / 3.0;
    const ProblemFile r = RoundTrip(f);
    EXPECT_EQ(r.name, f.name);
    EXPECT_EQ(r.expected_status, "optimal");
    ASSERT_TRUE(r.reference_objective.has_value());
    EXPECT_EQ(*r.reference_objective, 1.0 / 3.0);
    ExpectSame(f.problem, r.problem);
  }
}

TEST(QpsocWriter, EveryTestSetFileRoundTrips) {
  const std::filesystem::path root =
      std::filesystem::path(VERTIPLAN_TEST_DATA_DIR) / "testsets";
  int files = 0;
  for (const auto& e : std::filesystem::recursive_directory_iterator(root)) {
    if (!e.is_regular_file() || e.path().extension() != ".txt") continue;
    std::ifstream probe(e.path());
    std::string magic;
    probe >> magic;
    if (magic != "QPSOC") continue;
    ProblemFile f;
    ASSERT_EQ(ReadQpsocFile(e.path().string(), &f), "") << e.path();
    SCOPED_TRACE(e.path().string());
    const ProblemFile r = RoundTrip(f);
    EXPECT_EQ(r.expected_status, f.expected_status);
    EXPECT_EQ(r.reference_objective, f.reference_objective);
    ExpectSame(f.problem, r.problem);
    ++files;
  }
  EXPECT_GE(files, 40);
}

TEST(QpsocWriter, InvalidProblemIsRefusedWithTheValidationMessage) {
  ProblemFile f;
  f.problem.q = Eigen::VectorXd::Zero(2);
  f.problem.G = SparseMatrix(1, 3);
  f.problem.h = Eigen::VectorXd::Zero(1);
  f.problem.cones.nonnegative = 1;
  std::string text;
  const std::string err = WriteQpsoc(f, &text);
  EXPECT_FALSE(err.empty());
  EXPECT_EQ(err, f.problem.Validate());
}

TEST(QpsocWriter, UnwritablePathIsAnError) {
  ProblemFile f;
  f.problem.q = Eigen::VectorXd::Ones(1);
  f.problem.G = SparseMatrix(1, 1);
  f.problem.G.insert(0, 0) = -1.0;
  f.problem.h = Eigen::VectorXd::Zero(1);
  f.problem.cones.nonnegative = 1;
  const std::string err = WriteQpsocFile(f, "/nonexistent-dir/x.txt");
  EXPECT_NE(err.find("cannot open"), std::string::npos) << err;
}

}  // namespace
}  // namespace vertiplan::conic
