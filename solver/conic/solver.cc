#include "solver/conic/solver.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#include <tuple>
#include <utility>
#include <vector>

#include "solver/conic/cone_set.h"
#include "solver/conic/equilibration.h"
#include "solver/conic/kkt_system.h"

namespace vertiplan::conic {

namespace {

// Relative residual (to max(1, ||rhs||_inf)) below which the affine
// direction is not refined. Its first solve is usually at 1e-8 already, so it
// skips most of its refinement (OCP 100/4/3 and SCP subproblems: 6-8 % fewer
// triangular solves, same iterations). Tried: 1e-6 changes the path on the
// ill-conditioned RCAM dumps (sub_10_it19 then fails); deferring the
// constant direction's refinement until dtau is known also saved solves but
// sub_19_it42 then fails (docs/conic.md, fourth round).
constexpr double kAffineResidualFloor = 1e-7;

using Clock = std::chrono::steady_clock;
using Vec = Eigen::VectorXd;

double Seconds(Clock::time_point a, Clock::time_point b) {
  return std::chrono::duration<double>(b - a).count();
}

double InfNorm(const Vec& v) {
  return v.size() ? v.lpNorm<Eigen::Infinity>() : 0.0;
}

// y = M x and w = M' v in one pass over CSC M (y sized rows, w cols).
void MulCscBoth(const SparseMatrix& M, const Vec& x, const Vec& v, Vec* y,
                Vec* w) {
  y->setZero();
  const int* op = M.outerIndexPtr();
  const int* ii = M.innerIndexPtr();
  const double* vals = M.valuePtr();
  for (int j = 0; j < M.outerSize(); ++j) {
    const double xj = x[j];
    double acc = 0.0;
    for (int k = op[j]; k < op[j + 1]; ++k) {
      const int i = ii[k];
      (*y)[i] += vals[k] * xj;
      acc += vals[k] * v[i];
    }
    (*w)[j] = acc;
  }
}

// y = P x with P given by its upper triangle.
void MulSymUpper(const SparseMatrix& P, const Vec& x, Vec* y) {
  y->setZero();
  for (int j = 0; j < P.outerSize(); ++j) {
    const double xj = x[j];
    double acc = 0.0;
    for (int k = P.outerIndexPtr()[j]; k < P.outerIndexPtr()[j + 1]; ++k) {
      const int i = P.innerIndexPtr()[k];
      const double v = P.valuePtr()[k];
      if (i == j) {
        acc += v * xj;
      } else if (i < j) {
        (*y)[i] += v * xj;
        acc += v * x[i];
      }
    }
    (*y)[j] += acc;
  }
}

bool SamePattern(const SparseMatrix& a, const SparseMatrix& b) {
  if (a.rows() != b.rows() || a.cols() != b.cols() ||
      a.nonZeros() != b.nonZeros() || !a.isCompressed() || !b.isCompressed()) {
    return false;
  }
  return std::equal(a.outerIndexPtr(), a.outerIndexPtr() + a.outerSize() + 1,
                    b.outerIndexPtr()) &&
         std::equal(a.innerIndexPtr(), a.innerIndexPtr() + a.nonZeros(),
                    b.innerIndexPtr());
}

}  // namespace

struct Solver::Impl {
  Settings settings;
  bool ready = false;
  int n = 0, p = 0, m = 0, nc = 0;
  // Original data: user P pattern -> upper-triangle index map; stacked Ahat
  // with maps from A and G entries.
  SparseMatrix P_user_pattern, A_user_pattern, G_user_pattern;
  SparseMatrix P_up, Ahat;  // unscaled
  std::vector<int> p_map, a_map, g_map;
  Vec q, bhat;
  double objective_constant = 0.0;
  bool has_quadratic = false;
  double norm_q = 0.0, norm_b = 0.0;
  // Scaled data.
  Scaling sc;
  SparseMatrix Ps, As;
  Vec qs, bs;
  Vec inv_d, inv_e;  // 1 / sc.d, 1 / sc.e
  bool data_dirty = true;
  // Pending warm start (unscaled, as solution() returns it) and its weight.
  bool warm_pending = false;
  double warm_weight = 0.0;
  Vec warm_x, warm_z, warm_s;  // z: [y; z] (p + m), s: cone rows (m)

  ConeSet cones;
  KktSystem kkt;
  std::function<bool()> cancel;

  // Iterates (scaled problem) and work vectors.
  Vec x, z, s;
  double tau = 1.0, kappa = 1.0;
  Vec rx, rz, Px, Atz, Ax;
  Vec x2, z2, x1, z1;
  Vec dx, dz, ds, dxa, dza, dsa;
  Vec d_x, d_z, d_s, w1, w2, lam2, Pxi;
  Vec ldiv;  // lambda \ d_s of the current direction (cone rows)
  Vec tmp_n, tmp_c;
  // Best iterate so far (restored after an abnormal stop).
  Vec x_best, z_best, s_best;
  double tau_best = 1.0, kappa_best = 1.0;

  Solution sol;
  Info info;
  char message_buffer[200] = {};

