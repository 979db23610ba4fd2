#include "solver/scp/ptr.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>

#include "solver/conic/solver.h"
#include "solver/scp/stop_request.h"
#include "solver/scp/triplet_slots.h"
#include "solver/transcription/foh.h"

namespace vertiplan::scp {
namespace {

using Clock = std::chrono::steady_clock;
using transcription::VariableLayout;

double Seconds(Clock::time_point a, Clock::time_point b) {
  return std::chrono::duration<double>(b - a).count();
}

bool Finite(double v) { return std::isfinite(v); }

// The convex subproblem in scaled variables: [zhat | dynamics virtual
// controls (v+, v-) | continuous-time slacks]. Emits entries in a fixed
// order: triplets on the first call, values into recorded slots afterwards.
class PtrSubproblem {
 public:
  PtrSubproblem(const ocp::MultiPhaseProblem& prob,
                const transcription::Mesh& mesh, const PtrOptions& opt, int nh)
      : prob_(prob),
        mesh_(mesh),
        opt_(opt),
        lay_(prob, mesh),
        nh_(nh),
        wvc_(opt.virtual_control_weight),
        wtr_(opt.trust_region_weight) {
    nz_ = lay_.size();
    scale_.resize(nz_);
    for (int p = 0; p < lay_.num_phases(); ++p) {
      const ocp::Phase& ph = prob.phases[p];
      for (int k = 0; k < lay_.num_nodes(p); ++k) {
        for (int j = 0; j < lay_.nx(p); ++j) {
          scale_[lay_.state(p, k) + j] =
              ph.state_scale.size() ? ph.state_scale[j] : 1.0;
        }
        for (int j = 0; j < lay_.nu(p); ++j) {
          scale_[lay_.control(p, k) + j] =
              ph.control_scale.size() ? ph.control_scale[j] : 1.0;
        }
      }
      scale_[lay_.duration(p)] = ph.duration_scale;
    }
    int nvd = 0, nvc = 0;
    vd_offset_.resize(lay_.num_phases());
    vc_offset_.resize(lay_.num_phases());
    for (int p = 0; p < lay_.num_phases(); ++p) {
      vd_offset_[p] = nz_ + nvd;
      nvd += 2 * lay_.nx(p) * (lay_.num_nodes(p) - 1);
    }
    for (int p = 0; p < lay_.num_phases(); ++p) {
      vc_offset_[p] = nz_ + nvd + nvc;
      nvc += nh_ * (lay_.num_nodes(p) - 1);
    }
    nvd_ = nvd;
    nvc_ = nvc;
    // Scratch for the nonconvex rows' derivatives, sized once: Emit runs
    // every iteration and must not allocate.
    for (int p = 0; p < lay_.num_phases(); ++p) {
      const ocp::Phase& ph = prob.phases[p];
      for (const auto& nc : ph.nonconvex_constraints) {
        NonconvexScratch w;
        w.x.resize(lay_.nx(p));
        w.u.resize(lay_.nu(p));
        w.p.resize(ph.parameters.size());
        w.g.resize(nc->size());
        w.lower = nc->lower();
        w.upper = nc->upper();
        nonconvex_.push_back(std::move(w));
      }
    }
  }

  const VariableLayout& layout() const { return lay_; }
  const Eigen::VectorXd& scale() const { return scale_; }
  int num_z() const { return nz_; }
  const conic::Problem& qp() const { return qp_; }
  double virtual_control_weight() const { return wvc_; }
  // Takes effect at the next Assemble (only q changes: the pattern is kept).
  void set_virtual_control_weight(double w) { wvc_ = w; }
  double trust_region_weight() const { return wtr_; }
  void set_trust_region_weight(double w) { wtr_ = w; }

  // iv[p][k]: discretisation of interval k of phase p about zbar.
  void Assemble(
      const Eigen::VectorXd& zbar,
      const std::vector<std::vector<transcription::FohInterval>>& iv) {
    const int n = nz_ + nvd_ + nvc_;
    cursor_P_ = cursor_A_ = cursor_G_ = row_A_ = row_G_ = 0;
    if (!assembled_) {
      qp_.q = Eigen::VectorXd::Zero(n);
      qp_.objective_constant = 0.0;
      Emit(zbar, iv, true);
      qp_.P.resize(n, n);
      qp_.P.setFromTriplets(trip_P_.begin(), trip_P_.end());
      qp_.A.resize(row_A_, n);
      qp_.A.setFromTriplets(trip_A_.begin(), trip_A_.end());
      qp_.G.resize(row_G_, n);
      qp_.G.setFromTriplets(trip_G_.begin(), trip_G_.end());
      qp_.b = Eigen::Map<Eigen::VectorXd>(b_.data(), b_.size());
      qp_.h = Eigen::Map<Eigen::VectorXd>(h_.data(), h_.size());
      slot_P_ = TripletSlots(qp_.P, trip_P_);
      slot_A_ = TripletSlots(qp_.A, trip_A_);
      slot_G_ = TripletSlots(qp_.G, trip_G_);
      qp_.cones.nonnegative = row_G_;
      qp_.cones.soc.clear();
      assembled_ = true;
    } else {
      std::fill_n(qp_.P.valuePtr(), qp_.P.nonZeros(), 0.0);
      std::fill_n(qp_.A.valuePtr(), qp_.A.nonZeros(), 0.0);
      std::fill_n(qp_.G.valuePtr(), qp_.G.nonZeros(), 0.0);
      qp_.q.setZero();
      qp_.objective_constant = 0.0;
      Emit(zbar, iv, false);
    }
  }

