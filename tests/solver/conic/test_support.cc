#include "tests/solver/conic/test_support.h"

#include <algorithm>
#include <cmath>
#include <sstream>

namespace vertiplan::conic::testing {

double ConeViolation(const Cones& cones, const Eigen::VectorXd& x) {
  double v = 0.0;
  for (int i = 0; i < cones.nonnegative; ++i) v = std::max(v, -x[i]);
  int off = cones.nonnegative;
  for (int k : cones.soc) {
    const double t = x[off];
    const double u = k > 1 ? x.segment(off + 1, k - 1).norm() : 0.0;
    v = std::max(v, u - t);
    off += k;
  }
  return v;
}

SparseMatrix SymmetricP(const Problem& pr) {
  const int n = pr.num_variables();
  if (pr.P.rows() == 0) return SparseMatrix(n, n);
  SparseMatrix up = pr.P.triangularView<Eigen::Upper>();
  SparseMatrix full = up;
  SparseMatrix lo = up.transpose();
  full += lo;
  // The diagonal was counted twice.
  for (int j = 0; j < n; ++j) full.coeffRef(j, j) -= up.coeff(j, j);
  return full;
}

double Objective(const Problem& pr, const Eigen::VectorXd& x) {
  const SparseMatrix P = SymmetricP(pr);
  return 0.5 * x.dot(P * x) + pr.q.dot(x) + pr.objective_constant;
}

OptimalityReport CheckOptimality(const Problem& pr, const Solution& sol) {
  OptimalityReport r;
  const SparseMatrix P = SymmetricP(pr);
  const Eigen::VectorXd& x = sol.x;
  auto inf = [](const Eigen::VectorXd& v) {
    return v.size() ? v.lpNorm<Eigen::Infinity>() : 0.0;
  };
  if (pr.A.rows() > 0) {
    r.primal_eq = inf(pr.A * x - pr.b) / std::max(1.0, inf(pr.b) + inf(x));
  }
  if (pr.G.rows() > 0) {
    r.primal_cone = inf(pr.G * x + sol.s - pr.h) /
                    std::max(1.0, inf(pr.h) + inf(x) + inf(sol.s));
  }
  Eigen::VectorXd g = P * x + pr.q;
  if (pr.A.rows() > 0) g += pr.A.transpose() * sol.y;
  if (pr.G.rows() > 0) g += pr.G.transpose() * sol.z;
  r.dual = inf(g) / std::max(1.0, inf(pr.q) + inf(x) + inf(sol.y) + inf(sol.z));
  r.s_violation = ConeViolation(pr.cones, sol.s);
  r.z_violation = ConeViolation(pr.cones, sol.z);
  r.objective = 0.5 * x.dot(P * x) + pr.q.dot(x) + pr.objective_constant;
  r.complementarity =
      std::abs(sol.s.dot(sol.z)) / std::max(1.0, std::abs(r.objective));
  return r;
}

StoppingMeasures RecomputeStoppingMeasures(const Problem& pr,
                                           const Solution& sol) {
  auto inf = [](const Eigen::VectorXd& v) {
    return v.size() ? v.lpNorm<Eigen::Infinity>() : 0.0;
  };
  const SparseMatrix P = SymmetricP(pr);
  const Eigen::VectorXd Px = P * sol.x;
  double rp = 0.0;
  Eigen::VectorXd g = Px + pr.q;
  double p_obj = 0.5 * sol.x.dot(Px) + pr.q.dot(sol.x);
  double d_obj = -0.5 * sol.x.dot(Px);
  if (pr.A.rows() > 0) {
    rp = std::max(rp, inf(pr.A * sol.x - pr.b));
    g += pr.A.transpose() * sol.y;
    d_obj -= pr.b.dot(sol.y);
  }
  if (pr.G.rows() > 0) {
    rp = std::max(rp, inf(pr.G * sol.x + sol.s - pr.h));
    g += pr.G.transpose() * sol.z;
    d_obj -= pr.h.dot(sol.z);
  }
  const double nx = inf(sol.x), ns = inf(sol.s);
  const double nyz = std::max(inf(sol.y), inf(sol.z));
  StoppingMeasures m;
  m.pres = rp / std::max(1.0, std::max(inf(pr.b), inf(pr.h)) + nx + ns);
  m.dres = inf(g) / std::max(1.0, inf(pr.q) + nx + nyz);
  m.gap_rel = std::max(std::abs(p_obj - d_obj), std::abs(sol.s.dot(sol.z))) /
              std::max(1.0, std::min(std::abs(p_obj), std::abs(d_obj)));
  return m;
}

std::string CheckPrimalCertificate(const Problem& pr, const Solution& sol,
                                   double tol) {
  std::ostringstream os;
  if (!sol.y.allFinite() || !sol.z.allFinite()) return "certificate not finite";
  Eigen::VectorXd r = Eigen::VectorXd::Zero(pr.num_variables());
  double by = 0.0;
  if (pr.A.rows() > 0) {
    r += pr.A.transpose() * sol.y;
    by += pr.b.dot(sol.y);
  }
  if (pr.G.rows() > 0) {
    r += pr.G.transpose() * sol.z;
    by += pr.h.dot(sol.z);
  }
  const double norm =
      std::max({1.0, sol.y.size() ? sol.y.lpNorm<Eigen::Infinity>() : 0.0,
                sol.z.size() ? sol.z.lpNorm<Eigen::Infinity>() : 0.0});
  const double res = r.lpNorm<Eigen::Infinity>() / norm;
  if (!(by < 0.0)) {
    os << "b'y + h'z = " << by << " is not negative";
    return os.str();
  }
  if (!(res <= tol * std::abs(by))) {
    os << "||A'y + G'z|| / max(1, ||y, z||) = " << res << " > " << tol
       << " * |b'y + h'z| = " << tol * std::abs(by);
    return os.str();
  }
  const double zv = ConeViolation(pr.cones, sol.z);
  if (zv > tol * std::abs(by)) {
    os << "z violates the cone by " << zv;
    return os.str();
  }
  return "";
}

std::string CheckDualCertificate(const Problem& pr, const Solution& sol,
                                 double tol) {
  std::ostringstream os;
  if (!sol.x.allFinite()) return "ray not finite";
  const double xn = sol.x.lpNorm<Eigen::Infinity>();
  if (!(xn > 0.0)) return "ray is zero";
  const Eigen::VectorXd x = sol.x / xn;
  const double qx = pr.q.dot(x);
  if (!(qx < 0.0)) {
    os << "q'x = " << qx << " is not negative";
    return os.str();
  }
  const SparseMatrix P = SymmetricP(pr);
  const double px = (P * x).lpNorm<Eigen::Infinity>();
  const double ax =
      pr.A.rows() > 0 ? (pr.A * x).lpNorm<Eigen::Infinity>() : 0.0;
  const double gv =
      pr.G.rows() > 0 ? ConeViolation(pr.cones, -(pr.G * x)) : 0.0;
  const double lim = tol * std::abs(qx);
  if (px > lim || ax > lim || gv > lim) {
    os << "ray residuals ||Px|| = " << px << ", ||Ax|| = " << ax
       << ", cone violation of -Gx = " << gv << " exceed " << lim;
    return os.str();
  }
  return "";
}

Eigen::MatrixXd DenseMinusWtW(const ConeSet& cs) {
  const int m = cs.rows();
  Eigen::MatrixXd W(m, m);
  Eigen::VectorXd e(m), y(m);
  for (int j = 0; j < m; ++j) {
    e.setZero();
    e[j] = 1;
    cs.MulW(e.data(), y.data());
    W.col(j) = y;
  }
  return -W.transpose() * W;
}

}  // namespace vertiplan::conic::testing
