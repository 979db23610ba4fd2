#include "solver/transcription/foh.h"

#include <gtest/gtest.h>

#include <cmath>
#include <unsupported/Eigen/MatrixFunctions>

#include "solver/models/rcam.h"
#include "solver/models/rcam_trim.h"

namespace vertiplan::transcription {
namespace {

using Eigen::MatrixXd;
using Eigen::VectorXd;
using I = models::RcamIndex;
constexpr double kDeg = M_PI / 180.0;

// xdot = F x + G u (default: a damped oscillator pair driven by two
// inputs). The Jacobian pattern is F's and G's nonzeros, so structurally
// zero columns of F take the kernel's skipped-column path.
class LinearModel final : public ocp::ModelBase<LinearModel> {
 public:
  LinearModel() : F_(3, 3), G_(3, 2) {
    F_ << 0.0, 1.0, 0.0, -4.0, -0.3, 0.5, 0.2, 0.0, -1.0;
    G_ << 0.0, 0.0, 1.0, 0.0, 0.3, 2.0;
  }
  LinearModel(MatrixXd F, MatrixXd G) : F_(std::move(F)), G_(std::move(G)) {}
  std::string_view name() const override { return "linear"; }
  int num_states() const override { return static_cast<int>(F_.rows()); }
  int num_controls() const override { return static_cast<int>(G_.cols()); }
  std::vector<std::string> state_names() const override {
    return std::vector<std::string>(F_.rows(), "x");
  }
  std::vector<std::string> control_names() const override {
    return std::vector<std::string>(G_.cols(), "u");
  }
  void JacobianPattern(Eigen::Ref<Eigen::MatrixXi> A,
                       Eigen::Ref<Eigen::MatrixXi> B) const override {
    A = (F_.array() != 0.0).cast<int>();
    B = (G_.array() != 0.0).cast<int>();
  }
  template <class S, class X, class U, class P, class O>
  void Dynamics(const X& x, const U& u, const P&, O& xdot) const {
    for (int i = 0; i < F_.rows(); ++i) {
      S acc = S(0.0);
      for (int j = 0; j < F_.cols(); ++j) acc += F_(i, j) * x[j];
      for (int j = 0; j < G_.cols(); ++j) acc += G_(i, j) * u[j];
      xdot[i] = acc;
    }
  }
  MatrixXd F_, G_;
};

// Exact FOH maps of the linear system by the matrix exponential of
// [[F s, G s, 0], [0, 0, I], [0, 0, 0]] acting on (x, u_k, u_k+1 - u_k).
void ExactFoh(const LinearModel& m, double s, MatrixXd* A, MatrixXd* Bm,
              MatrixXd* Bp) {
  const int n = static_cast<int>(m.F_.rows()),
            k = static_cast<int>(m.G_.cols());
  MatrixXd M = MatrixXd::Zero(n + 2 * k, n + 2 * k);
  M.block(0, 0, n, n) = m.F_ * s;
  M.block(0, n, n, k) = m.G_ * s;
  M.block(n, n + k, k, k).setIdentity();
  const MatrixXd E = M.exp();
  *A = E.block(0, 0, n, n);
  const MatrixXd g1 = E.block(0, n, n, k), g2 = E.block(0, n + k, n, k);
  *Bm = g1 - g2;
  *Bp = g2;
}

// Two integrator states (structurally zero columns of A, which the kernel
// does not integrate) in front of the oscillator: still exact.
TEST(Foh, ExactWithStatesThatDoNotFeedBack) {
  MatrixXd F = MatrixXd::Zero(5, 5), G = MatrixXd::Zero(5, 2);
  F.block(2, 2, 3, 3) << 0.0, 1.0, 0.0, -4.0, -0.3, 0.5, 0.2, 0.0, -1.0;
  F(0, 2) = 1.0;
  F(1, 3) = 2.0;
  F(1, 4) = -0.5;
  G.block(2, 0, 3, 2) << 0.0, 0.0, 1.0, 0.0, 0.3, 2.0;
  G(0, 1) = 0.1;
  const LinearModel m(F, G);
  FohDiscretizer d(m, VectorXd(0), 100);
  EXPECT_FALSE(d.fixed_size());
  VectorXd xk(5), uk(2), uk1(2);
  xk << 3.0, -2.0, 1.0, -0.5, 2.0;
  uk << 0.3, -1.0;
  uk1 << -0.7, 0.4;
  const double s = 1.3;
  FohInterval out;
  d.Discretize(xk, uk, uk1, s, &out);
  MatrixXd A, Bm, Bp;
  ExactFoh(m, s, &A, &Bm, &Bp);
  EXPECT_LT((out.A - A).cwiseAbs().maxCoeff(), 1e-7);
  EXPECT_LT((out.Bm - Bm).cwiseAbs().maxCoeff(), 1e-7);
  EXPECT_LT((out.Bp - Bp).cwiseAbs().maxCoeff(), 1e-7);
  EXPECT_LT((out.x_end - (A * xk + Bm * uk + Bp * uk1)).cwiseAbs().maxCoeff(),
            1e-7);
  // The skipped columns are exactly unit vectors.
  EXPECT_EQ(out.A.col(0), VectorXd::Unit(5, 0));
  EXPECT_EQ(out.A.col(1), VectorXd::Unit(5, 1));
}

TEST(Foh, ExactForALinearSystem) {
  const LinearModel m;
  FohDiscretizer d(m, VectorXd(0), 100);
  VectorXd xk(3), uk(2), uk1(2);
  xk << 1.0, -0.5, 2.0;
  uk << 0.3, -1.0;
  uk1 << -0.7, 0.4;
  const double s = 1.7;
  FohInterval out;
  d.Discretize(xk, uk, uk1, s, &out);
  MatrixXd A, Bm, Bp;
  ExactFoh(m, s, &A, &Bm, &Bp);
  EXPECT_LT((out.A - A).cwiseAbs().maxCoeff(), 1e-7);
  EXPECT_LT((out.Bm - Bm).cwiseAbs().maxCoeff(), 1e-7);
  EXPECT_LT((out.Bp - Bp).cwiseAbs().maxCoeff(), 1e-7);
  const VectorXd x1 = A * xk + Bm * uk + Bp * uk1;
  EXPECT_LT((out.x_end - x1).cwiseAbs().maxCoeff(), 1e-7);
  // The only error is the integrator's: fourth order in the substep.
  FohDiscretizer coarse(m, VectorXd(0), 50);
  FohInterval out50;
  coarse.Discretize(xk, uk, uk1, s, &out50);
  const double ratio =
      (out50.A - A).cwiseAbs().maxCoeff() / (out.A - A).cwiseAbs().maxCoeff();
  EXPECT_GT(ratio, 14.0);
  EXPECT_LT(ratio, 18.0);
  // Dilation sensitivity against the exact flow's derivative in s.
  const double h = 1e-5;
  MatrixXd Ap, Bmp, Bpp, Am, Bmm, Bpm;
  ExactFoh(m, s + h, &Ap, &Bmp, &Bpp);
  ExactFoh(m, s - h, &Am, &Bmm, &Bpm);
  const VectorXd dz =
      ((Ap * xk + Bmp * uk + Bpp * uk1) - (Am * xk + Bmm * uk + Bpm * uk1)) /
      (2 * h);
  EXPECT_LT((out.z - dz).cwiseAbs().maxCoeff(), 1e-6);
  // The affine model reproduces the reference exactly.
  const VectorXd pred =
      out.A * xk + out.Bm * uk + out.Bp * uk1 + out.z * s + out.w;
  EXPECT_LT((pred - out.x_end).cwiseAbs().maxCoeff(), 1e-12);
  // And, the system being linear in (x, u), any other (x, u) at the same s.
  VectorXd x2(3), v(2), v1(2);
  x2 << -3.0, 0.1, 0.2;
  v << 1.0, 1.0;
  v1 << 0.0, -2.0;
  VectorXd end2;
  d.Propagate(x2, v, v1, s, &end2);
  const VectorXd pred2 =
      out.A * x2 + out.Bm * v + out.Bp * v1 + out.z * s + out.w;
  EXPECT_LT((pred2 - end2).cwiseAbs().maxCoeff(), 1e-8);
}

// An independent fine integration of the RCAM in physical time.
VectorXd FineRk4(const ocp::DynamicsModel& m, const VectorXd& x0,
                 const VectorXd& uk, const VectorXd& uk1, double T, int n) {
  VectorXd x = x0, k1(x0.size()), k2(x0.size()), k3(x0.size()), k4(x0.size());
  const double h = T / n;
  auto u = [&](double t) -> VectorXd { return uk + (t / T) * (uk1 - uk); };
  for (int i = 0; i < n; ++i) {
    const double t = i * h;
    m.Evaluate(x, u(t), VectorXd(0), k1);
    m.Evaluate(VectorXd(x + 0.5 * h * k1), u(t + 0.5 * h), VectorXd(0), k2);
    m.Evaluate(VectorXd(x + 0.5 * h * k2), u(t + 0.5 * h), VectorXd(0), k3);
    m.Evaluate(VectorXd(x + h * k3), u(t + h), VectorXd(0), k4);
    x += (h / 6.0) * (k1 + 2 * k2 + 2 * k3 + k4);
  }
  return x;
}

struct RcamCase {
  VectorXd x, uk, uk1;
  double s;
};

RcamCase Manoeuvre(const models::Rcam& m) {
  const models::RcamTrim t = models::TrimWingsLevel(m, 100.0, 0.0);
  RcamCase c{t.x, t.u, t.u, 12.0};
  c.x[I::kPn] = -20000.0;
  c.x[I::kPd] = -3000.0;
  c.x[I::kPhi] = 8.0 * kDeg;
  c.x[I::kP] = 0.02;
  c.x[I::kV] = 1.5;
  c.uk[I::kAileron] = 2.0 * kDeg;
  c.uk1[I::kAileron] = -3.0 * kDeg;
  c.uk1[I::kElevator] -= 1.0 * kDeg;
  c.uk1[I::kRudder] = 2.0 * kDeg;
  c.uk1[I::kThrottleCmd] += 0.01;
  return c;
}

TEST(Foh, RcamPropagationMatchesFineRungeKutta) {
  models::RcamParameters prm;
  prm.wind_ned_mps = Eigen::Vector3d(0.0, 5.0, 0.0);
  const models::Rcam m(prm);
  const RcamCase c = Manoeuvre(m);
  FohDiscretizer d(m, VectorXd(0), 60);  // 0.2 s steps
  VectorXd end;
  d.Propagate(c.x, c.uk, c.uk1, c.s, &end);
  const VectorXd ref = FineRk4(m, c.x, c.uk, c.uk1, c.s, 4000);
  for (int i = 0; i < 13; ++i) {
    EXPECT_NEAR(end[i], ref[i], 1e-5 * std::max(1.0, std::abs(ref[i]))) << i;
  }
  FohInterval out;
  d.Discretize(c.x, c.uk, c.uk1, c.s, &out);
  EXPECT_LT((out.x_end - end).cwiseAbs().maxCoeff(), 1e-9);
}

TEST(Foh, RcamSensitivitiesMatchFiniteDifferencesOfTheFlow) {
  const models::Rcam m;
  const RcamCase c = Manoeuvre(m);
  FohDiscretizer d(m, VectorXd(0), 24);
  FohInterval out;
  d.Discretize(c.x, c.uk, c.uk1, c.s, &out);
  VectorXd ep, em;
  auto col = [&](int which, int j) -> VectorXd {
    VectorXd x = c.x, uk = c.uk, uk1 = c.uk1;
    double s = c.s;
    double* target = which == 0   ? &x[j]
                     : which == 1 ? &uk[j]
                     : which == 2 ? &uk1[j]
                                  : &s;
    const double h = 1e-5 * std::max(1.0, std::abs(*target));
    const double v0 = *target;
    *target = v0 + h;
    d.Propagate(x, uk, uk1, s, &ep);
    *target = v0 - h;
    d.Propagate(x, uk, uk1, s, &em);
    return (ep - em) / (2 * h);
  };
  auto close = [](const VectorXd& a, const VectorXd& b) {
    return (a - b).cwiseAbs().maxCoeff() /
           std::max(1.0, b.cwiseAbs().maxCoeff());
  };
  for (int j = 0; j < 13; ++j)
    EXPECT_LT(close(out.A.col(j), col(0, j)), 1e-5) << "A col " << j;
  for (int j = 0; j < 4; ++j) {
    EXPECT_LT(close(out.Bm.col(j), col(1, j)), 1e-5) << "Bm col " << j;
    EXPECT_LT(close(out.Bp.col(j), col(2, j)), 1e-5) << "Bp col " << j;
  }
  EXPECT_LT(close(out.z, col(3, 0)), 1e-5);
}

TEST(Foh, ContinuousConstraintIntegralAndItsSensitivity) {
  const models::Rcam m;
  RcamCase c = Manoeuvre(m);
  c.x[I::kPhi] = 14.0 * kDeg;  // rolls past 15 deg inside the interval
  c.x[I::kP] = 0.05;
  c.uk[I::kAileron] = -2.0 * kDeg;
  c.uk1[I::kAileron] = -2.0 * kDeg;
  StateBoxConstraint box({I::kPhi, I::kTheta}, Eigen::Vector2d(-15, -15) * kDeg,
                         Eigen::Vector2d(15, 15) * kDeg);
  FohDiscretizer d(m, VectorXd(0), 60, &box);
  FohInterval out;
  d.Discretize(c.x, c.uk, c.uk1, c.s, &out);
  ASSERT_EQ(out.y_end.size(), 4);
  EXPECT_GT(out.y_end[1], 1e-6);  // phi above its upper bound
  EXPECT_EQ(out.y_end[0], 0.0);
  // Quadrature of max(phi - 15 deg, 0)^2 along a fine trajectory.
  double integral = 0.0;
  const int n = 4000;
  VectorXd x = c.x;
  for (int i = 0; i < n; ++i) {
    const double t = c.s * i / n;
    const VectorXd uk = c.uk + (t / c.s) * (c.uk1 - c.uk);
    const VectorXd uk1 = c.uk + ((t + c.s / n) / c.s) * (c.uk1 - c.uk);
    const VectorXd xn = FineRk4(m, x, uk, uk1, c.s / n, 1);
    const double a = std::max(x[I::kPhi] - 15 * kDeg, 0.0);
    const double b = std::max(xn[I::kPhi] - 15 * kDeg, 0.0);
    integral += 0.5 * (a * a + b * b) * c.s / n;
    x = xn;
  }
  EXPECT_NEAR(out.y_end[1], integral, 1e-3 * integral);
  // Sensitivity to the initial roll rate by finite differences.
  VectorXd xp = c.x, xm = c.x, ep, em, yp, ym;
  const double h = 1e-6;
  xp[I::kP] += h;
  xm[I::kP] -= h;
  d.Propagate(xp, c.uk, c.uk1, c.s, &ep, &yp);
  d.Propagate(xm, c.uk, c.uk1, c.s, &em, &ym);
  const double fd = (yp[1] - ym[1]) / (2 * h);
  EXPECT_NEAR(out.Ac(1, I::kP), fd, 1e-4 * std::abs(fd));
  const double fds = [&] {
    VectorXd a, b, ya, yb;
    d.Propagate(c.x, c.uk, c.uk1, c.s + 1e-5, &a, &ya);
    d.Propagate(c.x, c.uk, c.uk1, c.s - 1e-5, &b, &yb);
    return (ya[1] - yb[1]) / 2e-5;
  }();
  EXPECT_NEAR(out.zc[1], fds, 1e-4 * std::abs(fds));
}

// The fixed-size RCAM kernel and the generic dynamic one compute the same
// thing (same arithmetic up to summation order), with the continuous-time
// integrals too.
TEST(Foh, FixedSizeKernelAgreesWithTheDynamicOne) {
  const models::Rcam m;
  RcamCase c = Manoeuvre(m);
  c.x[I::kPhi] = 14.0 * kDeg;
  c.x[I::kP] = 0.05;
  c.uk[I::kAileron] = -2.0 * kDeg;
  c.uk1[I::kAileron] = -2.0 * kDeg;
  StateBoxConstraint box({I::kPhi, I::kTheta}, Eigen::Vector2d(-15, -15) * kDeg,
                         Eigen::Vector2d(15, 15) * kDeg);
  FohDiscretizer fix(m, VectorXd(0), 30, &box, FohStorage::kAuto);
  FohDiscretizer dyn(m, VectorXd(0), 30, &box, FohStorage::kDynamic);
  EXPECT_TRUE(fix.fixed_size());
  EXPECT_FALSE(dyn.fixed_size());
  FohInterval a, b;
  fix.Discretize(c.x, c.uk, c.uk1, c.s, &a);
  dyn.Discretize(c.x, c.uk, c.uk1, c.s, &b);
  auto rel = [](const auto& p, const auto& q) {
    return (p - q).cwiseAbs().maxCoeff() /
           std::max(1.0, q.cwiseAbs().maxCoeff());
  };
  EXPECT_LT(rel(a.x_end, b.x_end), 1e-12);
  EXPECT_LT(rel(a.A, b.A), 1e-12);
  EXPECT_LT(rel(a.Bm, b.Bm), 1e-12);
  EXPECT_LT(rel(a.Bp, b.Bp), 1e-12);
  EXPECT_LT(rel(a.z, b.z), 1e-12);
  EXPECT_LT(rel(a.w, b.w), 1e-9);
  ASSERT_EQ(a.y_end.size(), 4);
  EXPECT_GT(a.y_end[1], 0.0);
  EXPECT_LT(rel(a.y_end, b.y_end), 1e-12);
  EXPECT_LT(rel(a.Ac, b.Ac), 1e-12);
  EXPECT_LT(rel(a.zc, b.zc), 1e-12);
  VectorXd ea, eb, ya, yb;
  fix.Propagate(c.x, c.uk, c.uk1, c.s, &ea, &ya);
  dyn.Propagate(c.x, c.uk, c.uk1, c.s, &eb, &yb);
  EXPECT_LT(rel(ea, a.x_end), 1e-9);
  EXPECT_LT(rel(ea, eb), 1e-12);
  EXPECT_LT(rel(ya, yb), 1e-12);
}

}  // namespace
}  // namespace vertiplan::transcription