  std::string Load(const Problem& pr);
  void ScaleData();
  Status Run();
  bool InitialPoint();
  // Solves the Newton system for the given right-hand sides; fills dx, dz, ds
  // and returns (dtau, dkappa).
  std::pair<double, double> Direction(const Vec& dxr, const Vec& dzr,
                                      double dtau_r, const Vec& dsr,
                                      double dkappa_r, double denom, Vec* out_x,
                                      Vec* out_z, Vec* out_s);
  // The two halves of Direction(), for a fused solve: the cone part of the
  // right-hand side into tmp_c, and the directions from x1, z1.
  void DirectionRhs(const Vec& dzr, const Vec& dsr);
  // Uses the lambda \ d_s of the last DirectionRhs().
  std::pair<double, double> DirectionFinish(double dtau_r, double dkappa_r,
                                            double denom, Vec* out_x,
                                            Vec* out_z, Vec* out_s);
  double MaxStep(const Vec& dxs, const Vec& dzs, double dt, double dk) const;
  void Finish(Status st, const char* msg);
};

std::string Solver::Impl::Load(const Problem& pr) {
  n = pr.num_variables();
  p = static_cast<int>(pr.A.rows());
  m = pr.cones.rows();
  nc = p + m;
  objective_constant = pr.objective_constant;
  q = pr.q;
  bhat.resize(nc);
  if (p) bhat.head(p) = pr.b;
  if (m) bhat.tail(m) = pr.h;
  // Upper triangle of P, with a map from the user's entries.
  SparseMatrix Pin = pr.P;
  if (Pin.rows() == 0) Pin.resize(n, n);
  Pin.makeCompressed();
  P_user_pattern = Pin;
  {
    std::vector<Eigen::Triplet<double, int>> t;
    for (int j = 0; j < Pin.outerSize(); ++j) {
      for (SparseMatrix::InnerIterator it(Pin, j); it; ++it) {
        if (it.row() <= j) t.emplace_back(it.row(), j, it.value());
      }
    }
    P_up.resize(n, n);
    P_up.setFromTriplets(t.begin(), t.end());
    P_up.makeCompressed();
    p_map.assign(Pin.nonZeros(), -1);
    for (int j = 0; j < Pin.outerSize(); ++j) {
      for (int k = Pin.outerIndexPtr()[j]; k < Pin.outerIndexPtr()[j + 1];
           ++k) {
        const int i = Pin.innerIndexPtr()[k];
        if (i > j) continue;
        // Find (i, j) in P_up.
        const int* b = P_up.innerIndexPtr() + P_up.outerIndexPtr()[j];
        const int* e = P_up.innerIndexPtr() + P_up.outerIndexPtr()[j + 1];
        const int* f = std::lower_bound(b, e, i);
        p_map[k] = static_cast<int>(f - P_up.innerIndexPtr());
      }
    }
    // Duplicates in the user's P would break the map; Eigen compressed
    // matrices have none.
  }
  has_quadratic = false;
  for (int k = 0; k < P_up.nonZeros(); ++k) {
    if (P_up.valuePtr()[k] != 0.0) has_quadratic = true;
  }
  SparseMatrix Ain = pr.A, Gin = pr.G;
  if (Ain.cols() == 0) Ain.resize(0, n);
  if (Gin.cols() == 0) Gin.resize(0, n);
  Ain.makeCompressed();
  Gin.makeCompressed();
  A_user_pattern = Ain;
  G_user_pattern = Gin;
  {
    std::vector<Eigen::Triplet<double, int>> t;
    t.reserve(Ain.nonZeros() + Gin.nonZeros());
    for (int j = 0; j < n; ++j) {
      for (SparseMatrix::InnerIterator it(Ain, j); it; ++it) {
        t.emplace_back(it.row(), j, it.value());
      }
      for (SparseMatrix::InnerIterator it(Gin, j); it; ++it) {
        t.emplace_back(p + it.row(), j, it.value());
      }
    }
    Ahat.resize(nc, n);
    Ahat.setFromTriplets(t.begin(), t.end());
    Ahat.makeCompressed();
    // Column j of Ahat holds A's column j entries then G's (rows sorted).
    a_map.assign(Ain.nonZeros(), 0);
    g_map.assign(Gin.nonZeros(), 0);
    for (int j = 0; j < n; ++j) {
      int pos = Ahat.outerIndexPtr()[j];
      for (int k = Ain.outerIndexPtr()[j]; k < Ain.outerIndexPtr()[j + 1]; ++k)
        a_map[k] = pos++;
      for (int k = Gin.outerIndexPtr()[j]; k < Gin.outerIndexPtr()[j + 1]; ++k)
        g_map[k] = pos++;
      if (pos != Ahat.outerIndexPtr()[j + 1]) {
        return "Problem.A/G: duplicate entries are not supported";
      }
    }
  }
  norm_q = InfNorm(q);
  norm_b = InfNorm(bhat);
  return "";
}

void Solver::Impl::ScaleData() {
  ScaleMatrices(sc, P_up, Ahat, &Ps, &As);
  qs = sc.c * sc.d.cwiseProduct(q);
  bs = sc.e.cwiseProduct(bhat);
  inv_d = sc.d.cwiseInverse();
  inv_e = sc.e.cwiseInverse();
  norm_q = InfNorm(q);
  norm_b = InfNorm(bhat);
  has_quadratic = false;
  for (int k = 0; k < P_up.nonZeros(); ++k) {
    if (P_up.valuePtr()[k] != 0.0) has_quadratic = true;
  }
}

void Solver::Impl::Finish(Status st, const char* msg) {
  info.status = st;
  info.message = msg;
}

void Solver::Impl::DirectionRhs(const Vec& dzr, const Vec& dsr) {
  // w1 = W (lambda \ d_s) on the cone rows; lambda \ d_s is kept in ldiv
  // for DirectionFinish().
  if (m) {
    cones.DivideByLambda(dsr.data() + p, ldiv.data());
    cones.MulW(ldiv.data(), w1.data());
  }
  tmp_c = dzr;
  if (m) tmp_c.tail(m) -= w1.head(m);
}

std::pair<double, double> Solver::Impl::DirectionFinish(double dtau_r,
                                                        double dkappa_r,
                                                        double denom, Vec* ox,
                                                        Vec* oz, Vec* os) {
  const double num =
      dtau_r - dkappa_r / tau - qs.dot(x1) - bs.dot(z1) - 2.0 * Pxi.dot(x1);
  const double dtau = num / denom;
  *ox = x1 + dtau * x2;
  *oz = z1 + dtau * z2;
  // ds = W (lambda \ d_s - W dz) on the cone rows, 0 on the zero cone.
  os->head(p).setZero();
  if (m) {
    cones.MulW(oz->data() + p, w2.data());
    for (int i = 0; i < m; ++i) w1[m + i] = ldiv[i] - w2[i];
    cones.MulW(w1.data() + m, os->data() + p);
  }
  const double dkappa = (dkappa_r - kappa * dtau) / tau;
  return {dtau, dkappa};
}

std::pair<double, double> Solver::Impl::Direction(const Vec& dxr,
                                                  const Vec& dzr, double dtau_r,
                                                  const Vec& dsr,
                                                  double dkappa_r, double denom,
                                                  Vec* ox, Vec* oz, Vec* os) {
  DirectionRhs(dzr, dsr);
  auto ts = Clock::now();
  info.kkt_residual = kkt.Solve(dxr.data(), tmp_c.data(), x1.data(), z1.data());
  info.linear_solve_time_s += Seconds(ts, Clock::now());
  return DirectionFinish(dtau_r, dkappa_r, denom, ox, oz, os);
}

double Solver::Impl::MaxStep(const Vec& dxs, const Vec& dzs, double dt,
                             double dk) const {
  double a = std::numeric_limits<double>::infinity();
  if (dt < 0.0) a = std::min(a, -tau / dt);
  if (dk < 0.0) a = std::min(a, -kappa / dk);
  if (m) {
    a = cones.StepLength(s.data() + p, dxs.data() + p, a);
    a = cones.StepLength(z.data() + p, dzs.data() + p, a);
  }
  return a;
}

bool Solver::Impl::InitialPoint() {
  kkt.SetAcceptableResidual(0.0);
  cones.SetIdentityScaling();
  kkt.FillCones(cones);
  auto tf = Clock::now();
  if (!kkt.Factor()) return false;
  info.factor_time_s += Seconds(tf, Clock::now());
  auto ts = Clock::now();
  if (has_quadratic) {
    tmp_c = bs;
    x1 = -qs;
    kkt.Solve(x1.data(), tmp_c.data(), x.data(), z.data());
    s = -z;
  } else {
    x1.setZero();
    kkt.Solve(x1.data(), bs.data(), x.data(), z1.data());
    s = -z1;
    tmp_c.setZero();
    x1 = -qs;
    kkt.Solve(x1.data(), tmp_c.data(), x2.data(), z.data());
  }
  info.linear_solve_time_s += Seconds(ts, Clock::now());
  if (p) s.head(p).setZero();
  if (m) {
    cones.ShiftToInterior(s.data() + p);
    cones.ShiftToInterior(z.data() + p);
  }
  tau = 1.0;
  kappa = 1.0;
  return x.allFinite() && z.allFinite() && s.allFinite();
}

Status Solver::Impl::Run() {
  const auto t_start = Clock::now();
  info.iterations = 0;
  info.factor_time_s = 0.0;
  info.linear_solve_time_s = 0.0;
  info.history.clear();
  if (data_dirty ||
      kkt.static_regularization() != settings.static_regularization) {
    if (data_dirty) ScaleData();
    kkt.SetStaticRegularization(settings.static_regularization);
    kkt.FillData(Ps, As);
    data_dirty = false;
  }
  const Settings& st = settings;
  auto finish = [&](Status status, const char* msg) {
    Finish(status, msg);
    info.solve_time_s = Seconds(t_start, Clock::now());
    return status;
  };
  kkt.ResetPivoting();
  if (!InitialPoint()) {
    return finish(Status::kNumericalError,
                  "numerical error in the initial KKT solve");
  }
  if (warm_pending) {
    // Convex combination of the scaled warm point and the cold start (after
    // Skajaa, Andersen and Ye, warm-starting the homogeneous IPM): both in
    // the cone, so the combination is interior for a weight below 1. The
    // cold start's own factorisation is kept: with the unit point (0, e)
    // instead, SCP runs lost their convergence (trust region collapsed).
    warm_pending = false;
    const double lw = warm_weight, lc = 1.0 - warm_weight;
    for (int j = 0; j < n; ++j) x[j] = lw * warm_x[j] * inv_d[j] + lc * x[j];
    for (int i = 0; i < nc; ++i) {
      z[i] = lw * sc.c * warm_z[i] * inv_e[i] + lc * z[i];
    }
    for (int i = 0; i < m; ++i) {
      s[p + i] = lw * warm_s[i] * sc.e[p + i] + lc * s[p + i];
    }
  }
  const double nu = cones.degree();
  const double c = sc.c;
  Status status = Status::kMaxIterations;
  const char* message = "maximum number of iterations reached";
  double sigma = 0.0, last_step = 0.0;
  bool abnormal = false;
  // Unscaled quantities of the current iterate, filled by evaluate().
  double pres = 0, dres = 0, cost_p = 0, cost_d = 0, gap_abs = 0, gap_rel = 0;
  double pinf_ratio = std::numeric_limits<double>::infinity();
  double dinf_ratio = std::numeric_limits<double>::infinity();
  double pinf_b = 0, dinf_q = 0;

  auto evaluate = [&]() {
    MulSymUpper(Ps, x, &Px);
    MulCscBoth(As, x, z, &Ax, &Atz);
    // One pass over each half computes the residuals and every norm and dot
    // product below (separate Eigen reductions were ~8 passes with
    // divisions).
    double xPx = 0, qx = 0, bz = 0, sz = 0;
    double nxu = 0, rd = 0, atz_u = 0, px_u = 0;
    for (int j = 0; j < n; ++j) {
      const double r = -(Px[j] + Atz[j] + qs[j] * tau);
      rx[j] = r;
      xPx += x[j] * Px[j];
      qx += qs[j] * x[j];
      nxu = std::max(nxu, std::abs(sc.d[j] * x[j]));
      rd = std::max(rd, std::abs(r * inv_d[j]));
      atz_u = std::max(atz_u, std::abs(Atz[j] * inv_d[j]));
      px_u = std::max(px_u, std::abs(Px[j] * inv_d[j]));
    }
    double ns = 0, nzu = 0, rp = 0, axs_u = 0;
    for (int i = 0; i < nc; ++i) {
      const double axs = Ax[i] + s[i];
      const double r = -(axs - bs[i] * tau);
      rz[i] = r;
      bz += bs[i] * z[i];
      if (i >= p) sz += s[i] * z[i];
      ns = std::max(ns, std::abs(s[i] * inv_e[i]));
      nzu = std::max(nzu, std::abs(z[i] * sc.e[i]));
      rp = std::max(rp, std::abs(r * inv_e[i]));
      axs_u = std::max(axs_u, std::abs(axs * inv_e[i]));
    }
    // Unscaled norms.
    const double nx = nxu / tau;
    ns /= tau;
    const double nz = nzu / (c * tau);
    rp /= tau;
    rd /= c * tau;
    pres = rp / std::max(1.0, norm_b + nx + ns);
    dres = rd / std::max(1.0, norm_q + nx + nz);
    const double xpx_u = xPx / (c * tau * tau);
    cost_p = qx / (c * tau) + 0.5 * xpx_u;
    cost_d = -bz / (c * tau) - 0.5 * xpx_u;
    // The cost difference alone can hide a large s'z behind x'r_d when the
    // dual residual is small only relative to big norms: use both.
    sz /= c * tau * tau;
    gap_abs = std::max(std::abs(cost_p - cost_d), std::abs(sz));
    gap_rel =
        gap_abs / std::max(1.0, std::min(std::abs(cost_p), std::abs(cost_d)));
    // Certificates, normalised to unit inf-norm (unscaled).
    pinf_ratio = dinf_ratio = std::numeric_limits<double>::infinity();
    pinf_b = dinf_q = 0.0;
    const double zn = nzu / c;
    if (zn > 0.0 && bz < 0.0) {
      pinf_b = -bz / c / zn;
      pinf_ratio = (atz_u / c / zn) / pinf_b;
    }
    const double xn = nxu;
    if (xn > 0.0 && qx < 0.0) {
      dinf_q = -qx / c / xn;
      dinf_ratio = std::max(px_u / c / xn, axs_u / xn) / dinf_q;
    }
  };
  auto check = [&](double factor) -> Status {
    if (pres < st.tol_feas * factor && dres < st.tol_feas * factor &&
        (gap_abs < st.tol_gap_abs * factor ||
         gap_rel < st.tol_gap_rel * factor)) {
      return factor > 1.0 ? Status::kAlmostSolved : Status::kSolved;
    }
    if (kappa > tau) {
      if (pinf_ratio <= st.tol_infeas * factor && pinf_b > 0.0) {
        return Status::kPrimalInfeasible;
      }
      if (dinf_ratio <= st.tol_infeas * factor && dinf_q > 0.0) {
        return Status::kDualInfeasible;
      }
    }
    return Status::kUnsolved;
  };

  double kkt_worst = 0.0;
  auto note_residual = [&](double err, double rhs_norm) {
    const double rel = err / std::max(1.0, rhs_norm);
    kkt_worst = std::isfinite(rel) ? std::max(kkt_worst, rel)
                                   : std::numeric_limits<double>::infinity();
  };
  auto raise_regularization = [&]() {
    const double eps = kkt.static_regularization();
    if (eps >= 1e-6) return false;
    kkt.SetStaticRegularization(std::max(100.0 * eps, 1e-10));
    kkt.FillData(Ps, As);
    kkt.FillCones(cones);
    return true;
  };
  double best_merit = std::numeric_limits<double>::infinity();
  bool best_is_current = false;
  int it = 0;
  for (;; ++it) {
    evaluate();
    const double mu = (s.tail(m).dot(z.tail(m)) + tau * kappa) / (nu + 1.0);
    if (!std::isfinite(pres) || !std::isfinite(dres) || !std::isfinite(mu)) {
      status = Status::kNumericalError;
      message = "non-finite iterate";
      abnormal = true;
      break;
    }
    IterationRecord rec;
    rec.iteration = it;
    rec.primal_objective = cost_p + objective_constant;
    rec.primal_residual = pres;
    rec.dual_residual = dres;
    rec.gap = gap_abs;
    rec.mu = mu;
    rec.kappa_over_tau = kappa / tau;
    rec.sigma = sigma;
    rec.step = last_step;
    rec.refinement_steps = static_cast<int>(kkt.Refinements());
    rec.regularised_pivots = kkt.regularised_pivots();
    if (info.history.size() < info.history.capacity()) {
      info.history.push_back(rec);
    }
    if (st.verbosity >= 2) {
      std::fprintf(stderr,
                   "%3d  pobj %+.6e  pres %.2e  dres %.2e  gap %.2e  mu %.2e  "
                   "k/t %.2e  step %.3f  kkt %.2e\n",
                   it, rec.primal_objective, pres, dres, gap_abs, mu,
                   kappa / tau, last_step, kkt_worst);
    }
    // Merit: the worst of the three relative optimality measures.
    const double merit = std::max({pres, dres, std::min(gap_abs, gap_rel)});
    // The best iterate is kept without copies: the step below writes the
    // next iterate into the old best's buffers when this one is the best.
    if (merit < best_merit) {
      best_merit = merit;
      best_is_current = true;
    }
    const Status term = check(1.0);
    if (term != Status::kUnsolved) {
      status = term;
      message = term == Status::kSolved ? "solved"
                : term == Status::kPrimalInfeasible
                    ? "primal infeasible (certificate found)"
                    : "dual infeasible (certificate found)";
      break;
    }
    if (it >= st.max_iterations) {
      abnormal = true;
      break;
    }
    if (cancel && cancel()) {
      status = Status::kCancelled;
      message = "cancelled by the callback";
      break;
    }
    if (st.time_limit_s > 0.0 &&
        Seconds(t_start, Clock::now()) > st.time_limit_s) {
      status = Status::kTimeLimit;
      message = "time limit reached";
      abnormal = true;
      break;
    }
    // Scaling and factorisation.
    if (!cones.UpdateScaling(s.data() + p, z.data() + p) ||
        !kkt.FillCones(cones)) {
      status = Status::kNumericalError;
      message = "iterate left the cone interior";
      abnormal = true;
      break;
    }
    // Directions need not be more accurate than a fraction of what the step
    // is to remove (inexact Newton). The larger residual, not the smaller:
    // r_x stays at roundoff on problems started dual feasible, and an error
    // the step leaves in it is removed by the next step like any residual.
    kkt.SetAcceptableResidual(st.refinement_inexact_fraction *
                              std::min(std::max(InfNorm(rx), InfNorm(rz)), mu));
    // Factorise and compute the directions; repeated with a larger static
    // regularisation when the linear solves are inaccurate.
    const char* failure = nullptr;
    double dtau_a = 0, dkappa_a = 0, alpha_aff = 0, dkappa_r = 0;
    double dtau = 0, dkappa = 0, denom = 0, rtau = 0;
    for (int attempt = 0;; ++attempt) {
      auto tf = Clock::now();
      const bool fact_ok = kkt.Factor();
      info.factor_time_s += Seconds(tf, Clock::now());
      if (!fact_ok) {
        if (raise_regularization()) continue;
        failure = "KKT factorisation failed";
        break;
      }
      // Constant direction K [x2; z2] = [-q; b] and the affine one, sharing
      // the passes over the factor.
      d_s.head(p).setZero();
      if (m) {
        cones.LambdaSquared(lam2.data());
        d_s.tail(m) = -lam2.head(m);
      }
      DirectionRhs(rz, d_s);
      auto ts = Clock::now();
      tmp_n = -qs;
      kkt_worst = 0.0;
      double errs[2], norms[2];
      // The affine direction only chooses sigma and the second-order
      // correction: it is not refined below kAffineResidualFloor.
      const double floors[2] = {0.0, kAffineResidualFloor};
      kkt.Solve2(tmp_n.data(), bs.data(), x2.data(), z2.data(), rx.data(),
                 tmp_c.data(), x1.data(), z1.data(), errs, norms, floors);
      info.linear_solve_time_s += Seconds(ts, Clock::now());
      for (int c = 0; c < 2; ++c) note_residual(errs[c], norms[c]);
      info.kkt_residual = errs[1];
      Pxi = Px / tau;
      denom = qs.dot(x2) + bs.dot(z2) + 2.0 * Pxi.dot(x2) - Pxi.dot(x) / tau -
              kappa / tau;
      rtau = -(qs.dot(x) + bs.dot(z) + x.dot(Px) / tau + kappa);
      std::tie(dtau_a, dkappa_a) =
          DirectionFinish(rtau, -tau * kappa, denom, &dxa, &dza, &dsa);
      alpha_aff = std::min(1.0, MaxStep(dsa, dza, dtau_a, dkappa_a));
      sigma = std::clamp(std::pow(1.0 - alpha_aff, 3), 0.0, 1.0);
      // Combined direction with the Mehrotra correction (damped in the first
      // iteration, where the start may be badly centred).
      const double corr = it == 0 ? alpha_aff : 1.0;
      if (m) {
        cones.MulWinv(dsa.data() + p, w1.data());
        cones.MulW(dza.data() + p, w1.data() + m);
        cones.Product(w1.data(), w1.data() + m, w2.data());
        for (int i = 0; i < m; ++i) d_s[p + i] = -lam2[i] - corr * w2[i];
        cones.AddIdentity(d_s.data() + p, sigma * mu);
      }
      dkappa_r = -tau * kappa - corr * dtau_a * dkappa_a + sigma * mu;
      d_x = (1.0 - sigma) * rx;
      d_z = (1.0 - sigma) * rz;
      std::tie(dtau, dkappa) = Direction(d_x, d_z, (1.0 - sigma) * rtau, d_s,
                                         dkappa_r, denom, &dx, &dz, &ds);
      note_residual(info.kkt_residual, kkt.last_rhs_norm());
      // 0 * v is 0 for finite v and NaN otherwise; the sums vectorise.
      const double probe = (dx.array() * 0.0).sum() + (dz.array() * 0.0).sum() +
                           (ds.array() * 0.0).sum();
      const bool finite =
          probe == 0.0 && std::isfinite(dtau) && std::isfinite(dkappa);
      // An inaccurate solve (ill-conditioned KKT matrix): retry with a larger
      // static regularisation before giving up.
      if (!finite || kkt_worst > 1e-3) {
        if (raise_regularization()) continue;
        if (!finite) {
          failure = "non-finite search direction";
          break;
        }
      }
      failure = nullptr;
      break;
    }
    if (failure) {
      status = Status::kNumericalError;
      message = failure;
      abnormal = true;
      break;
    }
    const double amax = MaxStep(ds, dz, dtau, dkappa);
    const double alpha = std::min(1.0, st.step_fraction * amax);
    if (!(alpha > st.min_step)) {
      status = Status::kNumericalError;
      message = "insufficient progress (step too short)";
      abnormal = true;
      break;
    }
    if (best_is_current) {
      x_best.swap(x);
      z_best.swap(z);
      s_best.swap(s);
      tau_best = tau;
      kappa_best = kappa;
      best_is_current = false;
      x = x_best + alpha * dx;
      z = z_best + alpha * dz;
      s = s_best + alpha * ds;
    } else {
      x += alpha * dx;
      z += alpha * dz;
      s += alpha * ds;
    }
    tau += alpha * dtau;
    kappa += alpha * dkappa;
    last_step = alpha;
    info.iterations = it + 1;
  }
  info.iterations = it;
  if (abnormal) {
    Status reduced = check(st.reduced_tol_factor);
    const double merit_now = std::max({pres, dres, std::min(gap_abs, gap_rel)});
    if (!IsInfeasible(reduced) && std::isfinite(best_merit) &&
        !(merit_now <= best_merit)) {
      // Late iterations of ill-conditioned problems can lose accuracy: fall
      // back to the best iterate seen.
      x = x_best;
      z = z_best;
      s = s_best;
      tau = tau_best;
      kappa = kappa_best;
      evaluate();
      reduced = check(st.reduced_tol_factor);
    }
    if (reduced != Status::kUnsolved) {
      status = reduced;
      const char* what =
          reduced == Status::kAlmostSolved ? "solved to reduced accuracy"
          : reduced == Status::kPrimalInfeasible
              ? "primal infeasible (certificate to reduced accuracy)"
              : "dual infeasible (certificate to reduced accuracy)";
      // Formatted into a fixed buffer: the message string has reserved
      // capacity, so this does not allocate.
      std::snprintf(message_buffer, sizeof(message_buffer), "%s; stopped: %s",
                    what, message);
      message = message_buffer;
    }
  }

  // Unscaled solution.
  info.factor_nnz = kkt.factor_nnz();
  info.primal_residual = pres;
  info.dual_residual = dres;
  info.gap = gap_abs;
  info.objective = cost_p + objective_constant;
  info.dual_objective = cost_d + objective_constant;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  if (status == Status::kPrimalInfeasible) {
    tmp_c = z.cwiseProduct(sc.e) / c;
    const double zn = InfNorm(tmp_c);
    tmp_c /= zn;
    sol.y = tmp_c.head(p);
    sol.z = tmp_c.tail(m);
    sol.x.setConstant(nan);
    sol.s.setConstant(nan);
    info.objective = std::numeric_limits<double>::infinity();
    info.dual_objective = std::numeric_limits<double>::infinity();
  } else if (status == Status::kDualInfeasible) {
    sol.x = sc.d.cwiseProduct(x);
    const double xn = InfNorm(sol.x);
    sol.x /= xn;
    tmp_c = s.cwiseQuotient(sc.e) / xn;
    sol.s = tmp_c.tail(m);
    sol.y.setConstant(nan);
    sol.z.setConstant(nan);
    info.objective = -std::numeric_limits<double>::infinity();
    info.dual_objective = -std::numeric_limits<double>::infinity();
  } else {
    sol.x = sc.d.cwiseProduct(x) / tau;
    tmp_c = z.cwiseProduct(sc.e) / (c * tau);
    sol.y = tmp_c.head(p);
    sol.z = tmp_c.tail(m);
    tmp_c = s.cwiseQuotient(sc.e) / tau;
    sol.s = tmp_c.tail(m);
  }
  if (st.verbosity >= 1) {
    std::fprintf(stderr, "conic: %s after %d iterations, objective %.10g\n",
                 message, info.iterations, info.objective);
  }
  return finish(status, message);
}

Solver::Solver() : impl_(std::make_unique<Impl>()) {}
Solver::~Solver() = default;

Status Solver::Setup(const Problem& problem, const Settings& settings) {
  Impl& im = *impl_;
  im.ready = false;
  im.info = Info();
  im.info.message.reserve(256);
  auto fail = [&im](const std::string& msg) {
    im.info.status = Status::kInvalidInput;
    im.info.message = msg;
    return Status::kInvalidInput;
  };
  const auto t0 = Clock::now();
  std::string err = settings.Validate();
  if (!err.empty()) return fail(err);
  err = problem.Validate();
  if (!err.empty()) return fail(err);
  im.settings = settings;
  err = im.Load(problem);
  if (!err.empty()) return fail(err);
  im.cones.Init(problem.cones);
  const auto t1 = Clock::now();
  if (settings.equilibrate && settings.equilibrate_iterations > 0) {
    im.sc = ComputeRuiz(im.P_up, im.Ahat, im.q, im.p, im.cones,
                        settings.equilibrate_iterations);
  } else {
    im.sc = IdentityScaling(im.n, im.nc);
  }
  im.Ps = im.P_up;
  im.As = im.Ahat;
  im.ScaleData();
  const auto t2 = Clock::now();
  KktSystem::Options ko;
  ko.backend = settings.kkt_backend;
  ko.expansion_min_dim = settings.soc_expansion_min_dim;
  ko.eliminate_bounds = settings.eliminate_bounds;
  ko.condense_socs = settings.condense_socs;
  ko.static_reg = settings.static_regularization;
  ko.dynamic_eps = settings.dynamic_regularization_eps;
  ko.dynamic_delta = settings.dynamic_regularization_delta;
  ko.refinement_steps = settings.refinement_steps;
  ko.refinement_abs_tol = settings.refinement_abs_tol;
  ko.refinement_rel_tol = settings.refinement_rel_tol;
  err = im.kkt.Setup(im.Ps, im.As, im.p, im.cones, ko);
  if (!err.empty()) return fail(err);
  im.data_dirty = false;
  const auto t3 = Clock::now();
  const int n = im.n, nc = im.nc, m = im.m;
  for (Vec* v : {&im.x_best, &im.x, &im.rx, &im.Px, &im.x2, &im.x1, &im.dx,
                 &im.dxa, &im.d_x, &im.Pxi, &im.tmp_n}) {
    v->setZero(n);
  }
  for (Vec* v : {&im.z_best, &im.s_best, &im.z, &im.s, &im.rz, &im.Atz, &im.Ax,
                 &im.z2, &im.z1, &im.dz, &im.ds, &im.dza, &im.dsa, &im.d_z,
                 &im.d_s, &im.tmp_c}) {
    v->setZero(nc);
  }
  im.Atz.setZero(n);
  im.w1.setZero(2 * m);
  im.w2.setZero(m);
  im.ldiv.setZero(m);
  im.lam2.setZero(m);
  im.sol.x.setZero(n);
  im.sol.y.setZero(im.p);
  im.sol.z.setZero(m);
  im.sol.s.setZero(m);
  im.warm_x.setZero(n);
  im.warm_z.setZero(nc);
  im.warm_s.setZero(m);
  im.warm_pending = false;
  im.info.history.reserve(settings.max_iterations + 1);
  im.info.kkt_dim = im.kkt.dim();
  im.info.kkt_nnz = im.kkt.kkt_nnz();
  im.info.kkt_eliminated_rows = im.kkt.eliminated_rows();
  im.info.factor_nnz = im.kkt.factor_nnz();
  im.info.kkt_backend = im.kkt.backend();
  im.info.equilibration_time_s = Seconds(t1, t2);
  im.info.analysis_time_s = Seconds(t2, t3);
  im.info.setup_time_s = Seconds(t0, Clock::now());
  im.info.status = Status::kUnsolved;
  im.info.message = "set up; Solve() was not called";
  im.ready = true;
  return Status::kUnsolved;
}

Status Solver::Solve() {
  Impl& im = *impl_;
  if (!im.ready) {
    if (im.info.status != Status::kInvalidInput) {
      im.info.status = Status::kInvalidInput;
      im.info.message = "Solve() called before a successful Setup()";
    }
    return im.info.status;
  }
  return im.Run();
}

Status Solver::UpdateSettings(const Settings& settings) {
  Impl& im = *impl_;
  auto bad = [&im](const std::string& msg) {
    im.info.status = Status::kInvalidInput;
    im.info.message = msg;
    return Status::kInvalidInput;
  };
  if (!im.ready) return bad("UpdateSettings: Setup() has not succeeded");
  if (std::string err = settings.Validate(); !err.empty()) {
    return bad("UpdateSettings: " + err);
  }
  const Settings& old = im.settings;
  const char* fixed = nullptr;
  if (settings.equilibrate != old.equilibrate) fixed = "equilibrate";
  if (settings.equilibrate_iterations != old.equilibrate_iterations) {
    fixed = "equilibrate_iterations";
  }
  if (settings.kkt_backend != old.kkt_backend) fixed = "kkt_backend";
  if (settings.soc_expansion_min_dim != old.soc_expansion_min_dim) {
    fixed = "soc_expansion_min_dim";
  }
  if (settings.eliminate_bounds != old.eliminate_bounds) {
    fixed = "eliminate_bounds";
  }
  if (settings.condense_socs != old.condense_socs) fixed = "condense_socs";
  if (fixed) {
    return bad(std::string("UpdateSettings: Settings.") + fixed +
               " shapes the KKT system and cannot change after Setup() "
               "(call Setup() again)");
  }
  im.settings = settings;
  // The static regularisation is compared and applied at the next Solve().
  im.kkt.SetNumericOptions(
      settings.dynamic_regularization_eps,
      settings.dynamic_regularization_delta, settings.refinement_steps,
      settings.refinement_abs_tol, settings.refinement_rel_tol);
  if (im.info.history.capacity() <
      static_cast<size_t>(settings.max_iterations) + 1) {
    im.info.history.reserve(settings.max_iterations + 1);
  }
  return Status::kUnsolved;
}

Status Solver::SetWarmStart(const Solution& start, double weight) {
  Impl& im = *impl_;
  auto bad = [&im](const char* msg) {
    im.info.status = Status::kInvalidInput;
    im.info.message = msg;
    return Status::kInvalidInput;
  };
  if (!im.ready) return bad("SetWarmStart: Setup() has not succeeded");
  if (!(weight >= 0.0 && weight < 1.0)) {
    return bad("SetWarmStart: weight must be in [0, 1)");
  }
  if (start.x.size() != im.n || start.y.size() != im.p ||
      start.z.size() != im.m || start.s.size() != im.m ||
      !start.x.allFinite() || !start.y.allFinite() || !start.z.allFinite() ||
      !start.s.allFinite()) {
    return bad("SetWarmStart: x, y, z, s must be finite with sizes n, p, m, m");
  }
  // Roundoff on the boundary is allowed: the cold start's share moves the
  // combination inside.
  auto in_cone = [&im](const Vec& v) {
    return im.cones.Margin(v.data()) >=
           -1e-9 * std::max(1.0, v.lpNorm<Eigen::Infinity>());
  };
  if (im.m > 0 && (!in_cone(start.s) || !in_cone(start.z))) {
    return bad("SetWarmStart: s and z must lie in the cone");
  }
  im.warm_x = start.x;
  im.warm_z.head(im.p) = start.y;
  im.warm_z.tail(im.m) = start.z;
  im.warm_s = start.s;
  im.warm_weight = weight;
  im.warm_pending = weight > 0.0;
  return Status::kUnsolved;
}

Status Solver::UpdateLinearCost(const Eigen::VectorXd& q) {
  Impl& im = *impl_;
  if (!im.ready || q.size() != im.n || !q.allFinite()) {
    im.info.status = Status::kInvalidInput;
    im.info.message = "UpdateLinearCost: q must be finite with size n";
    return im.info.status;
  }
  im.q = q;
  im.data_dirty = true;
  return Status::kUnsolved;
}

Status Solver::UpdateEqualityRhs(const Eigen::VectorXd& b) {
  Impl& im = *impl_;
  if (!im.ready || b.size() != im.p || !b.allFinite()) {
    im.info.status = Status::kInvalidInput;
    im.info.message = "UpdateEqualityRhs: b must be finite with size p";
    return im.info.status;
  }
  im.bhat.head(im.p) = b;
  im.data_dirty = true;
  return Status::kUnsolved;
}

Status Solver::UpdateConeRhs(const Eigen::VectorXd& h) {
  Impl& im = *impl_;
  if (!im.ready || h.size() != im.m || !h.allFinite()) {
    im.info.status = Status::kInvalidInput;
    im.info.message = "UpdateConeRhs: h must be finite with size m";
    return im.info.status;
  }
  im.bhat.tail(im.m) = h;
  im.data_dirty = true;
  return Status::kUnsolved;
}

Status Solver::UpdateMatrices(const SparseMatrix& P, const SparseMatrix& A,
                              const SparseMatrix& G) {
  Impl& im = *impl_;
  auto bad = [&im](const char* msg) {
    im.info.status = Status::kInvalidInput;
    im.info.message = msg;
    return Status::kInvalidInput;
  };
  if (!im.ready) return bad("UpdateMatrices: Setup() has not succeeded");
  const bool p_empty = P.rows() == 0 && im.P_user_pattern.nonZeros() == 0;
  if (!p_empty && !SamePattern(P, im.P_user_pattern)) {
    return bad(
        "UpdateMatrices: P must have the sparsity pattern given at "
        "Setup() (compressed)");
  }
  const bool a_empty = A.rows() == 0 && im.A_user_pattern.nonZeros() == 0;
  if (!a_empty && !SamePattern(A, im.A_user_pattern)) {
    return bad(
        "UpdateMatrices: A must have the sparsity pattern given at "
        "Setup() (compressed)");
  }
  if (!SamePattern(G, im.G_user_pattern)) {
    return bad(
        "UpdateMatrices: G must have the sparsity pattern given at "
        "Setup() (compressed)");
  }
  for (int k = 0; k < P.nonZeros(); ++k) {
    if (!std::isfinite(P.valuePtr()[k]))
      return bad("UpdateMatrices: P not finite");
  }
  for (int k = 0; k < A.nonZeros(); ++k) {
    if (!std::isfinite(A.valuePtr()[k]))
      return bad("UpdateMatrices: A not finite");
  }
  for (int k = 0; k < G.nonZeros(); ++k) {
    if (!std::isfinite(G.valuePtr()[k]))
      return bad("UpdateMatrices: G not finite");
  }
  if (!p_empty) {
    for (int k = 0; k < P.nonZeros(); ++k) {
      if (im.p_map[k] >= 0) im.P_up.valuePtr()[im.p_map[k]] = P.valuePtr()[k];
    }
  }
  if (!a_empty) {
    for (int k = 0; k < A.nonZeros(); ++k) {
      im.Ahat.valuePtr()[im.a_map[k]] = A.valuePtr()[k];
    }
  }
  for (int k = 0; k < G.nonZeros(); ++k) {
    im.Ahat.valuePtr()[im.g_map[k]] = G.valuePtr()[k];
  }
  im.data_dirty = true;
  return Status::kUnsolved;
}

void Solver::SetCancelCallback(std::function<bool()> should_cancel) {
  impl_->cancel = std::move(should_cancel);
}

const Solution& Solver::solution() const { return impl_->sol; }
const Info& Solver::info() const { return impl_->info; }

}  // namespace vertiplan::conic
