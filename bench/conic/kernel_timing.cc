#include "bench/conic/kernel_timing.h"

#include <time.h>

#include <algorithm>
#include <vector>

#include "solver/conic/cone_set.h"
#include "solver/conic/kkt_system.h"

namespace vertiplan::conic::bench {

namespace {

double CpuNow() {
  timespec t;
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

template <typename F>
double MedianUs(int reps, F&& f) {
  std::vector<double> t(reps);
  for (int r = 0; r < reps; ++r) {
    const double t0 = CpuNow();
    f();
    t[r] = CpuNow() - t0;
  }
  std::sort(t.begin(), t.end());
  return 1e6 * t[reps / 2];
}

}  // namespace

KernelTimes TimeKernels(const Problem& pr, int reps, bool eliminate_bounds,
                        int expansion_min_dim, bool condense_socs) {
  const int n = pr.num_variables();
  const int p = static_cast<int>(pr.A.rows());
  const int m = pr.cones.rows();
  std::vector<Eigen::Triplet<double, int>> t;
  for (int j = 0; j < n; ++j) {
    for (SparseMatrix::InnerIterator it(pr.A, j); it; ++it) {
      t.emplace_back(it.row(), j, it.value());
    }
    for (SparseMatrix::InnerIterator it(pr.G, j); it; ++it) {
      t.emplace_back(p + it.row(), j, it.value());
    }
  }
  SparseMatrix ahat(p + m, n);
  ahat.setFromTriplets(t.begin(), t.end());
  ahat.makeCompressed();
  SparseMatrix pu = pr.P.triangularView<Eigen::Upper>();
  pu.makeCompressed();
  ConeSet cones;
  cones.Init(pr.cones);
  KernelTimes out;
  KktSystem kkt, plain;
  KktSystem::Options opt;
  opt.eliminate_bounds = eliminate_bounds;
  opt.condense_socs = condense_socs;
  opt.expansion_min_dim = expansion_min_dim;
  if (!kkt.Setup(pu, ahat, p, cones, opt).empty()) return out;
  opt.refinement_steps = 0;
  if (!plain.Setup(pu, ahat, p, cones, opt).empty()) return out;
  kkt.Factor();
  plain.Factor();
  out.dim = kkt.dim();
  out.factor_nnz = kkt.factor_nnz();
  out.supernodes = kkt.factor_supernodes();
  std::vector<double> rx(n), rz(p + m), x1(n), z1(p + m), x2(n), z2(p + m);
  for (int i = 0; i < n; ++i) rx[i] = 1.0 + 0.01 * (i % 7);
  for (int i = 0; i < p + m; ++i) rz[i] = 0.5 - 0.01 * (i % 5);
  out.factor_us = MedianUs(reps, [&] { kkt.Factor(); });
  out.solve_us = MedianUs(
      reps, [&] { kkt.Solve(rx.data(), rz.data(), x1.data(), z1.data()); });
  out.refinements = kkt.Refinements();
  double err[2], norms[2];
  out.solve2_us = MedianUs(reps, [&] {
    kkt.Solve2(rx.data(), rz.data(), x1.data(), z1.data(), rx.data(), rz.data(),
               x2.data(), z2.data(), err, norms);
  });
  out.solve_norefine_us = MedianUs(
      reps, [&] { plain.Solve(rx.data(), rz.data(), x1.data(), z1.data()); });
  return out;
}

}  // namespace vertiplan::conic::bench
