// Rows that keep Hermite-Simpson's quadratic control interpolant inside the
// control bounds between the collocation points (nlp::InterpolantRows), used
// for the tilt-wing's actuator-rate bounds.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <memory>

#include "solver/nlp/interpolant_rows.h"
#include "solver/nlp/mesh_refinement.h"
#include "solver/nlp/solver.h"
#include "solver/transcription/hermite_simpson.h"

namespace vertiplan::nlp {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// x = [tau, e, y], u = [a]: tau' = 1 (a clock), e' = a^2 (so that the mesh
// refinement sees an error), y' = a (an integrator), L = (a - 3 sin(2 pi
// tau))^2.
// With |a| <= 1 the optimum is a = sat(3 sin(2 pi tau)), whose kinks
// (sin = 1/3) fall inside intervals of a uniform 10-interval mesh.
struct Tracking {
  template <class S>
  void operator()(const Eigen::Matrix<S, -1, 1>& z,
                  Eigen::Matrix<S, -1, 1>& out) const {
    using std::sin;
    out.resize(4);
    out[0] = S(1.0);
    out[1] = z[3] * z[3];
    out[2] = z[3];
    const S e = z[3] - 3.0 * sin(2.0 * M_PI * z[0]);
    out[3] = e * e;
  }
};

// y_max bounds |y| (infinite: unbounded).
transcription::CollocationProblem TrackingProblem(double y_max = kInf) {
  transcription::CollocationPhase ph;
  ph.functions = std::make_shared<transcription::NodeFunctionsOf<Tracking>>(
      Tracking{}, 3, 1, 0);
  ph.x_lower = Eigen::Vector3d(-kInf, -kInf, -y_max);
  ph.x_upper = Eigen::Vector3d(kInf, kInf, y_max);
  ph.u_lower = Eigen::VectorXd::Constant(1, -1.0);
  ph.u_upper = Eigen::VectorXd::Constant(1, 1.0);
  ph.g_lower.resize(0);
  ph.g_upper.resize(0);
  ph.x0_lower = ph.x0_upper = Eigen::VectorXd::Zero(3);
  ph.xf_lower = ph.x_lower;
  ph.xf_upper = ph.x_upper;
  ph.duration_lower = ph.duration_upper = 1.0;
  transcription::CollocationProblem pr;
  pr.phases.push_back(ph);
  return pr;
}

InitialGuess ZeroGuess() {
  InitialGuess g;
  g.durations = {1.0};
  g.function = [](int, double s, Eigen::Ref<Eigen::VectorXd> x,
                  Eigen::Ref<Eigen::VectorXd> u) {
    x << s, 0.0, 0.0;
    u << 0.0;
  };
  return g;
}

// Largest |a| of the solution's control interpolant (or |y| of its state
// interpolant), 200 samples per interval.
double MaxControl(const transcription::CollocationSolution& sol,
                  bool state_y = false) {
  Eigen::VectorXd x(3), u(1);
  double m = 0.0;
  for (int k = 0; k < sol.phases[0].mesh.num_intervals(); ++k) {
    for (int s = 0; s <= 200; ++s) {
      sol.SampleInterval(0, k, s / 200.0, x, u);
      m = std::max(m, std::abs(state_y ? x[2] : u[0]));
    }
  }
  return m;
}

const std::vector<std::pair<int, int>> kIntegrator = {{2, 0}};

TEST(InterpolantRows, RowIsTheBernsteinCoefficientOfTheInterpolant) {
  const auto problem = TrackingProblem();
  transcription::Collocation nlp;
  ASSERT_EQ(nlp.Setup(problem, {transcription::PhaseMesh::Uniform(3)},
                      transcription::CollocationScheme::kHermiteSimpson),
            "");
  const InterpolantRows rows = InterpolantRows::Build(problem, nlp, true, {});
  ASSERT_EQ(rows.size(), 3);  // one per interval and bounded control
  Eigen::VectorXd v = Eigen::VectorXd::Random(nlp.num_variables());
  Eigen::VectorXd g(rows.size());
  rows.Evaluate(v.data(), g.data());
  for (int r = 0; r < rows.size(); ++r) {
    // The interpolant sampled from the NLP point equals the Bernstein form
    // with the row's value as the middle coefficient.
    Eigen::MatrixXd xs = Eigen::MatrixXd::Zero(3, 3), fs = xs, us(1, 3);
    us << v[rows.var_a[r]], v[rows.var_m[r]], v[rows.var_b[r]];
    Eigen::VectorXd xo(3), uo(1);
    for (double s : {0.1, 0.25, 0.6, 0.9}) {
      transcription::InterpolateHermiteSimpson(1.0, s, xs, fs, us, xo, uo);
      const double bern = us(0, 0) * (1 - s) * (1 - s) +
                          2 * g[r] * s * (1 - s) + us(0, 2) * s * s;
      EXPECT_NEAR(uo[0], bern, 1e-12);
    }
    EXPECT_EQ(rows.lower[r], -1.0);
    EXPECT_EQ(rows.upper[r], 1.0);
  }
  // Jacobian entries against a difference of the (linear) rows.
  std::vector<int> ri(3 * rows.size()), ci(3 * rows.size());
  std::vector<double> vals(3 * rows.size());
  rows.Structure(7, ri.data(), ci.data());
  rows.Values(v.data(), vals.data());
  for (size_t e = 0; e < vals.size(); ++e) {
    Eigen::VectorXd w = v;
    w[ci[e]] += 1.0;
    Eigen::VectorXd gw(rows.size());
    rows.Evaluate(w.data(), gw.data());
    EXPECT_NEAR(gw[ri[e] - 7] - g[ri[e] - 7], vals[e], 1e-12);
  }
}

TEST(InterpolantRows, KeepTheInterpolantInsideTheBounds) {
  const auto problem = TrackingProblem();
  const std::vector<transcription::PhaseMesh> mesh = {
      transcription::PhaseMesh::Uniform(10)};
  Settings plain;
  const Result a = Solve(problem, mesh, plain, ZeroGuess());
  ASSERT_TRUE(a.is_solved()) << a.message;
  Settings bounded;
  bounded.bound_control_interpolant = true;
  const Result b = Solve(problem, mesh, bounded, ZeroGuess());
  ASSERT_TRUE(b.is_solved()) << b.message;
  // Without the rows the quadratic overshoots |a| <= 1 near the kinks
  // (about 0.07 between node and midpoint); with them it does not.
  EXPECT_GT(MaxControl(a.solution), 1.01);
  EXPECT_LE(MaxControl(b.solution), 1.0 + 1e-7);
  EXPECT_EQ(b.num_constraints, a.num_constraints + 10);
  EXPECT_EQ(b.lambda_interpolant.size(), 10);
  EXPECT_GT(b.lambda_interpolant.cwiseAbs().maxCoeff(), 0.0);  // some active
  // More constrained: not cheaper; and close (the optimum is the same
  // function, only its piecewise-quadratic approximation changes).
  EXPECT_GE(b.objective, a.objective - 1e-7);
  EXPECT_LT(b.objective, 1.05 * a.objective);
}

TEST(InterpolantRows, IntegratorRowsAreTheBernsteinCoefficientsOfTheCubic) {
  const auto problem = TrackingProblem(0.1);
  transcription::Collocation nlp;
  const auto mesh = transcription::PhaseMesh::Uniform(4).Split({1, 2, 1, 1});
  ASSERT_EQ(nlp.Setup(problem, {mesh},
                      transcription::CollocationScheme::kHermiteSimpson),
            "");
  InterpolantRows rows =
      InterpolantRows::Build(problem, nlp, false, kIntegrator);
  ASSERT_EQ(rows.size(), 2 * mesh.num_intervals());
  ASSERT_EQ(rows.Bind(nlp), "");
  Eigen::VectorXd v = Eigen::VectorXd::Random(nlp.num_variables());
  v[nlp.duration_index(0)] = 1.7;
  Eigen::VectorXd g(rows.size());
  rows.Evaluate(v.data(), g.data());
  for (int k = 0; k < mesh.num_intervals(); ++k) {
    // The Hermite cubic of y (end slopes h u) in Bernstein form.
    const int a = nlp.point_index(0, 2 * k), b = nlp.point_index(0, 2 * k + 2);
    const double h = 1.7 * mesh.fractions[k];
    Eigen::MatrixXd xs = Eigen::MatrixXd::Zero(3, 3), fs = xs,
                    us = Eigen::MatrixXd::Zero(1, 3);
    xs(2, 0) = v[a + 2];
    xs(2, 2) = v[b + 2];
    fs(2, 0) = v[a + 3];
    fs(2, 2) = v[b + 3];
    Eigen::VectorXd xo(3), uo(1);
    for (double s : {0.1, 0.4, 0.8}) {
      transcription::InterpolateHermiteSimpson(h, s, xs, fs, us, xo, uo);
      const double t = 1 - s;
      const double bern = xs(2, 0) * t * t * t + 3 * g[2 * k] * s * t * t +
                          3 * g[2 * k + 1] * s * s * t + xs(2, 2) * s * s * s;
      EXPECT_NEAR(xo[2], bern, 1e-12) << k;
    }
  }
  // Jacobian and Hessian (bilinear rows) against differences.
  std::vector<int> ri(3 * rows.size()), ci(3 * rows.size());
  std::vector<double> jac(3 * rows.size()), jac2(3 * rows.size());
  rows.Structure(0, ri.data(), ci.data());
  rows.Values(v.data(), jac.data());
  Eigen::VectorXd lambda = Eigen::VectorXd::Random(rows.size());
  std::vector<double> hess(nlp.hessian_nnz(), 0.0);
  rows.AddHessian(lambda.data(), hess.data());
  std::vector<int> hr(nlp.hessian_nnz()), hc(nlp.hessian_nnz());
  nlp.HessianStructure(hr.data(), hc.data());
  const double eps = 1e-6;
  for (size_t e = 0; e < jac.size(); ++e) {
    Eigen::VectorXd w = v;
    w[ci[e]] += eps;
    Eigen::VectorXd gw(rows.size());
    rows.Evaluate(w.data(), gw.data());
    EXPECT_NEAR((gw[ri[e]] - g[ri[e]]) / eps, jac[e], 1e-8);
  }
  // d/dv_c of sum_r lambda_r dg_r/dv_d = the Hessian entry (c, d).
  Eigen::MatrixXd want =
      Eigen::MatrixXd::Zero(nlp.num_variables(), nlp.num_variables());
  for (int c = 0; c < nlp.num_variables(); ++c) {
    Eigen::VectorXd w = v;
    w[c] += eps;
    rows.Values(w.data(), jac2.data());
    for (size_t e = 0; e < jac.size(); ++e)
      want(c, ci[e]) += lambda[ri[e]] * (jac2[e] - jac[e]) / eps;
  }
  Eigen::MatrixXd got =
      Eigen::MatrixXd::Zero(nlp.num_variables(), nlp.num_variables());
  for (size_t e = 0; e < hess.size(); ++e) {
    got(hr[e], hc[e]) += hess[e];
    if (hr[e] != hc[e]) got(hc[e], hr[e]) += hess[e];
  }
  EXPECT_GT(want.cwiseAbs().maxCoeff(), 0.01);
  EXPECT_LT((got - want).cwiseAbs().maxCoeff(), 1e-7);
}

TEST(InterpolantRows, IntegratorRowsKeepTheStateInsideItsBounds) {
  const auto problem = TrackingProblem(0.12);
  const std::vector<transcription::PhaseMesh> mesh = {
      transcription::PhaseMesh::Uniform(10)};
  Settings plain;
  const Result a = Solve(problem, mesh, plain, ZeroGuess());
  ASSERT_TRUE(a.is_solved()) << a.message;
  Settings bounded;
  bounded.bound_integrator_states = kIntegrator;
  const Result b = Solve(problem, mesh, bounded, ZeroGuess());
  ASSERT_TRUE(b.is_solved()) << b.message;
  EXPECT_GT(MaxControl(a.solution, true), 0.12 + 1e-4);  // 3e-4 measured
  EXPECT_LE(MaxControl(b.solution, true), 0.12 + 1e-7);
  EXPECT_GE(b.objective, a.objective - 1e-7);
}

TEST(InterpolantRows, MultipliersFollowTheMesh) {
  const auto problem = TrackingProblem();
  transcription::Collocation c4, c8;
  const auto m4 = transcription::PhaseMesh::Uniform(4);
  ASSERT_EQ(c4.Setup(problem, {m4},
                     transcription::CollocationScheme::kHermiteSimpson),
            "");
  ASSERT_EQ(c8.Setup(problem, {m4.Split({2, 2, 1, 1})},
                     transcription::CollocationScheme::kHermiteSimpson),
            "");
  const InterpolantRows r4 = InterpolantRows::Build(problem, c4, true, {});
  const InterpolantRows r8 = InterpolantRows::Build(problem, c8, true, {});
  ASSERT_EQ(r8.size(), 6);
  const Eigen::Vector4d lam(1.0, -2.0, 3.0, 4.0);
  Eigen::VectorXd same, split;
  ASSERT_TRUE(TransferInterpolantDuals(c4, r4, lam, c4, r4, same));
  EXPECT_EQ((same - Eigen::VectorXd(lam)).norm(), 0.0);
  ASSERT_TRUE(TransferInterpolantDuals(c4, r4, lam, c8, r8, split));
  Eigen::VectorXd want(6);
  want << 0.5, 0.5, -1.0, -1.0, 3.0, 4.0;  // halves carry half each
  EXPECT_LT((split - want).norm(), 1e-14);
  EXPECT_FALSE(TransferInterpolantDuals(c4, r4, Eigen::VectorXd::Zero(3), c8,
                                        r8, split));
}

TEST(InterpolantRows, WarmStartedRefinementKeepsTheBounds) {
  const auto problem = TrackingProblem(0.12);
  Settings s;
  s.bound_control_interpolant = true;
  s.bound_integrator_states = kIntegrator;
  MeshRefinementSettings mesh;
  mesh.tolerance = 1e-6;
  mesh.max_passes = 3;
  mesh.warm_start_duals = true;
  const RefinementResult r = SolveWithMeshRefinement(
      problem, {transcription::PhaseMesh::Uniform(6)}, s, mesh, ZeroGuess());
  ASSERT_GE(r.passes.size(), 2u);
  ASSERT_TRUE(r.final.is_solved()) << r.final.message;
  EXPECT_LE(MaxControl(r.final.solution), 1.0 + 1e-7);
  EXPECT_LE(MaxControl(r.final.solution, true), 0.12 + 1e-7);
  EXPECT_EQ(r.final.lambda_interpolant.size(),
            3 * r.final.solution.phases[0].mesh.num_intervals());
}

}  // namespace
}  // namespace vertiplan::nlp
