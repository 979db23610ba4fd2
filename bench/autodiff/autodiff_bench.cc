// Cost of one exact Jacobian (Ad1) and one exact Hessian (Ad2, nested) of the
// 19-state tilt-wing model at one collocation point (26 inputs: 19 states and
// 7 controls), as the NLP evaluates them at every point of every Ipopt
// iteration. Two scalar types in the same run:
//   dynamic  Eigen::AutoDiffScalar<VectorXd> (heap-allocated derivative
//            vectors: the baseline, the ocp::Ad1/Ad2 of before)
//   ocp      ocp::Ad1 / ocp::Ad2 (solver/ocp/autodiff.h)
// and the Hessian the NLP now uses (Collocation::kDifferencedGradient):
// forward differences of 26 ocp::Ad1 gradients of sum_k lambda_k f_k, and
// the exact one by forward-over-reverse on the tape (ocp::Rev).
// Every evaluation uses a fresh input (the model remembers the loads of its
// last input: repeating one would time the cache).
// Times are medians over --samples samples of --reps evaluations each, per
// evaluation; heap allocations are counted over one evaluation (this binary
// interposes malloc to count them).
//
//   build/test/bench/autodiff/autodiff_bench [--samples 15] [--reps 200]

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <vector>

#include "solver/models/tiltwing.h"
#include "solver/models/tiltwing_trim.h"
#include "solver/ocp/autodiff.h"
#include "solver/ocp/reverse_ad.h"

namespace {

std::atomic<long> g_allocations{0};

}  // namespace

// Counting malloc for the whole binary (bench only; glibc): Eigen's heap
// storage goes through malloc, operator new through it as well.
extern "C" void* __libc_malloc(std::size_t n);
extern "C" void* malloc(std::size_t n) {
  g_allocations.fetch_add(1, std::memory_order_relaxed);
  return __libc_malloc(n);
}

