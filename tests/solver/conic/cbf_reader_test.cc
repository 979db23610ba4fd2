// CBF reader and gzip inflater, and the CBLIB instances through them.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <sstream>

#include "solver/conic/cbf_reader.h"
#include "solver/conic/gzip_reader.h"
#include "solver/conic/qpsoc_reader.h"
#include "solver/conic/solver.h"
#include "tests/solver/conic/test_support.h"

namespace vertiplan::conic {
namespace {

std::string Data(const std::string& rel) {
  return std::string(VERTIPLAN_TEST_DATA_DIR) + "/testsets/" + rel;
}

TEST(Gzip, StoredBlockWithKnownCrc) {
  // Hand-made member: header, one stored block "hello", CRC-32 0x3610a686.
  const unsigned char bytes[] = {0x1f, 0x8b, 8,    0,    0,    0,    0,
                                 0,    0,    0xff, 0x01, 0x05, 0x00, 0xfa,
                                 0xff, 'h',  'e',  'l',  'l',  'o',  0x86,
                                 0xa6, 0x10, 0x36, 5,    0,    0,    0};
  std::string out;
  EXPECT_EQ(Gunzip(std::string(reinterpret_cast<const char*>(bytes),
                               sizeof(bytes)),
                   &out),
            "");
  EXPECT_EQ(out, "hello");
  std::string corrupt(reinterpret_cast<const char*>(bytes), sizeof(bytes));
  corrupt[20] ^= 1;  // CRC byte
  EXPECT_NE(Gunzip(corrupt, &out).find("CRC"), std::string::npos);
}

TEST(Gzip, CompressedFileEqualsPlainFile) {
  std::string gz, plain;
  ASSERT_EQ(ReadMaybeGzippedFile(Data("cblib/sambal.cbf.gz"), &gz), "");
  ASSERT_EQ(ReadMaybeGzippedFile(Data("cblib/sambal.cbf"), &plain), "");
  EXPECT_EQ(gz, plain);
  // A large dynamic-Huffman file inflates to the expected CBF header.
  std::string big;
  ASSERT_EQ(ReadMaybeGzippedFile(Data("cblib/qssp30.cbf.gz"), &big), "");
  EXPECT_GT(big.size(), 500000u);
  EXPECT_NE(big.find("ACOORD"), std::string::npos);
}

TEST(Cbf, SambalMatchesItsQpsocConversion) {
  CbfFile cbf;
  ASSERT_EQ(ReadCbfFile(Data("cblib/sambal.cbf"), &cbf), "");
  ProblemFile txt;
  ASSERT_EQ(ReadQpsocFile(Data("cblib/sambal.qpsoc.txt"), &txt), "");
  const Problem& a = cbf.problem;
  const Problem& b = txt.problem;
  EXPECT_EQ(a.cones.nonnegative, b.cones.nonnegative);
  EXPECT_EQ(a.cones.soc, b.cones.soc);
  ASSERT_EQ(a.num_variables(), b.num_variables());
  EXPECT_LT((a.q - b.q).lpNorm<Eigen::Infinity>(), 1e-15);
  EXPECT_LT(Eigen::MatrixXd(a.A - b.A).lpNorm<Eigen::Infinity>(), 1e-15);
  EXPECT_LT(Eigen::MatrixXd(a.G - b.G).lpNorm<Eigen::Infinity>(), 1e-15);
  EXPECT_LT((a.b - b.b).lpNorm<Eigen::Infinity>(), 1e-15);
  EXPECT_LT((a.h - b.h).lpNorm<Eigen::Infinity>(), 1e-15);
}

TEST(Cbf, RotatedConesMaxSenseAndVariableCones) {
  // max x0 s.t. (x1, x2, x0) in QR (2 x1 x2 >= x0^2), x1 = 1, x2 = 2, and
  // x3 in L- with x3 >= -1: optimum x0 = 2, objective 2 + constant 0.5.
  const std::string text =
      "VER\n3\n\nOBJSENSE\nMAX\n\nVAR\n4 2\nF 3\nL- 1\n\nCON\n6 3\nQR 3\nL= 2\n"
      "L+ 1\n\nOBJACOORD\n1\n0 1.0\n\nOBJBCOORD\n0.5\n\nACOORD\n6\n0 1 1.0\n"
      "1 2 1.0\n2 0 1.0\n3 1 1.0\n4 2 1.0\n5 3 1.0\n\nBCOORD\n3\n3 -1.0\n"
      "4 -2.0\n5 1.0\n";
  CbfFile f;
  ASSERT_EQ(ReadCbf(text, &f), "");
  EXPECT_TRUE(f.maximize);
  Solver solver;
  ASSERT_EQ(solver.Setup(f.problem, Settings()), Status::kUnsolved)
      << solver.info().message;
  ASSERT_EQ(solver.Solve(), Status::kSolved);
  EXPECT_NEAR(-solver.info().objective, 2.5, 1e-7);
  EXPECT_NEAR(solver.solution().x[0], 2.0, 1e-6);
  EXPECT_NE(ReadCbf("VER\n3\nPSDVAR\n1\n2\n", &f), "");
  EXPECT_NE(ReadCbf("VER\n3\nVAR\n2 1\nF 2\nINT\n1\n0\n", &f), "");
}

struct CblibCase {
  const char* file;
  double reference;  // CBLIB 2014 table (MOSEK primal) / MINLPLib for sambal
  double rel_tol;
  // Known shortfall: the solve may stop early with a numerical-error status,
  // but must never claim a wrong optimum or infeasibility.
  bool may_fail = false;
};

class Cblib : public ::testing::TestWithParam<CblibCase> {};

TEST_P(Cblib, SolvesToTheReferenceObjective) {
  const CblibCase& c = GetParam();
  CbfFile f;
  ASSERT_EQ(ReadCbfFile(Data(std::string("cblib/") + c.file), &f), "");
  Settings s;
  s.max_iterations = 200;
  Solver solver;
  ASSERT_EQ(solver.Setup(f.problem, s), Status::kUnsolved)
      << solver.info().message;
  const Status st = solver.Solve();
  std::printf("%-28s %-14s it %3d obj %.12g ref %.12g kkt %d L %ld\n", c.file,
              std::string(ToString(st)).c_str(), solver.info().iterations,
              solver.info().objective, c.reference, solver.info().kkt_dim,
              solver.info().factor_nnz);
  if (c.may_fail && !IsSolved(st)) {
    EXPECT_EQ(st, Status::kNumericalError) << solver.info().message;
    return;
  }
  ASSERT_TRUE(IsSolved(st)) << solver.info().message;
  EXPECT_NEAR(solver.info().objective, c.reference,
              c.rel_tol * std::max(1.0, std::abs(c.reference)));
  const auto rep = testing::CheckOptimality(f.problem, solver.solution());
  EXPECT_LT(rep.primal_eq, 1e-6);
  EXPECT_LT(rep.primal_cone, 1e-6);
  EXPECT_LT(rep.dual, 1e-6);
  EXPECT_LT(rep.s_violation, 1e-8);
  EXPECT_LT(rep.z_violation, 1e-8);
}

// nql30 and qssp30: both we and Ipopt (tests' baseline, tol 1e-10) find
// objectives 3-5e-6 (relative) below the CBLIB 2014 MOSEK values at feasible
// points (Ipopt: -0.946027930, -6.496675750); the files evidently differ from
// the tabulated instances in the last digits, so they are checked at 1e-5.
INSTANTIATE_TEST_SUITE_P(
    Instances, Cblib,
    ::testing::Values(CblibCase{"sambal.cbf.gz", 3.968220361763031, 1e-6},
                      CblibCase{"nql30.cbf.gz", -0.9460240520770835, 1e-5},
                      CblibCase{"qssp30.cbf.gz", -6.496658826903118, 1e-5},
                      // Badly scaled, one 2474-dim cone: our KKT solves lose
                      // accuracy near the end (documented in docs/conic.md).
                      CblibCase{"sched_50_50_orig.cbf.gz", 26673.00176078967,
                                2e-6, true},
                      CblibCase{"sched_50_50_scaled.cbf.gz",
                                7.852038439653469, 1e-6},
                      CblibCase{"chainsing_1000_1.cbf.gz", 30.18015748754364,
                                1e-6},
                      CblibCase{"chainsing_1000_2.cbf.gz", 30.18015799426896,
                                1e-6},
                      CblibCase{"chainsing_1000_3.cbf.gz", 30.18015678280022,
                                1e-6}),
    [](const ::testing::TestParamInfo<CblibCase>& i) {
      std::string s = i.param.file;
      s = s.substr(0, s.find('.'));
      return s;
    });

}  // namespace
}  // namespace vertiplan::conic
