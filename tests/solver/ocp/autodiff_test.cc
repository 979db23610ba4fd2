#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <cstdlib>

#include "solver/models/ehang184.h"
#include "solver/models/rcam.h"
#include "solver/models/tiltwing.h"
#include "solver/models/tiltwing_trim.h"
#include "solver/ocp/autodiff.h"

namespace {
std::atomic<long> g_mallocs{0};
}  // namespace

// Counts every heap allocation of this binary (glibc): Eigen's dynamic
// storage goes through malloc, and so does operator new.
extern "C" void* __libc_malloc(std::size_t n);
extern "C" void* malloc(std::size_t n) {
  g_mallocs.fetch_add(1, std::memory_order_relaxed);
  return __libc_malloc(n);
}

namespace vertiplan::ocp {
namespace {

namespace m = models;
using Eigen::MatrixXd;
using Eigen::VectorXd;
// The heap-based scalars the fixed-capacity ones replaced: the reference.
using DynAd1 = Eigen::AutoDiffScalar<VectorXd>;
using DynAd2 = Eigen::AutoDiffScalar<Eigen::Matrix<DynAd1, Eigen::Dynamic, 1>>;
template <class S>
using Vec = Eigen::Matrix<S, Eigen::Dynamic, 1>;

template <class S1>
void Seed1(const VectorXd& z, int nx, Vec<S1>* x, Vec<S1>* u) {
  const int n = static_cast<int>(z.size());
  for (int i = 0; i < n; ++i) {
    (i < nx ? (*x)[i] : (*u)[i - nx]) = S1(z[i], n, i);
  }
}

template <class S2>
void Seed2(const VectorXd& z, int nx, Vec<S2>* x, Vec<S2>* u) {
  using S1 = typename S2::Scalar;
  const int n = static_cast<int>(z.size());
  for (int i = 0; i < n; ++i) {
    S2& s = i < nx ? (*x)[i] : (*u)[i - nx];
    s.value() = S1(z[i], n, i);
    s.derivatives().resize(n);
    for (int b = 0; b < n; ++b) {
      s.derivatives()[b] = S1(b == i ? 1.0 : 0.0, VectorXd::Zero(n));
    }
  }
}

// Jacobian (nx x n) and sum_k w_k Hessian_k (n x n) of the tilt-wing
// dynamics with scalar types S1 / S2.
template <class S1, class S2>
void TiltwingDerivatives(const m::TiltwingModel& model, const VectorXd& z,
                         MatrixXd* jac, MatrixXd* hess) {
  const int nx = m::kNumTiltwingStates, n = static_cast<int>(z.size());
  Vec<S1> x1(nx), u1(n - nx), p1(0), f1(nx);
  Seed1(z, nx, &x1, &u1);
  model.Dynamics<S1>(x1, u1, p1, f1);
  jac->setZero(nx, n);
  for (int r = 0; r < nx; ++r) {
    for (int c = 0; c < f1[r].derivatives().size(); ++c) {
      (*jac)(r, c) = f1[r].derivatives()[c];
    }
  }
  Vec<S2> x2(nx), u2(n - nx), p2(0), f2(nx);
  Seed2(z, nx, &x2, &u2);
  model.Dynamics<S2>(x2, u2, p2, f2);
  hess->setZero(n, n);
  for (int k = 0; k < nx; ++k) {
    const double w = 0.5 + 0.1 * k;
    const auto& outer = f2[k].derivatives();
    for (int a = 0; a < outer.size(); ++a) {
      for (int b = 0; b < outer[a].derivatives().size(); ++b) {
        (*hess)(a, b) += w * outer[a].derivatives()[b];
      }
    }
  }
}

std::vector<VectorXd> TiltwingPoints(const m::TiltwingModel& model) {
  std::vector<VectorXd> pts;
  const double deg = M_PI / 180.0;
  struct Case {
    double v;
    m::TrimMode mode;
    std::array<double, 3> guess;
  };
  for (const Case& c :
       {Case{0.0, m::TrimMode::kDifferentialThrust, {90 * deg, 232, 218}},
        Case{25.0, m::TrimMode::kDifferentialThrust, {45 * deg, 205, 190}},
        Case{46.0, m::TrimMode::kElevator, {8 * deg, 170, 0}}}) {
    const m::TiltwingTrim t = m::TrimTiltwing(model, c.v, c.mode, c.guess);
    VectorXd z(m::kNumTiltwingStates + m::kNumActuators);
    z.head(m::kNumTiltwingStates) = m::TrimState(c.v, 0.03, t.actuators);
    // Rates, attitude and actuator rates away from zero: every term counts.
    z.segment<6>(m::kP) += VectorXd::LinSpaced(6, -0.2, 0.3);
    z.tail(m::kNumActuators) = VectorXd::LinSpaced(m::kNumActuators, -2, 2);
    pts.push_back(z);
  }
  return pts;
}

TEST(Autodiff, TiltwingDerivativesEqualHeapBasedScalars) {
  const m::TiltwingModel model;
  for (const VectorXd& z : TiltwingPoints(model)) {
    MatrixXd jr, hr, jf, hf;
    TiltwingDerivatives<DynAd1, DynAd2>(model, z, &jr, &hr);
    TiltwingDerivatives<Ad1, Ad2>(model, z, &jf, &hf);
    ASSERT_GT(jr.cwiseAbs().maxCoeff(), 0.0);
    ASSERT_GT(hr.cwiseAbs().maxCoeff(), 0.0);
    // Same operations in the same order: equal to rounding.
    EXPECT_LE((jf - jr).cwiseAbs().maxCoeff(),
              1e-12 * (1.0 + jr.cwiseAbs().maxCoeff()));
    EXPECT_LE((hf - hr).cwiseAbs().maxCoeff(),
              1e-12 * (1.0 + hr.cwiseAbs().maxCoeff()));
    EXPECT_LE((hf - hf.transpose()).cwiseAbs().maxCoeff(),
              1e-9 * (1.0 + hf.cwiseAbs().maxCoeff()));
  }
}

// One Ad1 and one Ad2 evaluation through the model interface, inputs and
// outputs preallocated: the heap count before and after.
long AllocationsOfEvaluation(const DynamicsModel& model, const VectorXd& z) {
  const int nx = model.num_states(), n = static_cast<int>(z.size());
  Ad1Vector x1(nx), u1(n - nx), p1(0), f1(nx);
  Ad2Vector x2(nx), u2(n - nx), p2(0), f2(nx);
  Seed1(z, nx, &x1, &u1);
  Seed2(z, nx, &x2, &u2);
  model.Evaluate(x1, u1, p1, f1);  // outputs take their size once
  model.Evaluate(x2, u2, p2, f2);
  const long before = g_mallocs.load();
  model.Evaluate(x1, u1, p1, f1);
  model.Evaluate(x2, u2, p2, f2);
  const long after = g_mallocs.load();
  EXPECT_GT(f1[0].derivatives().size(), 0);
  return after - before;
}

TEST(Autodiff, ModelDerivativeEvaluationsDoNotAllocate) {
  const m::TiltwingModel tiltwing;
  EXPECT_EQ(AllocationsOfEvaluation(tiltwing, TiltwingPoints(tiltwing)[1]), 0);
  const m::Rcam rcam;
  VectorXd zr =
      VectorXd::LinSpaced(rcam.num_states() + rcam.num_controls(), 0.1, 1.0);
  zr[3] = 80.0;  // airspeed along body x
  EXPECT_EQ(AllocationsOfEvaluation(rcam, zr), 0);
  const m::Ehang184 ehang;
  EXPECT_EQ(AllocationsOfEvaluation(
                ehang, VectorXd::LinSpaced(
                           ehang.num_states() + ehang.num_controls(), -1, 2)),
            0);
  // The counter sees heap work: the heap-based scalars allocate per op.
  const VectorXd z = TiltwingPoints(tiltwing)[1];
  Vec<DynAd1> x(m::kNumTiltwingStates), u(m::kNumActuators), p(0),
      f(m::kNumTiltwingStates);
  Seed1(z, m::kNumTiltwingStates, &x, &u);
  const long before = g_mallocs.load();
  tiltwing.Dynamics<DynAd1>(x, u, p, f);
  EXPECT_GT(g_mallocs.load() - before, 100);
}

TEST(Autodiff, Atan2WithConstantOperands) {
  // d/dz atan2(a(z), b(z)) against the closed form, with either operand a
  // constant (no derivative vector), and the second derivative by Ad2.
  const double a0 = 0.7, b0 = -1.3;
  const Ad1 a(a0, 2, 0), b(b0, 2, 1), ca(a0), cb(b0);
  const double h = a0 * a0 + b0 * b0;
  const Ad1 r = atan2(a, b), ra = atan2(ca, b), rb = atan2(a, cb);
  EXPECT_DOUBLE_EQ(r.value(), std::atan2(a0, b0));
  EXPECT_NEAR(r.derivatives()[0], b0 / h, 1e-15);
  EXPECT_NEAR(r.derivatives()[1], -a0 / h, 1e-15);
  ASSERT_EQ(ra.derivatives().size(), 2);
  EXPECT_NEAR(ra.derivatives()[0], 0.0, 1e-15);
  EXPECT_NEAR(ra.derivatives()[1], -a0 / h, 1e-15);
  ASSERT_EQ(rb.derivatives().size(), 2);
  EXPECT_NEAR(rb.derivatives()[0], b0 / h, 1e-15);
  EXPECT_NEAR(rb.derivatives()[1], 0.0, 1e-15);
  // d2/da2 atan2(a, b) = -2 a b / h^2.
  Ad2Vector x(2), u(0);
  Seed2((VectorXd(2) << a0, b0).finished(), 2, &x, &u);
  const Ad2 r2 = atan2(x[0], x[1]);
  EXPECT_NEAR(r2.derivatives()[0].derivatives()[0], -2 * a0 * b0 / (h * h),
              1e-14);
  EXPECT_NEAR(r2.derivatives()[0].derivatives()[1],
              r2.derivatives()[1].derivatives()[0], 1e-15);
  EXPECT_NEAR(r2.derivatives()[1].derivatives()[1], 2 * a0 * b0 / (h * h),
              1e-14);
}

TEST(Autodiff, CapacityCoversEveryModelsPointAndMayerTerm) {
  const m::TiltwingModel tiltwing;
  const m::Rcam rcam;
  const m::Ehang184 ehang;
  for (const DynamicsModel* mdl :
       std::initializer_list<const DynamicsModel*>{&tiltwing, &rcam, &ehang}) {
    const int nx = mdl->num_states(), nu = mdl->num_controls();
    EXPECT_TRUE(CheckAdCapacity(nx + nu + mdl->num_parameters()))
        << mdl->name();
    EXPECT_TRUE(CheckAdCapacity(2 * nx + 1)) << mdl->name();
  }
  EXPECT_TRUE(CheckAdCapacity(kAdMaxDerivatives));
  EXPECT_FALSE(CheckAdCapacity(kAdMaxDerivatives + 1));
  EXPECT_FALSE(CheckAdCapacity(-1));
}

}  // namespace
}  // namespace vertiplan::ocp