  void Extract(const Eigen::VectorXd& x, Eigen::VectorXd& z) const {
    z = x.head(nz_).cwiseProduct(scale_);
  }
  double VirtualControl(const Eigen::VectorXd& x) const {
    return x.segment(nz_, nvd_ + nvc_).cwiseAbs().sum();
  }
  // The largest virtual-control entry of x and where it sits.
  PtrVirtualControlPeak Peak(const Eigen::VectorXd& x) const {
    PtrVirtualControlPeak peak;
    for (int p = 0; p < lay_.num_phases(); ++p) {
      const int nx = lay_.nx(p);
      for (int k = 0; k + 1 < lay_.num_nodes(p); ++k) {
        for (int r = 0; r < nx; ++r) {
          const int v = vd_offset_[p] + 2 * (k * nx + r);
          const double a = std::abs(x[v] - x[v + 1]);
          if (a > peak.value) peak = {a, p, k, r, false};
        }
        for (int r = 0; r < nh_; ++r) {
          const double a = std::abs(x[vc_offset_[p] + nh_ * k + r]);
          if (a > peak.value) peak = {a, p, k, r, true};
        }
      }
    }
    return peak;
  }
  double TrustRegion(const Eigen::VectorXd& x,
                     const Eigen::VectorXd& zbar) const {
    return (x.head(nz_) - zbar.cwiseQuotient(scale_)).squaredNorm();
  }

 private:
  void P(int i, int j, double v) {
    if (i > j) std::swap(i, j);
    Put(&qp_.P, &trip_P_, &slot_P_, &cursor_P_, i, j, v);
  }
  void A(int r, int c, double v) {
    Put(&qp_.A, &trip_A_, &slot_A_, &cursor_A_, r, c, v);
  }
  void G(int r, int c, double v) {
    Put(&qp_.G, &trip_G_, &slot_G_, &cursor_G_, r, c, v);
  }
  int EqRow(double rhs) { return Row(&b_, &qp_.b, &row_A_, rhs); }
  int InRow(double rhs) { return Row(&h_, &qp_.h, &row_G_, rhs); }
  void Put(conic::SparseMatrix* m, std::vector<Eigen::Triplet<double>>* trip,
           std::vector<int>* slots, int* cursor, int r, int c, double v) {
    if (!assembled_) {
      trip->emplace_back(r, c, v);
    } else {
      m->valuePtr()[(*slots)[(*cursor)++]] += v;
    }
  }
  int Row(std::vector<double>* list, Eigen::VectorXd* vec, int* row,
          double rhs) {
    if (!assembled_) {
      list->push_back(rhs);
    } else {
      (*vec)[*row] = rhs;
    }
    return (*row)++;
  }
  // lower <= sum coeff_c z_c <= upper (physical), as scaled inequality rows.
  template <class Coeffs>
  void Range(double lower, double upper, const Coeffs& coeffs, double m) {
    if (Finite(upper)) {
      const int r = InRow(upper / m);
      for (const auto& [c, v] : coeffs) G(r, c, v * scale_[c] / m);
    }
    if (Finite(lower)) {
      const int r = InRow(-lower / m);
      for (const auto& [c, v] : coeffs) G(r, c, -v * scale_[c] / m);
    }
  }

  void Emit(const Eigen::VectorXd& zbar,
            const std::vector<std::vector<transcription::FohInterval>>& iv,
            bool setup);

