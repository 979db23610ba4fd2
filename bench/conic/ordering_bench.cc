// Does a shallower elimination tree make the LDL' kernels faster? The KKT
// pattern of an OCP-shaped SOCP (bench/conic/ocp_problems.cc; each SOC as a
// dense block), ordered by AMD and by METIS nested dissection (both through
// CHOLMOD), factorised and solved by our SparseLdl; medians of --reps.
// Run: build/test/bench/conic/conic_ordering_bench [N nx nu] [--reps R]
#include <cholmod.h>

#include <Eigen/SparseCore>
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

#include "bench/conic/ocp_problems.h"
#include "solver/conic/sparse_ldl.h"

namespace {

using vertiplan::conic::SparseLdl;
using SpM = Eigen::SparseMatrix<double, Eigen::ColMajor, int>;

struct Figures {
  long l_nnz = 0;
  int depth = 0;
  double factor_us = 0, solve_us = 0, solve2_us = 0;
};

double Median(std::vector<double> v) {
  std::nth_element(v.begin(), v.begin() + v.size() / 2, v.end());
  return v[v.size() / 2];
}

// perm: new position -> old index.
Figures Measure(const SpM& k, const std::vector<int>& perm,
                const std::vector<signed char>& sign, int reps) {
  const int n = static_cast<int>(k.rows());
  std::vector<int> inv(n);
  for (int i = 0; i < n; ++i) inv[perm[i]] = i;
  std::vector<Eigen::Triplet<double>> t;
  for (int j = 0; j < n; ++j) {
    for (SpM::InnerIterator it(k, j); it; ++it) {
      const int a = inv[it.row()], b = inv[j];
      if (a <= b) t.emplace_back(a, b, it.value());
    }
  }
  SpM u(n, n);
  u.setFromTriplets(t.begin(), t.end());
  u.makeCompressed();
  std::vector<signed char> sg(n);
  for (int i = 0; i < n; ++i) sg[i] = sign[perm[i]];
  SparseLdl ldl;
  Figures f;
  if (!ldl.Analyze(n, u.outerIndexPtr(), u.innerIndexPtr())) return f;
  f.l_nnz = ldl.factor_nnz();
  // Elimination tree depth (the longest dependency chain of the sweeps).
  std::vector<int> parent(n, -1), ancestor(n, -1), depth(n, 1);
  for (int c = 0; c < n; ++c) {
    for (int p = u.outerIndexPtr()[c]; p < u.outerIndexPtr()[c + 1]; ++p) {
      for (int i = u.innerIndexPtr()[p]; i != -1 && i < c;) {
        const int next = ancestor[i];
        ancestor[i] = c;
        if (next == -1) parent[i] = c;
        i = next;
      }
    }
  }
  for (int i = n - 1; i >= 0; --i) {
    if (parent[i] != -1) depth[i] = depth[parent[i]] + 1;
    f.depth = std::max(f.depth, depth[i]);
  }
  std::vector<double> x(n), y(n), tf, ts, ts2;
  using Clock = std::chrono::steady_clock;
  auto us = [](Clock::time_point a, Clock::time_point b) {
    return std::chrono::duration<double, std::micro>(b - a).count();
  };
  for (int r = 0; r < reps; ++r) {
    const auto t0 = Clock::now();
    ldl.Factor(u.valuePtr(), sg.data(), 1e-13, 1e-7);
    const auto t1 = Clock::now();
    for (int i = 0; i < n; ++i) x[i] = 1.0 + i % 7;
    const auto t2 = Clock::now();
    ldl.Solve(x.data());
    const auto t3 = Clock::now();
    for (int i = 0; i < n; ++i) {
      x[i] = 1.0 + i % 7;
      y[i] = 2.0 - i % 5;
    }
    const auto t4 = Clock::now();
    ldl.Solve2(x.data(), y.data());
    const auto t5 = Clock::now();
    tf.push_back(us(t0, t1));
    ts.push_back(us(t2, t3));
    ts2.push_back(us(t4, t5));
  }
  f.factor_us = Median(tf);
  f.solve_us = Median(ts);
  f.solve2_us = Median(ts2);
  return f;
}

}  // namespace

