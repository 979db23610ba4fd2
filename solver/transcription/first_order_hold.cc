#include "solver/transcription/first_order_hold.h"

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
                               const Mesh& mesh, int substeps)
    : Transcription(problem, mesh), substeps_(std::max(1, substeps)) {
  for (int p = 0; p < layout_.num_phases(); ++p) {
    const int nx = layout_.nx(p), nu = layout_.nu(p), n = layout_.num_nodes(p);
    const Eigen::MatrixXi phi = Closure(pattern_A_[p]);
    pattern_Phi_.push_back(phi);
    pattern_Bu_.push_back(((phi * pattern_B_[p]).array() > 0).cast<int>());
    Interval blank{Eigen::VectorXd::Zero(nx), Eigen::MatrixXd::Zero(nx, nx),
                   Eigen::MatrixXd::Zero(nx, nu), Eigen::MatrixXd::Zero(nx, nu),
                   Eigen::VectorXd::Zero(nx)};
    iv_.emplace_back(n, blank);
    const int ny = nx + nx * nx + 2 * nx * nu + nx;
    Work w;
    for (auto* v : {&w.y, &w.k1, &w.k2, &w.k3, &w.k4, &w.tmp}) {
      *v = Eigen::VectorXd::Zero(ny);
    }
    w.f = Eigen::VectorXd::Zero(nx);
    w.u = Eigen::VectorXd::Zero(nu);
    w.A = Eigen::MatrixXd::Zero(nx, nx);
    w.B = Eigen::MatrixXd::Zero(nx, nu);
    work_.push_back(std::move(w));
  }
}

void FirstOrderHold::Rhs(int p, double sigma, double lam,
                         ocp::ConstVectorRef um, ocp::ConstVectorRef up,
                         const Eigen::VectorXd& y, Eigen::VectorXd& dy,
                         bool full, Work& w) const {
  const ocp::Phase& ph = problem_->phases[p];
  const int nx = layout_.nx(p), nu = layout_.nu(p);
  w.u = (1.0 - lam) * um + lam * up;
  if (!full) {
    ph.model->Evaluate(y.head(nx), w.u, ph.parameters, dy.head(nx));
    dy.head(nx) *= sigma;
    return;
  }
  ph.model->Linearize(y.head(nx), w.u, ph.parameters, w.f, w.A, w.B);
  dy.head(nx) = sigma * w.f;
  int o = nx;
  Eigen::Map<const Eigen::MatrixXd> Phi(y.data() + o, nx, nx);
  Eigen::Map<Eigen::MatrixXd> dPhi(dy.data() + o, nx, nx);
  dPhi.noalias() = sigma * w.A * Phi;
  o += nx * nx;
  Eigen::Map<const Eigen::MatrixXd> Bm(y.data() + o, nx, nu);
  Eigen::Map<Eigen::MatrixXd> dBm(dy.data() + o, nx, nu);
  dBm.noalias() = sigma * w.A * Bm;
  dBm += (sigma * (1.0 - lam)) * w.B;
  o += nx * nu;
  Eigen::Map<const Eigen::MatrixXd> Bp(y.data() + o, nx, nu);
  Eigen::Map<Eigen::MatrixXd> dBp(dy.data() + o, nx, nu);
  dBp.noalias() = sigma * w.A * Bp;
  dBp += (sigma * lam) * w.B;
  o += nx * nu;
  Eigen::Map<const Eigen::VectorXd> S(y.data() + o, nx);
  Eigen::Map<Eigen::VectorXd> dS(dy.data() + o, nx);
  dS.noalias() = sigma * w.A * S;
  dS += w.f;
}

void FirstOrderHold::Propagate(int p, const Eigen::VectorXd& z, int i,
                               bool full, Work& w) const {
  const int nx = layout_.nx(p), nu = layout_.nu(p);
  const double sigma = z[layout_.duration(p)];
  const double dtau = mesh_.tau[p][i] - mesh_.tau[p][i - 1];
  const ocp::ConstVectorRef um = z.segment(layout_.control(p, i - 1), nu);
  const ocp::ConstVectorRef up = z.segment(layout_.control(p, i), nu);
  const int ny = full ? static_cast<int>(w.y.size()) : nx;
  w.y.setZero();
  w.y.head(nx) = z.segment(layout_.state(p, i - 1), nx);
  if (full) {
    Eigen::Map<Eigen::MatrixXd>(w.y.data() + nx, nx, nx).setIdentity();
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
    const int nx = layout_.nx(p), nu = layout_.nu(p);
    Work& w = work_[p];
    for (int i = 1; i < layout_.num_nodes(p); ++i) {
      Propagate(p, z, i, true, w);
      Interval& d = iv_[p][i];
      int o = 0;
      d.F = w.y.segment(o, nx);
      o += nx;
      d.Phi = Eigen::Map<const Eigen::MatrixXd>(w.y.data() + o, nx, nx);
      o += nx * nx;
      d.Bm = Eigen::Map<const Eigen::MatrixXd>(w.y.data() + o, nx, nu);
      o += nx * nu;
      d.Bp = Eigen::Map<const Eigen::MatrixXd>(w.y.data() + o, nx, nu);
      o += nx * nu;
      d.S = w.y.segment(o, nx);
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

}  // namespace vertiplan::transcription