  const ocp::MultiPhaseProblem& prob_;
  const transcription::Mesh& mesh_;
  const PtrOptions& opt_;
  VariableLayout lay_;
  int nh_;
  double wvc_, wtr_;
  int nz_ = 0, nvd_ = 0, nvc_ = 0;
  std::vector<int> vd_offset_, vc_offset_;
  Eigen::VectorXd scale_;
  bool assembled_ = false;
  conic::Problem qp_;
  std::vector<Eigen::Triplet<double>> trip_P_, trip_A_, trip_G_;
  std::vector<int> slot_P_, slot_A_, slot_G_;
  std::vector<double> b_, h_;
  int cursor_P_ = 0, cursor_A_ = 0, cursor_G_ = 0, row_A_ = 0, row_G_ = 0;
  std::vector<std::pair<int, double>> coeffs_;
  Eigen::VectorXd gval_;
  struct NonconvexScratch {
    ocp::Ad1Vector x, u, p, g;
    Eigen::VectorXd lower, upper;
  };
  std::vector<NonconvexScratch> nonconvex_;  // phase by phase, in order
};

void PtrSubproblem::Emit(
    const Eigen::VectorXd& zbar,
    const std::vector<std::vector<transcription::FohInterval>>& iv,
    bool /*setup*/) {
  const Eigen::VectorXd& s = scale_;
  const PtrObjective& obj = opt_.objective;
  const double wtr = wtr_;
  const double wvc = wvc_;

  // ---- Objective: trust region (45) on every scaled variable.
  for (int c = 0; c < nz_; ++c) {
    const double zb = zbar[c] / s[c];
    P(c, c, 2.0 * wtr);
    qp_.q[c] += -2.0 * wtr * zb;
    qp_.objective_constant += wtr * zb * zb;
  }
  // (46)-(48) over distinct nodes.
  for (int p = 0; p < lay_.num_phases(); ++p) {
    for (int k = (p == 0 ? 0 : 1); k < lay_.num_nodes(p); ++k) {
      for (int j = 0; j < obj.state_square_weights.size(); ++j) {
        const double w = obj.state_square_weights[j];
        if (w == 0.0) continue;
        const int c = lay_.state(p, k) + j;
        P(c, c, 2.0 * w * s[c] * s[c]);
      }
      for (int j = 0; j < obj.control_square_weights.size(); ++j) {
        const double w = obj.control_square_weights[j];
        if (w == 0.0) continue;
        const int c = lay_.control(p, k) + j;
        P(c, c, 2.0 * w * s[c] * s[c]);
      }
    }
    for (int k = 0; k + 1 < lay_.num_nodes(p); ++k) {
      for (int j = 0; j < obj.control_difference_weights.size(); ++j) {
        const double w = obj.control_difference_weights[j];
        if (w == 0.0) continue;
        const int a = lay_.control(p, k) + j, b = lay_.control(p, k + 1) + j;
        P(a, a, 2.0 * w * s[a] * s[a]);
        P(b, b, 2.0 * w * s[b] * s[b]);
        P(a, b, -2.0 * w * s[a] * s[b]);
      }
    }
    qp_.q[lay_.duration(p)] += obj.time_weight * s[lay_.duration(p)];
  }
  for (int c = nz_; c < nz_ + nvd_ + nvc_; ++c) qp_.q[c] += wvc;

  // ---- Equalities: linearised dynamics (42) with virtual control.
  for (int p = 0; p < lay_.num_phases(); ++p) {
    const int nx = lay_.nx(p), nu = lay_.nu(p);
    const Eigen::VectorXd& tau = mesh_.tau[p];
    const int cs = lay_.duration(p);
    for (int k = 0; k + 1 < lay_.num_nodes(p); ++k) {
      const transcription::FohInterval& d = iv[p][k];
      const double dtau = tau[k + 1] - tau[k];
      const int x0 = lay_.state(p, k), x1 = lay_.state(p, k + 1);
      const int u0 = lay_.control(p, k), u1 = lay_.control(p, k + 1);
      for (int r = 0; r < nx; ++r) {
        const double m = s[x1 + r];
        const int row = EqRow(d.w[r] / m);
        A(row, x1 + r, 1.0);
        for (int j = 0; j < nx; ++j) A(row, x0 + j, -d.A(r, j) * s[x0 + j] / m);
        for (int j = 0; j < nu; ++j) {
          A(row, u0 + j, -d.Bm(r, j) * s[u0 + j] / m);
          A(row, u1 + j, -d.Bp(r, j) * s[u1 + j] / m);
        }
        A(row, cs, -d.z[r] * dtau * s[cs] / m);
        const int v = vd_offset_[p] + 2 * (k * nx + r);
        A(row, v, -1.0);
        A(row, v + 1, 1.0);
      }
    }
  }
  // Fixed boundary states.
  for (int p = 0; p < lay_.num_phases(); ++p) {
    const ocp::Phase& ph = prob_.phases[p];
    for (int end = 0; end < 2; ++end) {
      const ocp::BoundaryCondition& bc = end == 0 ? ph.initial : ph.final;
      const int k = end == 0 ? 0 : lay_.num_nodes(p) - 1;
      for (int j = 0; j < lay_.nx(p); ++j) {
        if (!bc.is_fixed(j)) continue;
        const int c = lay_.state(p, k) + j;
        A(EqRow(bc.lower[j] / s[c]), c, 1.0);
      }
    }
  }
  // Linkages and control continuity at junctions.
  for (const ocp::Linkage& l : prob_.linkages) {
    const int kend = lay_.num_nodes(l.from_phase) - 1;
    for (int j : l.states) {
      const int a = lay_.state(l.to_phase, 0) + j;
      const int b = lay_.state(l.from_phase, kend) + j;
      const double m = std::max(s[a], s[b]);
      const int row = EqRow(0.0);
      A(row, a, s[a] / m);
      A(row, b, -s[b] / m);
    }
    if (lay_.nu(l.from_phase) == lay_.nu(l.to_phase)) {
      for (int j = 0; j < lay_.nu(l.to_phase); ++j) {
        const int a = lay_.control(l.to_phase, 0) + j;
        const int b = lay_.control(l.from_phase, kend) + j;
        const double m = std::max(s[a], s[b]);
        const int row = EqRow(0.0);
        A(row, a, s[a] / m);
        A(row, b, -s[b] / m);
      }
    }
  }
  for (int p = 0; p < lay_.num_phases(); ++p) {
    const ocp::Duration& d = prob_.phases[p].duration;
    if (!d.is_fixed()) continue;
    const int c = lay_.duration(p);
    A(EqRow(d.lower / s[c]), c, 1.0);
  }

  // ---- Inequalities.
  const double inf = std::numeric_limits<double>::infinity();
  int scratch_base = 0;  // this phase's first entry of nonconvex_
  for (int p = 0; p < lay_.num_phases(); ++p) {
    const ocp::Phase& ph = prob_.phases[p];
    const int nx = lay_.nx(p), nu = lay_.nu(p), last = lay_.num_nodes(p) - 1;
    for (int k = 0; k <= last; ++k) {
      int scratch = scratch_base;
      for (int j = 0; j < nx; ++j) {
        const int c = lay_.state(p, k) + j;
        double lo = ph.state_lower[j], up = ph.state_upper[j];
        const ocp::BoundaryCondition* bc =
            k == 0 ? &ph.initial : (k == last ? &ph.final : nullptr);
        if (bc && bc->is_fixed(j)) continue;  // fixed: bounds do not apply
        if (bc) {
          lo = std::max(lo, bc->lower[j]);
          up = std::min(up, bc->upper[j]);
        }
        if (Finite(up)) G(InRow(up / s[c]), c, 1.0);
        if (Finite(lo)) G(InRow(-lo / s[c]), c, -1.0);
      }
      for (int j = 0; j < nu; ++j) {
        const int c = lay_.control(p, k) + j;
        if (Finite(ph.control_upper[j]))
          G(InRow(ph.control_upper[j] / s[c]), c, 1.0);
        if (Finite(ph.control_lower[j]))
          G(InRow(-ph.control_lower[j] / s[c]), c, -1.0);
      }
      const int xs = lay_.state(p, k), us = lay_.control(p, k);
      for (const ocp::LinearPathConstraint& lc : ph.linear_constraints) {
        for (int r = 0; r < lc.rows(); ++r) {
          coeffs_.clear();
          double m = 0.0;
          for (int j = 0; j < nx; ++j) {
            if (lc.Cx(r, j) != 0.0) {
              coeffs_.emplace_back(xs + j, lc.Cx(r, j));
              m = std::max(m, std::abs(lc.Cx(r, j)) * s[xs + j]);
            }
          }
          for (int j = 0; j < nu; ++j) {
            if (lc.Cu(r, j) != 0.0) {
              coeffs_.emplace_back(us + j, lc.Cu(r, j));
              m = std::max(m, std::abs(lc.Cu(r, j)) * s[us + j]);
            }
          }
          if (m == 0.0) continue;
          Range(lc.lower[r], lc.upper[r], coeffs_, m);
        }
      }
      // Nonconvex: g(zbar) + dg (z - zbar) in [lower, upper].
      for (const auto& nc : ph.nonconvex_constraints) {
        NonconvexScratch& w = nonconvex_[scratch++];
        const int ng = nc->size();
        const int n = nx + nu;
        for (int j = 0; j < nx; ++j) {
          w.x[j].value() = zbar[xs + j];
          w.x[j].derivatives() = ocp::Ad1Derivatives::Unit(n, j);
        }
        for (int j = 0; j < nu; ++j) {
          w.u[j].value() = zbar[us + j];
          w.u[j].derivatives() = ocp::Ad1Derivatives::Unit(n, nx + j);
        }
        for (int j = 0; j < w.p.size(); ++j) {
          w.p[j].value() = ph.parameters[j];
          w.p[j].derivatives() = ocp::Ad1Derivatives::Zero(n);
        }
        nc->Evaluate(w.x, w.u, w.p, w.g);
        const ocp::Ad1Vector& g = w.g;
        const Eigen::VectorXd& lo = w.lower;
        const Eigen::VectorXd& up = w.upper;
        for (int r = 0; r < ng; ++r) {
          coeffs_.clear();
          const auto& dg = g[r].derivatives();
          double lin0 = g[r].value(), m = 0.0;
          for (int j = 0; j < n; ++j) {
            const int c = j < nx ? xs + j : us + j - nx;
            const double v = dg.size() == n ? dg[j] : 0.0;
            coeffs_.emplace_back(c, v);
            lin0 -= v * zbar[c];
            m = std::max(m, std::abs(v) * s[c]);
          }
          if (m == 0.0) m = 1.0;
          // Both sides always emitted so that the pattern does not depend on
          // the reference (a side that is infinite is dropped for good).
          Range(Finite(lo[r]) ? lo[r] - lin0 : -inf,
                Finite(up[r]) ? up[r] - lin0 : inf, coeffs_, m);
        }
      }
    }
    scratch_base += static_cast<int>(ph.nonconvex_constraints.size());
    // Durations.
    const ocp::Duration& dur = ph.duration;
    if (!dur.is_fixed()) {
      const int c = lay_.duration(p);
      double lo = dur.lower, up = dur.upper;
      const double ratio = opt_.duration_step_ratio;
      if (ratio > 0.0 && zbar[c] > 0.0) {
        lo = std::max(lo, std::min(up, zbar[c] / ratio));
        up = std::min(up, std::max(lo, zbar[c] * ratio));
      }
      G(InRow(up / s[c]), c, 1.0);
      G(InRow(-lo / s[c]), c, -1.0);
    }
    // Continuous-time constraints (41), as  lin <= slack.
    if (nh_ > 0) {
      const Eigen::VectorXd& tau = mesh_.tau[p];
      const int cs = lay_.duration(p);
      for (int k = 0; k < last; ++k) {
        const transcription::FohInterval& d = iv[p][k];
        const double dtau = tau[k + 1] - tau[k];
        const int x0 = lay_.state(p, k), u0 = lay_.control(p, k),
                  u1 = lay_.control(p, k + 1);
        for (int r = 0; r < nh_; ++r) {
          const int row = InRow(-d.wc[r]);
          for (int j = 0; j < nx; ++j) G(row, x0 + j, d.Ac(r, j) * s[x0 + j]);
          for (int j = 0; j < nu; ++j) {
            G(row, u0 + j, d.Bcm(r, j) * s[u0 + j]);
            G(row, u1 + j, d.Bcp(r, j) * s[u1 + j]);
          }
          G(row, cs, d.zc[r] * dtau * s[cs]);
          G(row, vc_offset_[p] + k * nh_ + r, -1.0);
        }
      }
    }
  }
  for (const ocp::DurationConstraint& dc : prob_.duration_constraints) {
    coeffs_.clear();
    double m = 0.0;
    for (int p = 0; p < lay_.num_phases(); ++p) {
      if (dc.coefficients[p] == 0.0) continue;
      coeffs_.emplace_back(lay_.duration(p), dc.coefficients[p]);
      m = std::max(m, std::abs(dc.coefficients[p]) * s[lay_.duration(p)]);
    }
    if (m > 0.0) Range(dc.lower, dc.upper, coeffs_, m);
  }
  // Virtual controls and slacks are nonnegative.
  for (int c = nz_; c < nz_ + nvd_ + nvc_; ++c) G(InRow(0.0), c, -1.0);
}

}  // namespace

ocp::Trajectory PtrTrajectory(const ocp::MultiPhaseProblem& problem,
                              const VariableLayout& lay,
                              const transcription::Mesh& mesh,
                              const Eigen::VectorXd& z) {
  ocp::Trajectory t;
  t.control_interpolation = ocp::ControlInterpolation::kPiecewiseLinear;
  double t0 = problem.initial_time;
  for (int p = 0; p < lay.num_phases(); ++p) {
    ocp::PhaseTrajectory pt;
    const int n = lay.num_nodes(p);
    const double sigma = z[lay.duration(p)];
    pt.t = t0 + sigma * mesh.tau[p].array();
    pt.x.resize(lay.nx(p), n);
    pt.u.resize(lay.nu(p), n);
    for (int k = 0; k < n; ++k) {
      pt.x.col(k) = z.segment(lay.state(p, k), lay.nx(p));
      pt.u.col(k) = z.segment(lay.control(p, k), lay.nu(p));
    }
    t0 += sigma;
    t.phases.push_back(std::move(pt));
  }
  return t;
}

double PtrObjectiveValue(const ocp::MultiPhaseProblem& problem,
                         const VariableLayout& lay, const transcription::Mesh&,
                         const PtrObjective& obj, const Eigen::VectorXd& z) {
  double J = 0.0;
  for (int p = 0; p < lay.num_phases(); ++p) {
    J += obj.time_weight * z[lay.duration(p)];
    for (int k = (p == 0 ? 0 : 1); k < lay.num_nodes(p); ++k) {
      for (int j = 0; j < obj.state_square_weights.size(); ++j) {
        const double v = z[lay.state(p, k) + j];
        J += obj.state_square_weights[j] * v * v;
      }
      for (int j = 0; j < obj.control_square_weights.size(); ++j) {
        const double v = z[lay.control(p, k) + j];
        J += obj.control_square_weights[j] * v * v;
      }
    }
    for (int k = 0; k + 1 < lay.num_nodes(p); ++k) {
      for (int j = 0; j < obj.control_difference_weights.size(); ++j) {
        const double d =
            z[lay.control(p, k + 1) + j] - z[lay.control(p, k) + j];
        J += obj.control_difference_weights[j] * d * d;
      }
    }
  }
  (void)problem;
  return J;
}

PtrResult SolvePtr(const ocp::MultiPhaseProblem& prob,
                   const transcription::Mesh& mesh, const Eigen::VectorXd& z0,
                   const PtrOptions& opt, const PtrControl& control) {
  PtrResult res;
  const Clock::time_point t_start = Clock::now();
  std::string err = prob.Validate();
  if (err.empty()) err = mesh.Validate();
  if (err.empty() && mesh.num_phases() != prob.num_phases()) {
    err = "mesh: one tau vector per phase";
  }
  if (err.empty()) {
    const int nx = prob.phases[0].num_states(),
              nu = prob.phases[0].num_controls();
    err = opt.Validate(nx, nu);
    for (const auto& ph : prob.phases) {
      if (!err.empty()) break;
      if (ph.num_states() != nx || ph.num_controls() != nu) {
        err = "phase " + ph.name +
              ": xPTR needs the same state and control sizes in every phase";
      } else if (!ph.soc_constraints.empty()) {
        err = "phase " + ph.name +
              ": second-order-cone path constraints are not supported by xPTR";
      }
    }
  }
  VariableLayout lay;
  if (err.empty()) {
    lay = VariableLayout(prob, mesh);
    if (z0.size() != lay.size())
      err = "z0: size must equal the layout's variable count";
    else if (!z0.allFinite())
      err = "z0: must be finite";
  }
  if (!err.empty()) {
    res.status = Status::kInvalidInput;
    res.message = err;
    return res;
  }

  // Continuous-time constraints on the phase state bounds.
  std::vector<std::unique_ptr<transcription::StateBoxConstraint>> boxes;
  std::vector<std::unique_ptr<transcription::FohDiscretizer>> foh;
  // RK4 substeps per interval: fixed, or re-chosen at every discretisation
  // from the reference's interval lengths (an explicit step much longer than
  // the fastest mode's time constant is inaccurate, then unstable).
  std::vector<double> dtau_max(lay.num_phases());
  for (int p = 0; p < lay.num_phases(); ++p) {
    const Eigen::VectorXd& tau = mesh.tau[p];
    dtau_max[p] =
        (tau.tail(tau.size() - 1) - tau.head(tau.size() - 1)).maxCoeff();
  }
  auto substeps_for = [&](int p, double sigma) {
    if (opt.substeps > 0) return opt.substeps;
    const double n =
        std::ceil(std::abs(sigma) * dtau_max[p] / opt.max_substep_s);
    return std::isfinite(n) ? std::max(1, std::min(100000, static_cast<int>(n)))
                            : 1;
  };
  int substeps = substeps_for(0, z0[lay.duration(0)]);
  res.substeps = substeps;
  int nh = 0;
  for (int p = 0; p < lay.num_phases(); ++p) {
    const ocp::Phase& ph = prob.phases[p];
    const transcription::ContinuousConstraint* ct = nullptr;
    if (!opt.continuous_time_states.empty()) {
      const int m = static_cast<int>(opt.continuous_time_states.size());
      Eigen::VectorXd lo(m), up(m);
      for (int i = 0; i < m; ++i) {
        lo[i] = ph.state_lower[opt.continuous_time_states[i]];
        up[i] = ph.state_upper[opt.continuous_time_states[i]];
      }
      if (!lo.allFinite() || !up.allFinite()) {
        res.status = Status::kInvalidInput;
        res.message =
            "continuous_time_states: their state bounds must be finite";
        return res;
      }
      boxes.push_back(std::make_unique<transcription::StateBoxConstraint>(
          opt.continuous_time_states, lo, up));
      ct = boxes.back().get();
      nh = ct->size();
    }
    foh.push_back(std::make_unique<transcription::FohDiscretizer>(
        *ph.model, ph.parameters, substeps, ct));
  }

  PtrSubproblem sub(prob, mesh, opt, nh);
  const Eigen::VectorXd& sc = sub.scale();
  std::vector<std::vector<transcription::FohInterval>> iv(lay.num_phases());
  for (int p = 0; p < lay.num_phases(); ++p) iv[p].resize(lay.num_nodes(p) - 1);
  Eigen::VectorXd xk, uk, uk1;
  // Discretises about z into out; the max and the l1 sum of z's own scaled
  // defects (the l1 sum adds the continuous-time integrals: the nonlinear
  // counterpart of J_vc).
  struct Defects {
    double max = 0.0, l1 = 0.0;
  };
  auto discretize =
      [&](const Eigen::VectorXd& z,
          std::vector<std::vector<transcription::FohInterval>>* out) {
        Defects d;
        for (int p = 0; p < lay.num_phases(); ++p) {
          const double sigma = z[lay.duration(p)];
          foh[p]->set_substeps(substeps_for(p, sigma));
          if (p == 0) res.substeps = foh[p]->substeps();
          const Eigen::VectorXd& tau = mesh.tau[p];
          for (int k = 0; k + 1 < lay.num_nodes(p); ++k) {
            xk = z.segment(lay.state(p, k), lay.nx(p));
            uk = z.segment(lay.control(p, k), lay.nu(p));
            uk1 = z.segment(lay.control(p, k + 1), lay.nu(p));
            transcription::FohInterval& f = (*out)[p][k];
            foh[p]->Discretize(xk, uk, uk1, sigma * (tau[k + 1] - tau[k]), &f);
            const int x1 = lay.state(p, k + 1);
            for (int j = 0; j < lay.nx(p); ++j) {
              const double e = std::abs(f.x_end[j] - z[x1 + j]) / sc[x1 + j];
              d.max = std::max(d.max, e);
              d.l1 += e;
            }
            if (nh > 0) d.l1 += f.y_end.cwiseMax(0.0).sum();
          }
        }
        if (!std::isfinite(d.l1))
          d.max = d.l1 = std::numeric_limits<double>::infinity();
        return d;
      };
  std::vector<std::vector<transcription::FohInterval>> iv_trial = iv;

  conic::Solver solver;
  if (control.should_cancel) solver.SetCancelCallback(control.should_cancel);
  bool ready = false;
  Eigen::VectorXd zbar = z0, zhat(z0.size()), ztrial(z0.size());
  Status status = Status::kNotRun;
  std::string message;
  int stalled = 0;  // consecutive iterations with J_tr < eps_tr <= J_vc
  Clock::time_point t0 = Clock::now();
  Defects ref = discretize(zbar, &iv);
  double ref_objective =
      PtrObjectiveValue(prob, lay, mesh, opt.objective, zbar);
  res.timings.discretize_s += Seconds(t0, Clock::now());
  for (int it = 1; it <= opt.max_iterations; ++it) {
    if (StopRequested(control.should_cancel, control.deadline, it, &status,
                      &message)) {
      break;
    }
    PtrIteration rec;
    rec.iteration = it;
    rec.reference_defect = ref.max;
    if (!std::isfinite(ref.max)) {
      status = Status::kSubproblemFailed;
      message = "the reference trajectory's flow is not finite at iteration " +
                std::to_string(it);
      break;
    }
    t0 = Clock::now();
    sub.Assemble(zbar, iv);
    res.timings.assemble_s += Seconds(t0, Clock::now());
    t0 = Clock::now();
    const conic::Problem& qp = sub.qp();
    if (!ready) {
      if (solver.Setup(qp, opt.conic) == conic::Status::kInvalidInput) {
        status = Status::kSubproblemFailed;
        message =
            "conic setup rejected the subproblem: " + solver.info().message;
        break;
      }
      ready = true;
    } else {
      solver.UpdateMatrices(qp.P, qp.A, qp.G);
      solver.UpdateLinearCost(qp.q);
      solver.UpdateEqualityRhs(qp.b);
      solver.UpdateConeRhs(qp.h);
    }
    res.timings.conic_setup_s += Seconds(t0, Clock::now());
    t0 = Clock::now();
    const conic::Status st = solver.Solve();
    rec.subproblem_time_s = Seconds(t0, Clock::now());
    res.timings.conic_solve_s += rec.subproblem_time_s;
    rec.subproblem_status = st;
    rec.subproblem_iterations = solver.info().iterations;
    res.iterations = it;
    if (!conic::IsSolved(st)) {
      res.history.push_back(rec);
      status = FromConicStatus(st);
      message = "subproblem " + std::to_string(it) + ": " +
                std::string(conic::ToString(st)) + " (" +
                solver.info().message + ")";
      break;
    }
    const Eigen::VectorXd& x = solver.solution().x;
    sub.Extract(x, zhat);
    const double wvc = sub.virtual_control_weight();
    const double wtr = sub.trust_region_weight();
    rec.virtual_control = sub.VirtualControl(x);
    rec.trust_region = sub.TrustRegion(x, zbar);
    rec.objective = PtrObjectiveValue(prob, lay, mesh, opt.objective, zhat);
    rec.virtual_control_weight = wvc;
    rec.trust_region_weight = wtr;
    rec.total =
        rec.objective + wvc * rec.virtual_control + wtr * rec.trust_region;
    const bool converged =
        rec.virtual_control < opt.tolerance_virtual_control &&
        rec.trust_region < opt.tolerance_trust_region;
    // Extrapolation (50), then the candidate's own flow: the next reference,
    // and with the acceptance test its true merit. Not on the converged
    // step: the linearised defect of zbar + gamma (zhat - zbar) is
    // (1 - gamma) times the reference's, that of zhat only the remainder.
    if (converged) {
      ztrial = zhat;
    } else {
      ztrial = zbar + opt.extrapolation * (zhat - zbar);
    }
    t0 = Clock::now();
    const Defects trial = discretize(ztrial, &iv_trial);
    rec.discretize_time_s = Seconds(t0, Clock::now());
    res.timings.discretize_s += rec.discretize_time_s;
    const double trial_objective =
        PtrObjectiveValue(prob, lay, mesh, opt.objective, ztrial);
    bool accept = true;
    if (opt.acceptance_test && !converged) {
      const double merit_ref = ref_objective + wvc * ref.l1;
      const double merit_trial = std::isfinite(trial.l1)
                                     ? trial_objective + wvc * trial.l1
                                     : std::numeric_limits<double>::infinity();
      const double predicted =
          merit_ref - (rec.objective + wvc * rec.virtual_control);
      const double actual = merit_ref - merit_trial;
      // A predicted decrease at round-off level cannot be judged.
      const bool judgeable = predicted > 1e-9 * (1.0 + std::abs(merit_ref));
      rec.merit_ratio = judgeable ? actual / predicted : 1.0;
      if (!std::isfinite(rec.merit_ratio)) rec.merit_ratio = -1.0;
      double w = wtr;
      if (rec.merit_ratio < opt.acceptance_ratio) {
        accept = false;
        w *= opt.trust_region_growth;
      } else if (rec.merit_ratio < opt.acceptance_ratio_good) {
        w *= std::sqrt(opt.trust_region_growth);
      } else if (rec.merit_ratio > opt.acceptance_ratio_very_good) {
        w = std::max(opt.trust_region_weight,
                     w / std::sqrt(opt.trust_region_growth));
      }
      sub.set_trust_region_weight(std::min(w, opt.trust_region_weight_max));
    }
    rec.accepted = accept;
    res.history.push_back(rec);
    if (accept) {
      zbar.swap(ztrial);
      iv.swap(iv_trial);
      ref = trial;
      ref_objective = trial_objective;
      res.virtual_control = rec.virtual_control;
      res.virtual_control_peak = sub.Peak(x);
      res.trust_region = rec.trust_region;
      res.total_cost = rec.total;
    }
    if (!accept && wtr >= opt.trust_region_weight_max) {
      status = Status::kTrustRegionCollapsed;
      message = "step rejected at the largest trust-region weight (" +
                std::to_string(opt.trust_region_weight_max) +
                ") at iteration " + std::to_string(it) +
                ": no descent on the true merit";
      break;
    }
    if (converged) {
      status = Status::kConverged;
      message = "converged in " + std::to_string(it) + " iterations";
      break;
    }
    stalled = accept && rec.trust_region < opt.tolerance_trust_region &&
                      rec.virtual_control >= opt.tolerance_virtual_control
                  ? stalled + 1
                  : (accept ? 0 : stalled);
    if (stalled >= 2 && opt.stop_when_stalled) {
      status = Status::kMaxIterations;
      message = "stalled at iteration " + std::to_string(it) +
                ": the step converged (J_tr < eps_tr) but J_vc did not";
      break;
    }
    if (stalled >= 2 && opt.virtual_control_growth > 1.0) {
      sub.set_virtual_control_weight(std::min(
          opt.virtual_control_weight_max, wvc * opt.virtual_control_growth));
      stalled = 0;
    }
  }
  if (status == Status::kNotRun) {
    status = Status::kMaxIterations;
    message = "no convergence within " + std::to_string(opt.max_iterations) +
              " iterations";
  }
  res.status = status;
  res.message = message;
  res.virtual_control_weight = sub.virtual_control_weight();
  res.z = zbar;
  res.trajectory = PtrTrajectory(prob, lay, mesh, zbar);
  res.objective = ref_objective;
  res.max_defect = ref.max;
  res.trust_region_weight = sub.trust_region_weight();
  res.timings.total_s = Seconds(t_start, Clock::now());
  return res;
}

}  // namespace vertiplan::scp
