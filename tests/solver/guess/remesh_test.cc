#include "solver/guess/remesh.h"

#include <gtest/gtest.h>

namespace vertiplan::guess {
namespace {

// Two phases on [0, 4] and [4, 10]; x = (t, 2t), u = (t, 1).
ocp::Trajectory Linear(int n0, int n1, double scale = 1.0) {
  ocp::Trajectory tr;
  const double spans[2][2] = {{0.0, 4.0}, {4.0, 10.0}};
  const int ns[2] = {n0, n1};
  for (int p = 0; p < 2; ++p) {
    ocp::PhaseTrajectory ph;
    ph.t = Eigen::VectorXd::LinSpaced(ns[p], spans[p][0] * scale,
                                      spans[p][1] * scale);
    ph.x.resize(2, ns[p]);
    ph.u.resize(2, ns[p]);
    for (int k = 0; k < ns[p]; ++k) {
      ph.x.col(k) << ph.t[k], 2.0 * ph.t[k];
      ph.u.col(k) << ph.t[k], 1.0;
    }
    tr.phases.push_back(ph);
  }
  return tr;
}

TEST(Remesh, OntoTheSameGridIsTheIdentity) {
  ocp::Trajectory src = Linear(5, 7), dst = Linear(5, 7);
  dst.phases[0].x.setZero();
  dst.phases[0].x.col(0) = src.phases[0].x.col(0);
  dst.phases[1].x.setZero();
  dst.phases[1].x.col(6) = src.phases[1].x.col(6);
  ASSERT_EQ(RemeshOnto(src, &dst), "");
  for (int p = 0; p < 2; ++p) {
    EXPECT_LT((dst.phases[p].x - src.phases[p].x).norm(), 1e-12);
    EXPECT_LT((dst.phases[p].u - src.phases[p].u).norm(), 1e-12);
  }
}

TEST(Remesh, RescalesDurationsAndHoldsTheNewBoundaryStates) {
  ocp::Trajectory src = Linear(5, 7);
  ocp::Trajectory dst = Linear(9, 4, 2.0);  // 20 s in all, other nodes
  dst.phases[0].x.col(0) << 1.0, -1.0;      // new initial state
  dst.phases[1].x.col(3) << 30.0, 40.0;     // new final state
  ASSERT_EQ(RemeshOnto(src, &dst), "");
  // Phase durations keep the source's split (4 : 6), scaled to 20 s.
  EXPECT_NEAR(dst.phases[0].duration(), 8.0, 1e-12);
  EXPECT_NEAR(dst.phases[1].duration(), 12.0, 1e-12);
  EXPECT_NEAR(dst.phases[1].end_time(), 20.0, 1e-12);
  EXPECT_LT((dst.phases[0].x.col(0) - Eigen::Vector2d(1.0, -1.0)).norm(),
            1e-12);
  EXPECT_LT((dst.phases[1].x.col(3) - Eigen::Vector2d(30.0, 40.0)).norm(),
            1e-12);
  // Continuity across the phase boundary.
  EXPECT_LT((dst.phases[0].x.col(8) - dst.phases[1].x.col(0)).norm(), 1e-12);
  // Controls are sampled at the source's normalised time: u1 = t_source.
  EXPECT_NEAR(dst.phases[0].u(0, 4), 2.0, 1e-12);
}

TEST(Remesh, AddsOrDropsTheRelaxationControl) {
  ocp::Trajectory src = Linear(3, 3), dst = Linear(3, 3);
  for (auto& ph : dst.phases) ph.u.conservativeResize(3, ph.u.cols());
  ASSERT_EQ(RemeshOnto(src, &dst), "");
  EXPECT_NEAR(dst.phases[1].u(2, 2), 10.0 * 10.0 + 1.0, 1e-9);
}

TEST(Remesh, RefusesWhatDoesNotFit) {
  ocp::Trajectory src = Linear(3, 3), dst = Linear(3, 3);
  src.phases.pop_back();
  EXPECT_NE(RemeshOnto(src, &dst), "");
  ocp::Trajectory src2 = Linear(3, 3);
  src2.phases[0].x.conservativeResize(3, 3);
  EXPECT_NE(RemeshOnto(src2, &dst), "");
  EXPECT_LT((dst.phases[0].x - Linear(3, 3).phases[0].x).norm(), 1e-12)
      << "target untouched on refusal";
}

}  // namespace
}  // namespace vertiplan::guess
