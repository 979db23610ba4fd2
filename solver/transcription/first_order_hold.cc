#include "solver/transcription/first_order_hold.h"

#include <algorithm>
#include <cmath>

namespace vertiplan::transcription {
namespace {

// Boolean closure: entries of exp(A) that can be nonzero, given A's pattern.
Eigen::MatrixXi Closure(const Eigen::MatrixXi& a) {
  const int n = static_cast<int>(a.rows());
  Eigen::MatrixXi c = Eigen::MatrixXi::Identity(n, n);
  for (int it = 0; it < n; ++it) {
    const Eigen::MatrixXi next =
        ((c + (c * a)).array() > 0).cast<int>().matrix();
    if (next == c) break;
    c = next;
  }
  return c;
}

}  // namespace

FirstOrderHold::FirstOrderHold(const ocp::MultiPhaseProblem& problem,
                               const Mesh& mesh,
                               const FirstOrderHoldOptions& options)
    : Transcription(problem, mesh),
      opt_(options),
      substeps_(std::max(1, options.substeps)) {
  for (int p = 0; p < layout_.num_phases(); ++p) {
    const int nx = layout_.nx(p), nu = layout_.nu(p), n = layout_.num_nodes(p);
    const int na = nxa(p);
    const Eigen::MatrixXi phi = Closure(pattern_A_[p]);
    pattern_Phi_.push_back(phi);
    pattern_Bu_.push_back(((phi * pattern_B_[p]).array() > 0).cast<int>());
    Interval blank{Eigen::VectorXd::Zero(na), Eigen::MatrixXd::Zero(na, nx),
                   Eigen::MatrixXd::Zero(na, nu), Eigen::MatrixXd::Zero(na, nu),
                   Eigen::VectorXd::Zero(na)};
    iv_.emplace_back(n, blank);
    path_offset_.push_back(num_path_rows_);
    if (opt_.ctcs) num_path_rows_ += n - 1;
    std::vector<double> margin(n, 0.0);
    const double sigma = problem.phases[p].duration.guess;
    for (int i = 1; i < n && sigma > 0.0; ++i) {
      const double t = sigma * (mesh.tau[p][i] - mesh.tau[p][i - 1]);
      if (t > 0.0) {
        margin[i] =
            opt_.ctcs_margin_fraction * std::sqrt(opt_.ctcs_epsilon / t);
      }
    }
    margin_.push_back(std::move(margin));
    const int ny = na + na * nx + 2 * na * nu + na;
    Work w;
    for (auto* v : {&w.y, &w.k1, &w.k2, &w.k3, &w.k4, &w.tmp}) {
      *v = Eigen::VectorXd::Zero(ny);
    }
    w.f = Eigen::VectorXd::Zero(na);
    w.u = Eigen::VectorXd::Zero(nu);
    w.A = Eigen::MatrixXd::Zero(na, nx);
    w.B = Eigen::MatrixXd::Zero(na, nu);
    work_.push_back(std::move(w));
  }
}

// y = [x_aug (na), Phi (na x nx), Bm (na x nu), Bp (na x nu), S (na)], with
// x_aug = [x; v] when ctcs. The violation v depends on x only, so its
// sensitivities follow from the same variational equations with the extra
// Jacobian row dv'/dx.
void FirstOrderHold::Rhs(int p, double sigma, double lam,
                         ocp::ConstVectorRef um, ocp::ConstVectorRef up,
                         const Eigen::VectorXd& y, Eigen::VectorXd& dy,
                         bool full, Work& w) const {
  const ocp::Phase& ph = problem_->phases[p];
  const int nx = layout_.nx(p), nu = layout_.nu(p), na = nxa(p);
  w.u = (1.0 - lam) * um + lam * up;
  if (full) {
    ph.model->Linearize(y.head(nx), w.u, ph.parameters, w.f.head(nx),
                        w.A.topRows(nx), w.B.topRows(nx));
  } else {
    ph.model->Evaluate(y.head(nx), w.u, ph.parameters, w.f.head(nx));
  }
  if (opt_.ctcs) {
    double v = 0.0;
    w.A.row(nx).setZero();
    w.B.row(nx).setZero();
    const int s0 = layout_.state(p, 0);
    for (int j = 0; j < nx; ++j) {
      const double sc = scale_[s0 + j];
      const double hi = (y[j] - ph.state_upper[j]) / sc + w.margin;
      const double lo = (ph.state_lower[j] - y[j]) / sc + w.margin;
      if (std::isfinite(hi) && hi > 0.0) {
        v += hi * hi;
        w.A(nx, j) += 2.0 * hi / sc;
      }
      if (std::isfinite(lo) && lo > 0.0) {
        v += lo * lo;
        w.A(nx, j) -= 2.0 * lo / sc;
      }
    }
    w.f[nx] = v;
  }
  dy.head(na) = sigma * w.f;
  if (!full) return;
  int o = na;
  Eigen::Map<const Eigen::MatrixXd> Phi(y.data() + o, na, nx);
  Eigen::Map<Eigen::MatrixXd> dPhi(dy.data() + o, na, nx);
  // Only the x rows of Phi feed back (v does not enter the dynamics).
  dPhi.noalias() = sigma * w.A * Phi.topRows(nx);
  o += na * nx;
  Eigen::Map<const Eigen::MatrixXd> Bm(y.data() + o, na, nu);
  Eigen::Map<Eigen::MatrixXd> dBm(dy.data() + o, na, nu);
  dBm.noalias() = sigma * w.A * Bm.topRows(nx);
  dBm += (sigma * (1.0 - lam)) * w.B;
  o += na * nu;
  Eigen::Map<const Eigen::MatrixXd> Bp(y.data() + o, na, nu);
  Eigen::Map<Eigen::MatrixXd> dBp(dy.data() + o, na, nu);
  dBp.noalias() = sigma * w.A * Bp.topRows(nx);
  dBp += (sigma * lam) * w.B;
  o += na * nu;
  Eigen::Map<const Eigen::VectorXd> S(y.data() + o, na);
  Eigen::Map<Eigen::VectorXd> dS(dy.data() + o, na);
  dS.noalias() = sigma * w.A * S.head(nx);
  dS += w.f;
}

void FirstOrderHold::Propagate(int p, const Eigen::VectorXd& z, int i,
                               bool full, Work& w) const {
  const int nx = layout_.nx(p), nu = layout_.nu(p), na = nxa(p);
  const double sigma = z[layout_.duration(p)];
  const double dtau = mesh_.tau[p][i] - mesh_.tau[p][i - 1];
  const ocp::ConstVectorRef um = z.segment(layout_.control(p, i - 1), nu);
  const ocp::ConstVectorRef up = z.segment(layout_.control(p, i), nu);
  const int ny = full ? static_cast<int>(w.y.size()) : na;
  w.margin = margin_[p][i];
  w.y.setZero();
  w.y.head(nx) = z.segment(layout_.state(p, i - 1), nx);
  if (full) {
    Eigen::Map<Eigen::MatrixXd>(w.y.data() + na, na, nx)
        .topRows(nx)
        .setIdentity();
  }
  const double h = dtau / substeps_;
  auto seg = [&](Eigen::VectorXd& v) { return v.head(ny); };
  for (int s = 0; s < substeps_; ++s) {
    const double l0 = static_cast<double>(s) / substeps_;
    const double lh = (s + 0.5) / substeps_;
    const double l1 = static_cast<double>(s + 1) / substeps_;
    Rhs(p, sigma, l0, um, up, w.y, w.k1, full, w);
    seg(w.tmp) = seg(w.y) + 0.5 * h * seg(w.k1);
    Rhs(p, sigma, lh, um, up, w.tmp, w.k2, full, w);
    seg(w.tmp) = seg(w.y) + 0.5 * h * seg(w.k2);
    Rhs(p, sigma, lh, um, up, w.tmp, w.k3, full, w);
    seg(w.tmp) = seg(w.y) + h * seg(w.k3);
    Rhs(p, sigma, l1, um, up, w.tmp, w.k4, full, w);
    seg(w.y) +=
        (h / 6.0) * (seg(w.k1) + 2.0 * seg(w.k2) + 2.0 * seg(w.k3) + seg(w.k4));
  }
}

void FirstOrderHold::Linearize(const Eigen::VectorXd& z) {
  for (int p = 0; p < layout_.num_phases(); ++p) {
    const int nx = layout_.nx(p), nu = layout_.nu(p), na = nxa(p);
    Work& w = work_[p];
    for (int i = 1; i < layout_.num_nodes(p); ++i) {
      Propagate(p, z, i, true, w);
      Interval& d = iv_[p][i];
      int o = 0;
      d.F = w.y.segment(o, na);
      o += na;
      d.Phi = Eigen::Map<const Eigen::MatrixXd>(w.y.data() + o, na, nx);
      o += na * nx;
      d.Bm = Eigen::Map<const Eigen::MatrixXd>(w.y.data() + o, na, nu);
      o += na * nu;
      d.Bp = Eigen::Map<const Eigen::MatrixXd>(w.y.data() + o, na, nu);
      o += na * nu;
      d.S = w.y.segment(o, na);
    }
  }
}

void FirstOrderHold::EmitLinearizedDefects(
    const Eigen::VectorXd& zbar, int row_offset, EntrySink& sink,
    Eigen::Ref<Eigen::VectorXd> rhs) const {
  for (int p = 0; p < layout_.num_phases(); ++p) {
    const int nx = layout_.nx(p), nu = layout_.nu(p);
    const int ds = layout_.duration(p);
    const Eigen::MatrixXi& pp = pattern_Phi_[p];
    const Eigen::MatrixXi& pb = pattern_Bu_[p];
    for (int i = 1; i < layout_.num_nodes(p); ++i) {
      const Interval& d = iv_[p][i];
      const int xm = layout_.state(p, i - 1), xp = layout_.state(p, i);
      const int um = layout_.control(p, i - 1), up = layout_.control(p, i);
      for (int r = 0; r < nx; ++r) {
        const int row = row_offset + defect_row(p, i) + r;
        double b = d.F[r] - d.S[r] * zbar[ds];
        for (int c = 0; c < nx; ++c) {
          if (!pp(r, c)) continue;
          sink.Add(row, xm + c, -d.Phi(r, c));
          b -= d.Phi(r, c) * zbar[xm + c];
        }
        for (int c = 0; c < nu; ++c) {
          if (!pb(r, c)) continue;
          sink.Add(row, um + c, -d.Bm(r, c));
          b -= d.Bm(r, c) * zbar[um + c];
        }
        sink.Add(row, xp + r, 1.0);
        for (int c = 0; c < nu; ++c) {
          if (!pb(r, c)) continue;
          sink.Add(row, up + c, -d.Bp(r, c));
          b -= d.Bp(r, c) * zbar[up + c];
        }
        sink.Add(row, ds, -d.S[r]);
        rhs[row - row_offset] = b;
      }
    }
  }
}

void FirstOrderHold::EmitLinearizedPathRows(
    const Eigen::VectorXd& zbar, int row_offset, EntrySink& sink,
    Eigen::Ref<Eigen::VectorXd> rhs) const {
  if (!opt_.ctcs) return;
  const bool root = opt_.ctcs_root;
  const double k = root ? opt_.ctcs_root_row_scale : opt_.ctcs_row_scale;
  const double eps = root ? std::sqrt(opt_.ctcs_epsilon) : opt_.ctcs_epsilon;
  for (int p = 0; p < layout_.num_phases(); ++p) {
    const int nx = layout_.nx(p), nu = layout_.nu(p);
    const int ds = layout_.duration(p);
    for (int i = 1; i < layout_.num_nodes(p); ++i) {
      const Interval& d = iv_[p][i];
      const int xm = layout_.state(p, i - 1);
      const int um = layout_.control(p, i - 1), up = layout_.control(p, i);
      const int row = row_offset + path_row(p, i);
      // k (w + dw (z - zbar) - eps) <= 0 with w = v or sqrt(v), all
      // sensitivities kept (the pattern is fixed: zeros are emitted as such).
      // d sqrt(v) = dv / (2 sqrt(v)) stays bounded as v -> 0 (dv is linear
      // in the violation); at v = 0 exactly dv = 0 too.
      const double v = std::max(d.F[nx], 0.0);
      const double w = root ? std::sqrt(v) : v;
      const double g = root ? (w > 0.0 ? k / (2.0 * w) : 0.0) : k;
      double b = k * (eps - w) + g * d.S[nx] * zbar[ds];
      for (int c = 0; c < nx; ++c) {
        sink.Add(row, xm + c, g * d.Phi(nx, c));
        b += g * d.Phi(nx, c) * zbar[xm + c];
      }
      for (int c = 0; c < nu; ++c) {
        sink.Add(row, um + c, g * d.Bm(nx, c));
        b += g * d.Bm(nx, c) * zbar[um + c];
        sink.Add(row, up + c, g * d.Bp(nx, c));
        b += g * d.Bp(nx, c) * zbar[up + c];
      }
      sink.Add(row, ds, g * d.S[nx]);
      rhs[row - row_offset] = b;
    }
  }
}

void FirstOrderHold::Defects(const Eigen::VectorXd& z,
                             Eigen::Ref<Eigen::VectorXd> d) const {
  for (int p = 0; p < layout_.num_phases(); ++p) {
    const int nx = layout_.nx(p);
    Work& w = work_[p];
    for (int i = 1; i < layout_.num_nodes(p); ++i) {
      Propagate(p, z, i, false, w);
      d.segment(defect_row(p, i), nx) =
          z.segment(layout_.state(p, i), nx) - w.y.head(nx);
    }
  }
}

void FirstOrderHold::PathRows(const Eigen::VectorXd& z,
                              Eigen::Ref<Eigen::VectorXd> g) const {
  if (!opt_.ctcs) return;
  for (int p = 0; p < layout_.num_phases(); ++p) {
    const int nx = layout_.nx(p);
    Work& w = work_[p];
    for (int i = 1; i < layout_.num_nodes(p); ++i) {
      Propagate(p, z, i, false, w);
      const double v = w.y[nx];
      g[path_row(p, i)] =
          opt_.ctcs_root
              ? opt_.ctcs_root_row_scale *
                    (std::sqrt(std::max(v, 0.0)) - std::sqrt(opt_.ctcs_epsilon))
              : opt_.ctcs_row_scale * (v - opt_.ctcs_epsilon);
    }
  }
}

}  // namespace vertiplan::transcription
