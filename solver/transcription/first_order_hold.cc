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
    iv_candidate_.emplace_back(n, blank);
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
    Work w;
    if (opt_.ctcs) {
      // Box-bound violations scaled by the state scale, summed into v.
      const ocp::Phase& ph = problem.phases[p];
      std::vector<int> idx;
      std::vector<double> lo, up, sc;
      const int s0 = layout_.state(p, 0);
      for (int j = 0; j < nx; ++j) {
        if (!std::isfinite(ph.state_lower[j]) &&
            !std::isfinite(ph.state_upper[j])) {
          continue;
        }
        idx.push_back(j);
        lo.push_back(ph.state_lower[j]);
        up.push_back(ph.state_upper[j]);
        sc.push_back(scale_[s0 + j]);
      }
      auto vec = [](const std::vector<double>& v) {
        return Eigen::VectorXd(
            Eigen::Map<const Eigen::VectorXd>(v.data(), v.size()));
      };
      w.box =
          std::make_unique<StateBoxConstraint>(idx, vec(lo), vec(up), vec(sc));
    }
    w.foh = std::make_unique<FohDiscretizer>(*problem.phases[p].model,
                                             problem.phases[p].parameters,
                                             substeps_, w.box.get());
    for (auto* v : {&w.xk, &w.x_end}) *v = Eigen::VectorXd::Zero(nx);
    for (auto* v : {&w.uk, &w.uk1}) *v = Eigen::VectorXd::Zero(nu);
    w.y_end = Eigen::VectorXd::Zero(w.foh->nh());
    work_.push_back(std::move(w));
  }
}

void FirstOrderHold::Propagate(int p, const Eigen::VectorXd& z, int i,
                               bool full, Work& w) const {
  const int nx = layout_.nx(p), nu = layout_.nu(p);
  const double sigma = z[layout_.duration(p)];
  const double dtau = mesh_.tau[p][i] - mesh_.tau[p][i - 1];
  w.xk = z.segment(layout_.state(p, i - 1), nx);
  w.uk = z.segment(layout_.control(p, i - 1), nu);
  w.uk1 = z.segment(layout_.control(p, i), nu);
  if (w.box) w.box->set_margin(margin_[p][i]);
  if (full) {
    w.foh->Discretize(w.xk, w.uk, w.uk1, sigma * dtau, &w.out);
    w.x_end = w.out.x_end;
    if (opt_.ctcs) w.y_end = w.out.y_end;
  } else {
    w.foh->Propagate(w.xk, w.uk, w.uk1, sigma * dtau, &w.x_end, &w.y_end);
  }
}

void FirstOrderHold::Linearize(const Eigen::VectorXd& z) {
  LinearizeInto(z, iv_, nullptr, nullptr);
}

void FirstOrderHold::EvaluateCandidate(const Eigen::VectorXd& z,
                                       Eigen::Ref<Eigen::VectorXd> d,
                                       Eigen::Ref<Eigen::VectorXd> g) {
  LinearizeInto(z, iv_candidate_, d.data(), opt_.ctcs ? g.data() : nullptr);
}

void FirstOrderHold::LinearizeInto(const Eigen::VectorXd& z,
                                   std::vector<std::vector<Interval>>& iv,
                                   double* dd, double* gg) {
  for (int p = 0; p < layout_.num_phases(); ++p) {
    const int nx = layout_.nx(p);
    Work& w = work_[p];
    for (int i = 1; i < layout_.num_nodes(p); ++i) {
      Propagate(p, z, i, true, w);
      const double dtau = mesh_.tau[p][i] - mesh_.tau[p][i - 1];
      const FohInterval& o = w.out;
      if (dd) {
        Eigen::Map<Eigen::VectorXd>(dd + defect_row(p, i), nx) =
            z.segment(layout_.state(p, i), nx) - o.x_end;
      }
      if (gg) gg[path_row(p, i)] = PathRowValue(o.y_end.sum());
      Interval& d = iv[p][i];
      // s = sigma dtau, so dF/dsigma = dtau dF/ds.
      d.F.head(nx) = o.x_end;
      d.Phi.topRows(nx) = o.A;
      d.Bm.topRows(nx) = o.Bm;
      d.Bp.topRows(nx) = o.Bp;
      d.S.head(nx) = dtau * o.z;
      if (!opt_.ctcs) continue;
      d.F[nx] = o.y_end.sum();
      d.Phi.row(nx) = o.Ac.colwise().sum();
      d.Bm.row(nx) = o.Bcm.colwise().sum();
      d.Bp.row(nx) = o.Bcp.colwise().sum();
      d.S[nx] = dtau * o.zc.sum();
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

void FirstOrderHold::Flow(const Eigen::VectorXd& z, double* d,
                          double* g) const {
  for (int p = 0; p < layout_.num_phases(); ++p) {
    const int nx = layout_.nx(p);
    Work& w = work_[p];
    for (int i = 1; i < layout_.num_nodes(p); ++i) {
      Propagate(p, z, i, false, w);
      if (d) {
        Eigen::Map<Eigen::VectorXd>(d + defect_row(p, i), nx) =
            z.segment(layout_.state(p, i), nx) - w.x_end;
      }
      if (g) g[path_row(p, i)] = PathRowValue(w.y_end.sum());
    }
  }
}

void FirstOrderHold::Defects(const Eigen::VectorXd& z,
                             Eigen::Ref<Eigen::VectorXd> d) const {
  Flow(z, d.data(), nullptr);
}

double FirstOrderHold::PathRowValue(double v) const {
  return opt_.ctcs_root
             ? opt_.ctcs_root_row_scale *
                   (std::sqrt(std::max(v, 0.0)) - std::sqrt(opt_.ctcs_epsilon))
             : opt_.ctcs_row_scale * (v - opt_.ctcs_epsilon);
}

void FirstOrderHold::PathRows(const Eigen::VectorXd& z,
                              Eigen::Ref<Eigen::VectorXd> g) const {
  if (opt_.ctcs) Flow(z, nullptr, g.data());
}

void FirstOrderHold::DefectsAndPathRows(const Eigen::VectorXd& z,
                                        Eigen::Ref<Eigen::VectorXd> d,
                                        Eigen::Ref<Eigen::VectorXd> g) const {
  Flow(z, d.data(), opt_.ctcs ? g.data() : nullptr);
}

}  // namespace vertiplan::transcription
