// The FOH discretisation of one RCAM interval by stage: model evaluation,
// model linearisation, Discretize (state + variational equations) and
// Propagate (state only), for the dynamic kernel (the baseline) and the
// fixed-size one, in the same run; medians of `repeats` batches. Then the
// accuracy of the end state and of the sensitivities against a fine RK4
// reference (4000 steps) at several substep lengths. `rcam_foh_bench
// [repeats]`.
#include <time.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <vector>

#include "solver/models/rcam.h"
#include "solver/models/rcam_trim.h"
#include "solver/transcription/foh.h"

using namespace vertiplan;
using Eigen::MatrixXd;
using Eigen::VectorXd;
using I = models::RcamIndex;

namespace {

double CpuSeconds() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) +
         1e-9 * static_cast<double>(ts.tv_nsec);
}

template <class F>
double MedianMicros(int repeats, int batch, F&& f) {
  std::vector<double> t;
  for (int r = 0; r < repeats; ++r) {
    const double c0 = CpuSeconds();
    for (int i = 0; i < batch; ++i) f();
    t.push_back(1e6 * (CpuSeconds() - c0) / batch);
  }
  std::sort(t.begin(), t.end());
  return t[t.size() / 2];
}

}  // namespace

int main(int argc, char** argv) {
  const int repeats = argc > 1 ? std::max(1, std::atoi(argv[1])) : 7;
  models::RcamParameters prm;
  prm.wind_ned_mps = Eigen::Vector3d(0.0, 5.0, 0.0);
  const models::Rcam m(prm);
  const models::RcamTrim trim = models::TrimWingsLevel(m, 100.0, 0.0);
  // A banked, rolling interval of 30 s (the base leg's typical length).
  VectorXd x = trim.x, uk = trim.u, uk1 = trim.u;
  x[I::kPn] = -20000.0;
  x[I::kPd] = -3000.0;
  x[I::kPhi] = 8.0 * M_PI / 180.0;
  x[I::kP] = 0.02;
  x[I::kV] = 1.5;
  uk[I::kAileron] = 2.0 * M_PI / 180.0;
  uk1[I::kAileron] = -3.0 * M_PI / 180.0;
  uk1[I::kElevator] -= 1.0 * M_PI / 180.0;
  uk1[I::kThrottleCmd] += 0.01;
  const double s = 30.0;
  const int substeps = 60;  // 0.5 s, the landing mission's default

  VectorXd f(13);
  MatrixXd A(13, 13), B(13, 4);
  const VectorXd p(0);
  volatile double sink = 0.0;
  const double t_eval = MedianMicros(repeats, 20000, [&] {
    m.Evaluate(x, uk, p, f);
    sink = sink + f[0];
  });
  const double t_lin = MedianMicros(repeats, 20000, [&] {
    m.Linearize(x, uk, p, f, A, B);
    sink = sink + A(3, 3);
  });
  std::printf("per call (us, median of %d):  Evaluate %.3f  Linearize %.3f\n",
              repeats, t_eval, t_lin);

  transcription::FohDiscretizer dyn(m, p, substeps, nullptr,
                                    transcription::FohStorage::kDynamic);
  transcription::FohDiscretizer fix(m, p, substeps, nullptr,
                                    transcription::FohStorage::kAuto);
  transcription::FohInterval o1, o2;
  VectorXd e1, e2;
  const double td =
      MedianMicros(repeats, 200, [&] { dyn.Discretize(x, uk, uk1, s, &o1); });
  const double tf =
      MedianMicros(repeats, 200, [&] { fix.Discretize(x, uk, uk1, s, &o2); });
  const double pd =
      MedianMicros(repeats, 200, [&] { dyn.Propagate(x, uk, uk1, s, &e1); });
  const double pf =
      MedianMicros(repeats, 200, [&] { fix.Propagate(x, uk, uk1, s, &e2); });
  const double stages = 4.0 * substeps;
  std::printf(
      "one %g-s interval, %d RK4 substeps (us):\n"
      "  Discretize  dynamic %8.1f  fixed %8.1f  ratio %.2f  (fixed: %.3f us "
      "per stage, of which Linearize %.3f)\n"
      "  Propagate   dynamic %8.1f  fixed %8.1f  ratio %.2f\n",
      s, substeps, td, tf, td / tf, tf / stages, t_lin, pd, pf, pd / pf);
  std::printf("  fixed-size kernel in use: %s; max |dynamic - fixed| %.2e\n",
              fix.fixed_size() ? "yes" : "no",
              std::max((o1.A - o2.A).cwiseAbs().maxCoeff(),
                       (o1.x_end - o2.x_end).cwiseAbs().maxCoeff()));

  // Accuracy against a fine reference.
  transcription::FohDiscretizer ref(m, p, 4000);
  transcription::FohInterval oref;
  ref.Discretize(x, uk, uk1, s, &oref);
  Eigen::VectorXd scale(13);
  scale << 20000.0, 20000.0, 2000.0, 80.0, 16.0, 40.0, 1.0, 1.0, 6.0, 0.7, 0.7,
      0.7, 0.34;
  std::printf(
      "accuracy vs 4000 RK4 steps (state error in the mission's scale units; "
      "sensitivity error relative to max |A|):\n");
  for (double h : {0.25, 0.5, 0.75, 1.0, 1.5}) {
    const int n = static_cast<int>(std::ceil(s / h));
    fix.set_substeps(n);
    transcription::FohInterval o;
    fix.Discretize(x, uk, uk1, s, &o);
    const double ex =
        (o.x_end - oref.x_end).cwiseQuotient(scale).cwiseAbs().maxCoeff();
    const double ea =
        (o.A - oref.A).cwiseAbs().maxCoeff() / oref.A.cwiseAbs().maxCoeff();
    const double eb = std::max((o.Bm - oref.Bm).cwiseAbs().maxCoeff(),
                               (o.Bp - oref.Bp).cwiseAbs().maxCoeff()) /
                      oref.Bm.cwiseAbs().maxCoeff();
    const double tn =
        MedianMicros(repeats, 50, [&] { fix.Discretize(x, uk, uk1, s, &o); });
    std::printf(
        "  step %.2f s (%3d substeps): state %.2e  A %.2e  B %.2e  time %.1f "
        "us\n",
        h, n, ex, ea, eb, tn);
  }
  return sink == 12345.0 ? 1 : 0;
}