namespace {

using vertiplan::models::TiltwingModel;
using DynAd1 = Eigen::AutoDiffScalar<Eigen::VectorXd>;
using DynAd2 = Eigen::AutoDiffScalar<Eigen::Matrix<DynAd1, Eigen::Dynamic, 1>>;

constexpr int kNx = vertiplan::models::kNumTiltwingStates;
constexpr int kNu = vertiplan::models::kNumActuators;
constexpr int kN = kNx + kNu;

template <class S>
using Vec = Eigen::Matrix<S, Eigen::Dynamic, 1>;

// Inputs, outputs and the result matrices, allocated once per scalar type.
template <class S1>
struct JacobianWork {
  Vec<S1> x{kNx}, u{kNu}, p{0}, f{kNx};
  Eigen::MatrixXd jac = Eigen::MatrixXd::Zero(kNx, kN);
};

// Alternates the last control by 1e-12 so that no two consecutive
// evaluations share an input.
// (A static buffer: the allocation counts are the derivatives' own.)
const Eigen::VectorXd& Fresh(const Eigen::VectorXd& z) {
  static int flip = 0;
  static Eigen::VectorXd y(kN);
  y = z;
  y[kN - 1] += (++flip % 2) * 1e-12;
  return y;
}

template <class S1>
void Jacobian(const TiltwingModel& model, const Eigen::VectorXd& z_in,
              JacobianWork<S1>& w) {
  const Eigen::VectorXd& z = Fresh(z_in);
  for (int i = 0; i < kNx; ++i) w.x[i] = S1(z[i], kN, i);
  for (int i = 0; i < kNu; ++i) w.u[i] = S1(z[kNx + i], kN, kNx + i);
  model.Dynamics<S1>(w.x, w.u, w.p, w.f);
  for (int r = 0; r < kNx; ++r) {
    const auto& d = w.f[r].derivatives();
    for (int c = 0; c < d.size(); ++c) w.jac(r, c) = d[c];
  }
}

template <class S2>
struct HessianWork {
  Vec<S2> x{kNx}, u{kNu}, p{0}, f{kNx};
  Eigen::MatrixXd hess = Eigen::MatrixXd::Zero(kN, kN);  // sum_k lambda_k H_k
  Eigen::VectorXd lambda = Eigen::VectorXd::LinSpaced(kNx, 0.5, 1.5);
};

template <class S2>
void SeedAd2(double value, int index, S2* s) {
  using S1 = typename S2::Scalar;
  s->value() = S1(value, kN, index);
  s->derivatives().resize(kN);
  for (int b = 0; b < kN; ++b) {
    s->derivatives()[b].value() = b == index ? 1.0 : 0.0;
    s->derivatives()[b].derivatives().setZero(kN);
  }
}

template <class S2>
void Hessian(const TiltwingModel& model, const Eigen::VectorXd& z_in,
             HessianWork<S2>& w) {
  const Eigen::VectorXd& z = Fresh(z_in);
  for (int i = 0; i < kNx; ++i) SeedAd2(z[i], i, &w.x[i]);
  for (int i = 0; i < kNu; ++i) SeedAd2(z[kNx + i], kNx + i, &w.u[i]);
  model.Dynamics<S2>(w.x, w.u, w.p, w.f);
  w.hess.setZero();
  for (int k = 0; k < kNx; ++k) {
    const auto& outer = w.f[k].derivatives();
    for (int a = 0; a < outer.size(); ++a) {
      const auto& inner = outer[a].derivatives();
      for (int b = 0; b < inner.size(); ++b) {
        w.hess(a, b) += w.lambda[k] * inner[b];
      }
    }
  }
}

// sum_k lambda_k H_k by forward differences of Ad1 gradients (as the NLP).
struct DifferencedWork {
  JacobianWork<vertiplan::ocp::Ad1> base, step;
  Eigen::MatrixXd hess = Eigen::MatrixXd::Zero(kN, kN);
  Eigen::VectorXd lambda = Eigen::VectorXd::LinSpaced(kNx, 0.5, 1.5);
};

void DifferencedHessian(const TiltwingModel& model, const Eigen::VectorXd& z,
                        DifferencedWork& w) {
  Jacobian(model, z, w.base);
  const Eigen::VectorXd g0 = w.base.jac.transpose() * w.lambda;
  for (int a = 0; a < kN; ++a) {
    Eigen::VectorXd za = z;
    const double h = 1.5e-8 * std::max(1.0, std::abs(z[a]));
    za[a] += h;
    Jacobian(model, za, w.step);
    w.hess.col(a) = (w.step.jac.transpose() * w.lambda - g0) / (za[a] - z[a]);
  }
  w.hess = 0.5 * (w.hess + w.hess.transpose()).eval();
}

// The same by forward-over-reverse on the tape (exact; what the take-off
// NLP uses with reverse_mode_hessian): one recording, one backward sweep,
// one tangent sweep per four columns.
struct ReverseWork {
  vertiplan::ocp::RevTape tape;
  vertiplan::ocp::RevVector x{kNx}, u{kNu}, p{0}, f{kNx};
  Eigen::MatrixXd hess = Eigen::MatrixXd::Zero(kN, kN);
  Eigen::VectorXd lambda = Eigen::VectorXd::LinSpaced(kNx, 0.5, 1.5);
};

void ReverseHessian(const TiltwingModel& model, const Eigen::VectorXd& z_in,
                    ReverseWork& w) {
  const Eigen::VectorXd& z = Fresh(z_in);
  w.tape.Begin();
  for (int i = 0; i < kNx; ++i) w.x[i] = w.tape.Variable(z[i]);
  for (int i = 0; i < kNu; ++i) w.u[i] = w.tape.Variable(z[kNx + i]);
  model.EvaluateReverse(w.x, w.u, w.p, w.f);
  w.tape.End();
  w.tape.ClearAdjoints();
  for (int k = 0; k < kNx; ++k) w.tape.AddSeed(w.f[k], w.lambda[k]);
  w.tape.Sweep();
  const int first_op = w.u[kNu - 1].i + 1;
  auto node = [&](int c) { return c < kNx ? w.x[c].i : w.u[c - kNx].i; };
  constexpr int kLanes = vertiplan::ocp::RevTape::kLanes;
  for (int c0 = 0; c0 < kN; c0 += kLanes) {
    const int lanes = std::min(kLanes, kN - c0);
    w.tape.ClearTangents();
    for (int l = 0; l < lanes; ++l) w.tape.SetTangent(node(c0 + l), l, 1.0);
    w.tape.TangentSweep(first_op);
    for (int l = 0; l < lanes; ++l) {
      for (int b = 0; b < kN; ++b)
        w.hess(b, c0 + l) = w.tape.second(node(b), l);
    }
  }
}

double Median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

struct Timing {
  double median_us = 0.0;
  long allocations = 0;
};

template <class Fn>
Timing Measure(Fn&& fn, int samples, int reps) {
  fn();  // warm-up
  Timing t;
  const long a0 = g_allocations.load();
  fn();
  t.allocations = g_allocations.load() - a0;
  std::vector<double> us;
  for (int s = 0; s < samples; ++s) {
    const auto t0 = std::chrono::steady_clock::now();
    for (int r = 0; r < reps; ++r) fn();
    const auto t1 = std::chrono::steady_clock::now();
    us.push_back(std::chrono::duration<double, std::micro>(t1 - t0).count() /
                 reps);
  }
  t.median_us = Median(us);
  return t;
}

}  // namespace