int main(int argc, char** argv) {
  vertiplan::conic::bench::OcpSpec spec;
  spec.nodes = 100;
  spec.nx = 4;
  spec.nu = 3;
  spec.seed = 1;
  int reps = 2001;
  std::vector<int> pos;
  for (int a = 1; a < argc; ++a) {
    if (std::strcmp(argv[a], "--reps") == 0 && a + 1 < argc) {
      reps = std::max(1, std::atoi(argv[++a]));
    } else {
      pos.push_back(std::atoi(argv[a]));
    }
  }
  if (pos.size() == 3) {
    spec.nodes = pos[0];
    spec.nx = pos[1];
    spec.nu = pos[2];
  } else if (!pos.empty()) {
    std::fprintf(stderr, "usage: conic_ordering_bench [N nx nu] [--reps R]\n");
    return 2;
  }
  const auto pr = vertiplan::conic::bench::MakeOcpSocp(spec);
  const int n = static_cast<int>(pr.P.rows()),
            p = static_cast<int>(pr.A.rows());
  const int dim = n + p + static_cast<int>(pr.G.rows());
  // Quasi-definite values: P + I, A', G' in the off-diagonal blocks, -1e-7
  // on the equality rows, -1 on the orthant, a dense negative definite block
  // per SOC (its W'W).
  std::vector<Eigen::Triplet<double>> t;
  for (int j = 0; j < n; ++j) t.emplace_back(j, j, 1.0);
  for (int j = 0; j < n; ++j) {
    for (SpM::InnerIterator it(pr.P, j); it; ++it) {
      if (it.row() != j) t.emplace_back(it.row(), j, it.value());
    }
    for (SpM::InnerIterator it(pr.A, j); it; ++it) {
      t.emplace_back(n + it.row(), j, it.value());
      t.emplace_back(j, n + it.row(), it.value());
    }
    for (SpM::InnerIterator it(pr.G, j); it; ++it) {
      t.emplace_back(n + p + it.row(), j, it.value());
      t.emplace_back(j, n + p + it.row(), it.value());
    }
  }
  for (int i = 0; i < p; ++i) t.emplace_back(n + i, n + i, -1e-7);
  int off = n + p;
  for (int i = 0; i < pr.cones.nonnegative; ++i, ++off) {
    t.emplace_back(off, off, -1.0);
  }
  for (int k : pr.cones.soc) {
    for (int a = 0; a < k; ++a) {
      for (int b = 0; b < k; ++b) {
        t.emplace_back(off + a, off + b, a == b ? -2.0 : -0.1);
      }
    }
    off += k;
  }
  SpM kkt(dim, dim);
  kkt.setFromTriplets(t.begin(), t.end());
  kkt.makeCompressed();
  std::vector<signed char> sign(dim, -1);
  std::fill(sign.begin(), sign.begin() + n, 1);

  cholmod_common c;
  cholmod_start(&c);
  cholmod_sparse* a = cholmod_allocate_sparse(dim, dim, kkt.nonZeros(), 1, 1, 1,
                                              CHOLMOD_PATTERN, &c);
  std::copy(kkt.outerIndexPtr(), kkt.outerIndexPtr() + dim + 1,
            static_cast<int*>(a->p));
  std::copy(kkt.innerIndexPtr(), kkt.innerIndexPtr() + kkt.nonZeros(),
            static_cast<int*>(a->i));
  std::printf("ocp N=%d nx=%d nu=%d: KKT dim %d, nnz %ld, %d reps\n",
              spec.nodes, spec.nx, spec.nu, dim,
              static_cast<long>(kkt.nonZeros()), reps);
  std::printf(
      "| ordering | L nnz | tree depth | factor [us] | solve [us] | 2 fused "
      "solves [us] |\n");
  std::printf("|---|---|---|---|---|---|\n");
  std::vector<int> perm(dim);
  int rc = 0;
  const struct {
    const char* name;
    bool metis;
  } orderings[] = {{"AMD (CHOLMOD)", false}, {"METIS nested dissection", true}};
  for (const auto& o : orderings) {
    const int ok = o.metis ? cholmod_metis(a, nullptr, 0, 1, perm.data(), &c)
                           : cholmod_amd(a, nullptr, 0, perm.data(), &c);
    if (!ok) {
      std::printf("| %s | failed (CHOLMOD status %d) | | | | |\n", o.name,
                  c.status);
      rc = 1;
      continue;
    }
    const Figures f = Measure(kkt, perm, sign, reps);
    std::printf("| %s | %ld | %d | %.2f | %.2f | %.2f |\n", o.name, f.l_nnz,
                f.depth, f.factor_us, f.solve_us, f.solve2_us);
  }
  cholmod_free_sparse(&a, &c);
  cholmod_finish(&c);
  return rc;
}
