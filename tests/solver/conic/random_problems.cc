#include "tests/solver/conic/random_problems.h"

#include <cmath>
#include <random>

namespace vertiplan::conic::testing {

namespace {

using Vec = Eigen::VectorXd;
using Triplets = std::vector<Eigen::Triplet<double, int>>;

SparseMatrix RandomSparse(int rows, int cols, double density,
                          std::mt19937& rng) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::normal_distribution<double> g(0.0, 1.0);
  Triplets t;
  for (int i = 0; i < rows; ++i) {
    // At least one entry per row.
    t.emplace_back(i, static_cast<int>(u(rng) * cols) % cols, g(rng));
    for (int j = 0; j < cols; ++j) {
      if (u(rng) < density) t.emplace_back(i, j, g(rng));
    }
  }
  SparseMatrix m(rows, cols);
  m.setFromTriplets(t.begin(), t.end());
  m.makeCompressed();
  return m;
}

Cones MakeCones(const RandomSpec& spec) {
  Cones c;
  c.nonnegative = spec.nonnegative;
  c.soc = spec.soc;
  return c;
}

// Random strictly interior point of K.
Vec InteriorPoint(const Cones& cones, std::mt19937& rng) {
  std::uniform_real_distribution<double> u(0.1, 2.0);
  std::normal_distribution<double> g(0.0, 1.0);
  Vec x(cones.rows());
  for (int i = 0; i < cones.nonnegative; ++i) x[i] = u(rng);
  int off = cones.nonnegative;
  for (int k : cones.soc) {
    double nrm = 0.0;
    for (int i = 1; i < k; ++i) {
      x[off + i] = g(rng);
      nrm += x[off + i] * x[off + i];
    }
    x[off] = std::sqrt(nrm) + u(rng);
    off += k;
  }
  return x;
}

SparseMatrix UpperPsd(int n, double density, std::mt19937& rng,
                      const Vec* null_dir) {
  if (density <= 0.0) return SparseMatrix(n, n);
  SparseMatrix B = RandomSparse(n / 2 + 1, n, density, rng);
  Eigen::MatrixXd Bd(B);
  if (null_dir) {
    const Vec d = *null_dir / null_dir->norm();
    Bd -= (Bd * d) * d.transpose();
  }
  Eigen::MatrixXd Pd = Bd.transpose() * Bd;
  SparseMatrix P = Pd.sparseView(1e-300, 1.0);
  SparseMatrix up = P.triangularView<Eigen::Upper>();
  up.makeCompressed();
  return up;
}

}  // namespace

SparseMatrix SymmetricLocal(const SparseMatrix& up);

Constructed RandomFeasible(const RandomSpec& spec, bool degenerate) {
  std::mt19937 rng(spec.seed);
  std::normal_distribution<double> g(0.0, 1.0);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  Constructed c;
  Problem& pr = c.problem;
  pr.cones = MakeCones(spec);
  const int n = spec.n, m = pr.cones.rows();
  int p = spec.p;
  pr.P = UpperPsd(n, spec.p_density, rng, nullptr);
  pr.A = RandomSparse(p, n, spec.density, rng);
  pr.G = RandomSparse(m, n, spec.density, rng);
  Vec x = Vec::NullaryExpr(n, [&]() { return g(rng); });
  Vec y = Vec::NullaryExpr(p, [&]() { return g(rng); });
  // Complementary s, z: orthant entries with one of them zero; each SOC
  // either s = 0, z = 0, or both on the boundary with s o z = 0.
  Vec s = Vec::Zero(m), z = Vec::Zero(m);
  for (int i = 0; i < pr.cones.nonnegative; ++i) {
    const double r = u(rng);
    if (degenerate && r < 0.25) continue;  // both zero
    if (r < 0.6) {
      z[i] = 0.5 + u(rng);
    } else {
      s[i] = 0.5 + u(rng);
    }
  }
  int off = pr.cones.nonnegative;
  for (int k : pr.cones.soc) {
    const double r = u(rng);
    Vec w = Vec::NullaryExpr(k - 1, [&]() { return g(rng); });
    w /= w.norm();
    const double a = 0.5 + u(rng), b = 0.5 + u(rng);
    if (degenerate && r < 0.25) {
      // both zero
    } else if (r < 0.4 && !spec.avoid_apex) {
      z[off] = a;  // s = 0, z interior
      z.segment(off + 1, k - 1) = 0.3 * a * w;
    } else if (r < 0.7) {
      s[off] = a;
      s.segment(off + 1, k - 1) = 0.3 * a * w;
    } else {
      // Both on the boundary, opposite rays: s = a (1, w), z = b (1, -w).
      s[off] = a;
      s.segment(off + 1, k - 1) = a * w;
      z[off] = b;
      z.segment(off + 1, k - 1) = -b * w;
    }
    off += k;
  }
  if (degenerate && p > 0) {
    // Duplicate the first equality row (scaled by 2) with a zero multiplier.
    SparseMatrix A2(p + 1, n);
    Triplets t;
    for (int j = 0; j < n; ++j) {
      for (SparseMatrix::InnerIterator it(pr.A, j); it; ++it) {
        t.emplace_back(it.row(), j, it.value());
        if (it.row() == 0) t.emplace_back(p, j, 2.0 * it.value());
      }
    }
    A2.setFromTriplets(t.begin(), t.end());
    A2.makeCompressed();
    pr.A = A2;
    Vec y2 = Vec::Zero(p + 1);
    y2.head(p) = y;
    y = y2;
    ++p;
  }
  SparseMatrix Pfull = SymmetricLocal(pr.P);
  pr.q = -(Pfull * x + pr.A.transpose() * y + pr.G.transpose() * z);
  pr.b = pr.A * x;
  pr.h = pr.G * x + s;
  c.optimum.x = x;
  c.optimum.y = y;
  c.optimum.z = z;
  c.optimum.s = s;
  c.objective = 0.5 * x.dot(Pfull * x) + pr.q.dot(x);
  return c;
}