int main(int argc, char** argv) {
  int samples = 15, reps = 200;
  for (int i = 1; i + 1 < argc; i += 2) {
    if (!std::strcmp(argv[i], "--samples")) samples = std::atoi(argv[i + 1]);
    if (!std::strcmp(argv[i], "--reps")) reps = std::atoi(argv[i + 1]);
  }
  samples = std::max(samples, 1);
  reps = std::max(reps, 1);
  const TiltwingModel model;
  // A transition point (30 m/s, thrust-borne trim, small rates and
  // attitude) so that no branch of the loads is trivially zero.
  const auto trim = vertiplan::models::TrimTiltwing(
      model, 30.0, vertiplan::models::TrimMode::kDifferentialThrust,
      {0.7, 200.0, 190.0});
  Eigen::VectorXd z(kN);
  z.head(kNx) = vertiplan::models::TrimState(30.0, 0.05, trim.actuators);
  z.segment<6>(vertiplan::models::kP - 3) +=
      Eigen::VectorXd::LinSpaced(6, 0.1, 0.6);
  z.tail(kNu) = Eigen::VectorXd::LinSpaced(kNu, -1.0, 1.0);

  JacobianWork<DynAd1> jd;
  JacobianWork<vertiplan::ocp::Ad1> jo;
  HessianWork<DynAd2> hd;
  HessianWork<vertiplan::ocp::Ad2> ho;
  const Timing tjd = Measure([&] { Jacobian(model, z, jd); }, samples, reps);
  const Timing tjo = Measure([&] { Jacobian(model, z, jo); }, samples, reps);
  const int hreps = std::max(1, reps / 20);
  const Timing thd = Measure([&] { Hessian(model, z, hd); }, samples, hreps);
  const Timing tho = Measure([&] { Hessian(model, z, ho); }, samples, hreps);
  DifferencedWork hf;
  const Timing thf =
      Measure([&] { DifferencedHessian(model, z, hf); }, samples, hreps);
  const double hfrel =
      (hf.hess - ho.hess).norm() / std::max(1e-300, ho.hess.norm());
  ReverseWork hr;
  const Timing thr =
      Measure([&] { ReverseHessian(model, z, hr); }, samples, hreps);
  const double hrrel =
      (hr.hess - ho.hess).norm() / std::max(1e-300, ho.hess.norm());
  // Same numbers from both scalar types (the bench checks its own work).
  const double djac = (jd.jac - jo.jac).cwiseAbs().maxCoeff();
  const double dhess = (hd.hess - ho.hess).cwiseAbs().maxCoeff();

  std::printf("tiltwing model, %d inputs, medians of %d samples\n", kN,
              samples);
  std::printf("%-10s %-8s %12s %12s %8s\n", "eval", "scalar", "us/eval",
              "allocs/eval", "ratio");
  std::printf("%-10s %-8s %12.2f %12ld %8.2f\n", "jacobian", "dynamic",
              tjd.median_us, tjd.allocations, 1.0);
  std::printf("%-10s %-8s %12.2f %12ld %8.2f\n", "jacobian", "ocp",
              tjo.median_us, tjo.allocations, tjo.median_us / tjd.median_us);
  std::printf("%-10s %-8s %12.2f %12ld %8.2f\n", "hessian", "dynamic",
              thd.median_us, thd.allocations, 1.0);
  std::printf("%-10s %-8s %12.2f %12ld %8.2f\n", "hessian", "ocp",
              tho.median_us, tho.allocations, tho.median_us / thd.median_us);
  std::printf("%-10s %-8s %12.2f %12ld %8.2f\n", "hessian", "differ.",
              thf.median_us, thf.allocations, thf.median_us / thd.median_us);
  std::printf("%-10s %-8s %12.2f %12ld %8.2f\n", "hessian", "reverse",
              thr.median_us, thr.allocations, thr.median_us / thd.median_us);
  std::printf("max |difference|: jacobian %.3g, hessian %.3g\n", djac, dhess);
  std::printf(
      "differenced hessian: relative Frobenius error %.3g, %.1fx faster"
      " than ocp Ad2\n",
      hfrel, tho.median_us / thf.median_us);
  std::printf(
      "reverse hessian: relative Frobenius error %.3g, %.1fx faster than the"
      " differenced one\n",
      hrrel, thf.median_us / thr.median_us);
  return djac == 0.0 && dhess == 0.0 && hfrel < 1e-5 && hrrel < 1e-12 ? 0 : 1;
}
