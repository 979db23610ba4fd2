#include "solver/conic/equilibration.h"

#include <algorithm>
#include <cmath>

namespace vertiplan::conic {

namespace {

double InvSqrtOrOne(double norm) {
  return norm > 1e-30 ? 1.0 / std::sqrt(norm) : 1.0;
}

}  // namespace

Scaling IdentityScaling(int n, int rows) {
  Scaling sc;
  sc.d = Eigen::VectorXd::Ones(n);
  sc.e = Eigen::VectorXd::Ones(rows);
  sc.c = 1.0;
  return sc;
}

void ScaleMatrices(const Scaling& sc, const SparseMatrix& P,
                   const SparseMatrix& A, SparseMatrix* P_out,
                   SparseMatrix* A_out) {
  for (int j = 0; j < P.outerSize(); ++j) {
    for (int k = P.outerIndexPtr()[j]; k < P.outerIndexPtr()[j + 1]; ++k) {
      const int i = P.innerIndexPtr()[k];
      P_out->valuePtr()[k] = sc.c * sc.d[i] * sc.d[j] * P.valuePtr()[k];
    }
  }
  for (int j = 0; j < A.outerSize(); ++j) {
    for (int k = A.outerIndexPtr()[j]; k < A.outerIndexPtr()[j + 1]; ++k) {
      const int i = A.innerIndexPtr()[k];
      A_out->valuePtr()[k] = sc.e[i] * sc.d[j] * A.valuePtr()[k];
    }
  }
}

Scaling ComputeRuiz(const SparseMatrix& P, const SparseMatrix& A,
                    const Eigen::VectorXd& q, int p, const ConeSet& cones,
                    int iterations, double min_scale, double max_scale) {
  const int n = static_cast<int>(A.cols());
  const int rows = static_cast<int>(A.rows());
  Scaling sc = IdentityScaling(n, rows);
  SparseMatrix Ps = P, As = A;
  Eigen::VectorXd dn(n), en(rows);
  for (int it = 0; it < iterations; ++it) {
    dn.setZero();
    en.setZero();
    for (int j = 0; j < Ps.outerSize(); ++j) {
      for (int k = Ps.outerIndexPtr()[j]; k < Ps.outerIndexPtr()[j + 1]; ++k) {
        const int i = Ps.innerIndexPtr()[k];
        const double v = std::abs(Ps.valuePtr()[k]);
        dn[j] = std::max(dn[j], v);
        dn[i] = std::max(dn[i], v);
      }
    }
    for (int j = 0; j < As.outerSize(); ++j) {
      for (int k = As.outerIndexPtr()[j]; k < As.outerIndexPtr()[j + 1]; ++k) {
        const int i = As.innerIndexPtr()[k];
        const double v = std::abs(As.valuePtr()[k]);
        dn[j] = std::max(dn[j], v);
        en[i] = std::max(en[i], v);
      }
    }
    for (int j = 0; j < n; ++j) {
      const double f = InvSqrtOrOne(dn[j]);
      sc.d[j] = std::clamp(sc.d[j] * f, min_scale, max_scale);
    }
    for (int i = 0; i < rows; ++i) {
      const double f = InvSqrtOrOne(en[i]);
      sc.e[i] = std::clamp(sc.e[i] * f, min_scale, max_scale);
    }
    // An SOC must be scaled by one scalar to stay a cone.
    for (int c = 0; c < cones.num_soc(); ++c) {
      const int off = p + cones.soc_offset(c);
      const int k = cones.soc_dim(c);
      const double mean = sc.e.segment(off, k).mean();
      sc.e.segment(off, k).setConstant(mean);
    }
    const double c_save = sc.c;
    sc.c = 1.0;
    ScaleMatrices(sc, P, A, &Ps, &As);
    sc.c = c_save;
  }
  // Cost scaling: bring the larger of the mean column norm of P and ||q||
  // to about one.
  double pnorm = 0.0;
  if (n > 0) {
    dn.setZero();
    for (int j = 0; j < Ps.outerSize(); ++j) {
      for (int k = Ps.outerIndexPtr()[j]; k < Ps.outerIndexPtr()[j + 1]; ++k) {
        const int i = Ps.innerIndexPtr()[k];
        const double v = std::abs(Ps.valuePtr()[k]);
        dn[j] = std::max(dn[j], v);
        dn[i] = std::max(dn[i], v);
      }
    }
    pnorm = dn.mean();
  }
  const double qnorm = n > 0 ? (sc.d.array() * q.array()).abs().maxCoeff() : 0;
  const double scale = std::max(pnorm, qnorm);
  sc.c = scale > 1e-30 ? std::clamp(1.0 / scale, min_scale, max_scale) : 1.0;
  return sc;
}

}  // namespace vertiplan::conic