SparseMatrix SymmetricLocal(const SparseMatrix& up) {
  SparseMatrix lo = up.transpose();
  SparseMatrix full = up + lo;
  for (int j = 0; j < full.cols(); ++j) {
    const double d = up.coeff(j, j);
    if (d != 0.0) full.coeffRef(j, j) -= d;
  }
  return full;
}

Problem RandomPrimalInfeasible(const RandomSpec& spec) {
  std::mt19937 rng(spec.seed + 1000);
  std::normal_distribution<double> g(0.0, 1.0);
  Problem pr;
  Cones cones = MakeCones(spec);
  const int n = spec.n, p = spec.p;
  // One extra orthant row carries the contradiction.
  pr.cones = cones;
  pr.cones.nonnegative += 1;
  const int m = pr.cones.rows();
  pr.P = UpperPsd(n, spec.p_density, rng, nullptr);
  pr.A = RandomSparse(p, n, spec.density, rng);
  SparseMatrix Gold = RandomSparse(m - 1, n, spec.density, rng);
  Vec y = Vec::NullaryExpr(p, [&]() { return g(rng); });
  Vec zold = InteriorPoint(cones, rng);
  const Vec r = pr.A.transpose() * y + Gold.transpose() * zold;
  // New first row g = -r with multiplier 1: A'y + G'z = 0.
  Triplets t;
  for (int j = 0; j < n; ++j) {
    if (r[j] != 0.0) t.emplace_back(0, j, -r[j]);
    for (SparseMatrix::InnerIterator it(Gold, j); it; ++it) {
      t.emplace_back(it.row() + 1, j, it.value());
    }
  }
  pr.G.resize(m, n);
  pr.G.setFromTriplets(t.begin(), t.end());
  pr.G.makeCompressed();
  pr.q = Vec::NullaryExpr(n, [&]() { return g(rng); });
  pr.b = Vec::NullaryExpr(p, [&]() { return g(rng); });
  pr.h = Vec::NullaryExpr(m, [&]() { return g(rng); });
  // Make b'y + h'z = -1 through the new row's right-hand side.
  const double rest = pr.b.dot(y) + pr.h.tail(m - 1).dot(zold);
  pr.h[0] = -1.0 - rest;
  return pr;
}

Problem RandomDualInfeasible(const RandomSpec& spec) {
  std::mt19937 rng(spec.seed + 2000);
  std::normal_distribution<double> g(0.0, 1.0);
  Problem pr;
  pr.cones = MakeCones(spec);
  const int n = spec.n, p = spec.p, m = pr.cones.rows();
  Vec d = Vec::NullaryExpr(n, [&]() { return g(rng); });
  d /= d.norm();
  pr.P = UpperPsd(n, spec.p_density, rng, &d);
  Eigen::MatrixXd A = Eigen::MatrixXd(RandomSparse(p, n, 1.0, rng));
  A -= (A * d) * d.transpose();
  pr.A = A.sparseView(1e-300, 1.0);
  // G d = -k with k interior to K.
  Eigen::MatrixXd G = Eigen::MatrixXd(RandomSparse(m, n, 1.0, rng));
  const Vec k = InteriorPoint(pr.cones, rng);
  G -= (G * d + k) * d.transpose();
  pr.G = G.sparseView(1e-300, 1.0);
  pr.q = Vec::NullaryExpr(n, [&]() { return g(rng); });
  pr.q -= (pr.q.dot(d) + 1.0) * d;
  const Vec x0 = Vec::NullaryExpr(n, [&]() { return g(rng); });
  pr.b = pr.A * x0;
  pr.h = pr.G * x0 + InteriorPoint(pr.cones, rng);
  return pr;
}

Constructed BadlyScaled(const Constructed& c, double decades, uint32_t seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-decades, decades);
  const Problem& pr = c.problem;
  const int n = pr.num_variables();
  Vec D = Vec::NullaryExpr(n, [&]() { return std::pow(10.0, u(rng)); });
  Vec Ra = Vec::NullaryExpr(pr.A.rows(), [&]() { return std::pow(10.0, u(rng)); });
  Vec Rg(pr.G.rows());
  for (int i = 0; i < pr.cones.nonnegative; ++i) Rg[i] = std::pow(10.0, u(rng));
  int off = pr.cones.nonnegative;
  for (int k : pr.cones.soc) {
    Rg.segment(off, k).setConstant(std::pow(10.0, u(rng)));
    off += k;
  }
  Constructed out = c;
  Problem& q = out.problem;
  q.P = D.asDiagonal() * pr.P * D.asDiagonal();
  q.q = D.cwiseProduct(pr.q);
  q.A = Ra.asDiagonal() * pr.A * D.asDiagonal();
  q.b = Ra.cwiseProduct(pr.b);
  q.G = Rg.asDiagonal() * pr.G * D.asDiagonal();
  q.h = Rg.cwiseProduct(pr.h);
  out.optimum.x = c.optimum.x.cwiseQuotient(D);
  out.optimum.s = Rg.cwiseProduct(c.optimum.s);
  out.optimum.y = c.optimum.y.cwiseQuotient(Ra);
  out.optimum.z = c.optimum.z.cwiseQuotient(Rg);
  return out;
}

}  // namespace vertiplan::conic::testing
