// The differenced Hessian of the Lagrangian (forward differences of exact
// Ad1 gradients) and the reverse-mode one (forward-over-reverse, exact)
// against the nested-AD (Ad2) one on tilt-wing phases, and the shared loads
// against a fresh evaluation.
#include <gtest/gtest.h>

#include <random>

#include "solver/guess/pilot_schedule.h"
#include "solver/missions/vtol_landing.h"
#include "solver/missions/vtol_mission.h"
#include "solver/missions/vtol_takeoff.h"
#include "solver/nlp/ocp_adapter.h"
#include "solver/transcription/collocation.h"

namespace vertiplan::missions {
namespace {

namespace m = models;
using transcription::Collocation;

// A point of the phase near a transition state: every variable perturbed.
Eigen::VectorXd PerturbedPoint(const Collocation& nlp,
                               const Eigen::VectorXd& x0, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> d(-1.0, 1.0);
  Eigen::VectorXd scale = Eigen::VectorXd::Ones(26);
  scale.head(3).setConstant(4.0);          // m/s
  scale.segment(3, 3).setConstant(0.2);    // rad/s
  scale.segment(6, 3).setConstant(0.1);    // rad
  scale.segment(9, 3).setConstant(20.0);   // m
  scale.segment(12, 4).setConstant(30.0);  // rad/s
  scale.segment(16, 3).setConstant(0.3);   // rad
  scale.segment(19, 4).setConstant(40.0);  // rad/s^2
  scale.tail(3).setConstant(0.5);          // rad/s
  Eigen::VectorXd v(nlp.num_variables());
  v[nlp.duration_index(0)] = 8.0 + d(rng);
  for (int j = 0; j < nlp.num_points(0); ++j) {
    for (int a = 0; a < 26; ++a) {
      const double base = a < 19 ? x0[a] : 0.0;
      v[nlp.point_index(0, j) + a] = base + scale[a] * d(rng);
    }
  }
  return v;
}

std::vector<double> Hessian(Collocation& nlp, const Eigen::VectorXd& v,
                            const Eigen::VectorXd& lambda,
                            Collocation::HessianMode mode,
                            bool reverse = false) {
  nlp.set_hessian_mode(mode);
  nlp.set_reverse_hessian(reverse);
  std::vector<double> h(nlp.hessian_nnz());
  nlp.HessianValues(v.data(), 0.7, lambda.data(), h.data());
  return h;
}

void ExpectHessiansAgree(const ocp::MultiPhaseProblem& full, int phase,
                         const Eigen::VectorXd& x0) {
  ocp::MultiPhaseProblem one;
  one.name = "one";
  one.phases.push_back(full.phases[phase]);
  transcription::CollocationProblem cp;
  ASSERT_EQ(nlp::ToCollocationProblem(one, cp), "");
  Collocation nlp;
  ASSERT_EQ(nlp.Setup(cp, {transcription::PhaseMesh::Uniform(1)},
                      transcription::CollocationScheme::kHermiteSimpson),
            "");
  for (unsigned seed : {1u, 2u}) {
    const Eigen::VectorXd v = PerturbedPoint(nlp, x0, seed);
    std::mt19937 rng(100 + seed);
    std::uniform_real_distribution<double> d(-1.0, 1.0);
    Eigen::VectorXd lambda(nlp.num_constraints());
    for (int i = 0; i < lambda.size(); ++i) lambda[i] = d(rng);
    const std::vector<double> exact =
        Hessian(nlp, v, lambda, Collocation::HessianMode::kNestedAd);
    const std::vector<double> diff =
        Hessian(nlp, v, lambda, Collocation::HessianMode::kDifferencedGradient);
    ASSERT_EQ(exact.size(), diff.size());
    double largest = 0.0, err2 = 0.0, norm2 = 0.0, worst = 0.0;
    int nonzero = 0;
    for (size_t k = 0; k < exact.size(); ++k) {
      largest = std::max(largest, std::abs(exact[k]));
      if (exact[k] != 0.0) ++nonzero;
      norm2 += exact[k] * exact[k];
      err2 += (diff[k] - exact[k]) * (diff[k] - exact[k]);
    }
    for (size_t k = 0; k < exact.size(); ++k) {
      // Entry-wise: relative, with rounding of the largest entries as floor.
      const double tol = 1e-3 * std::abs(exact[k]) + 1e-6 * largest;
      worst = std::max(worst, std::abs(diff[k] - exact[k]) / tol);
    }
    EXPECT_GT(nonzero, 100);
    EXPECT_LT(std::sqrt(err2 / norm2), 1e-6)
        << "phase " << phase << " seed " << seed;
    EXPECT_LT(worst, 1.0) << "phase " << phase << " seed " << seed;
    // Both exact: they agree to rounding.
    const std::vector<double> rev =
        Hessian(nlp, v, lambda, Collocation::HessianMode::kNestedAd, true);
    ASSERT_EQ(rev.size(), exact.size());
    double rev_worst = 0.0;
    for (size_t k = 0; k < exact.size(); ++k) {
      const double tol = 1e-9 * std::abs(exact[k]) + 1e-12 * largest;
      rev_worst = std::max(rev_worst, std::abs(rev[k] - exact[k]) / tol);
    }
    EXPECT_LT(rev_worst, 1.0) << "phase " << phase << " seed " << seed;
    // It came from the tape: the phase's functions can be taped.
    const transcription::NodeFunctions& fn = *cp.phases[0].functions;
    const Eigen::VectorXd z = v.segment(nlp.point_index(0, 0), 26);
    const Eigen::VectorXd w = Eigen::VectorXd::Ones(fn.num_outputs());
    Eigen::MatrixXd h;
    EXPECT_TRUE(fn.WeightedHessian(z.data(), w.data(), {0, 1}, h));
  }
}

Eigen::VectorXd Transition(const m::TiltwingModel& model) {
  Eigen::VectorXd x = guess::TakeoffInitialState(model);
  x[m::kU] = 14.0;
  x[m::kW] = 1.2;
  x[m::kZ] = -25.0;
  x[m::kActuator0 + m::kTilt] = 1.0;  // post-stall blown wing
  return x;
}

TEST(VtolHessian, DifferencedMatchesNestedAdOnTakeoffPhases) {
  auto model = std::make_shared<const m::TiltwingModel>();
  const ocp::MultiPhaseProblem p =
      BuildVtolProblem(TakeoffMission(VtolTakeoffSpec{}), model);
  const Eigen::VectorXd x = Transition(*model);
  ExpectHessiansAgree(p, 0, x);  // volume floor rows
  Eigen::VectorXd cruise = x;
  cruise[m::kU] = 44.0;
  cruise[m::kZ] = -200.0;
  cruise[m::kX] = 900.0;
  cruise[m::kActuator0 + m::kTilt] = 0.15;
  ExpectHessiansAgree(p, 2, cruise);  // climb-gradient rows, wing-borne
}

TEST(VtolHessian, DifferencedMatchesNestedAdOnLandingPhase) {
  auto model = std::make_shared<const m::TiltwingModel>();
  const ocp::MultiPhaseProblem p =
      BuildVtolProblem(LandingMission(VtolLandingSpec{}), model);
  Eigen::VectorXd x = Transition(*model);
  x[m::kU] = 3.0;
  x[m::kW] = 2.0;  // descending
  x[m::kX] = -30.0;
  x[m::kActuator0 + m::kTilt] = 1.4;
  ExpectHessiansAgree(p, 1, x);
}

TEST(TiltwingSharedLoads, EqualFreshLoadsAcrossInputsAndModels) {
  m::TiltwingParameters heavy;
  heavy.mass_kg *= 1.2;
  heavy.prop_diameter_m *= 1.1;
  const m::TiltwingModel a, b(heavy);
  Eigen::VectorXd x = Transition(a);
  const Eigen::VectorXd u = Eigen::VectorXd::LinSpaced(7, -1.0, 2.0);
  const double fa = a.Loads<double>(x, u).force.z;
  EXPECT_EQ(a.SharedLoads<double>(x, u).force.z, fa);
  EXPECT_EQ(a.SharedLoads<double>(x, u).force.z, fa);  // a hit
  // Another model with the same input: its own loads.
  EXPECT_EQ(b.SharedLoads<double>(x, u).force.z, b.Loads<double>(x, u).force.z);
  EXPECT_NE(b.SharedLoads<double>(x, u).force.z, fa);
  // A changed input of each kind: a miss.
  for (int i : {m::kU, m::kR, m::kActuator0 + m::kElevator}) {
    Eigen::VectorXd y = x;
    y[i] += 0.01;
    EXPECT_EQ(a.SharedLoads<double>(y, u).thrust[3],
              a.Loads<double>(y, u).thrust[3]);
    EXPECT_EQ(a.SharedLoads<double>(y, u).moment.y,
              a.Loads<double>(y, u).moment.y);
  }
  Eigen::VectorXd v = u;
  v[0] += 1.0;
  EXPECT_EQ(a.SharedLoads<double>(x, v).motor_power[0],
            a.Loads<double>(x, v).motor_power[0]);
  // Ad1: same values, different seeds are different keys.
  ocp::Ad1Vector xa(19), ua(7), xb(19);
  for (int i = 0; i < 19; ++i) {
    xa[i] = ocp::Ad1(x[i], 26, i);
    xb[i] = ocp::Ad1(x[i], 26, (i + 1) % 19);
  }
  for (int i = 0; i < 7; ++i) ua[i] = ocp::Ad1(u[i], 26, 19 + i);
  const ocp::Ad1 fz = a.Loads<ocp::Ad1>(xa, ua).force.z;
  const ocp::Ad1 sz = a.SharedLoads<ocp::Ad1>(xa, ua).force.z;
  EXPECT_EQ(sz.value(), fz.value());
  EXPECT_EQ((sz.derivatives() - fz.derivatives()).norm(), 0.0);
  const ocp::Ad1 gz = a.SharedLoads<ocp::Ad1>(xb, ua).force.z;
  const ocp::Ad1 hz = a.Loads<ocp::Ad1>(xb, ua).force.z;
  EXPECT_EQ((gz.derivatives() - hz.derivatives()).norm(), 0.0);
  EXPECT_GT((gz.derivatives() - fz.derivatives()).norm(), 1.0);
}

}  // namespace
}  // namespace vertiplan::missions
