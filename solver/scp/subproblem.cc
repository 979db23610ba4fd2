#include "solver/scp/subproblem.h"

#include <algorithm>
#include <cmath>

#include "solver/scp/triplet_slots.h"

namespace vertiplan::scp {
namespace {

bool Finite(double v) { return std::isfinite(v); }

}  // namespace

Subproblem::Subproblem(const transcription::Transcription& transcription,
                       const Options& options)
    : Subproblem(transcription, options, Soft{}) {}

Subproblem::Subproblem(const transcription::Transcription& transcription,
                       const Options& options, Soft soft)
    : tr_(&transcription),
      options_(options),
      robust_(options.mode == Mode::kRobust) {
  nz_ = tr_->num_variables();
  nv_ = robust_ && soft.defects ? 2 * tr_->num_defects() : 0;
  nw_ = robust_ && soft.path_rows ? tr_->num_path_rows() : 0;
  virtual_control_ = nv_ + nw_ > 0;
  path_rhs_ = Eigen::VectorXd::Zero(tr_->num_path_rows());
  scale_ = tr_->variable_scale();
  const auto& lay = tr_->layout();
  defect_scale_.resize(tr_->num_defects());
  defect_rhs_.resize(tr_->num_defects());
  for (int p = 0; p < lay.num_phases(); ++p) {
    const int nx = lay.nx(p);
    for (int i = 1; i < lay.num_nodes(p); ++i) {
      for (int r = 0; r < nx; ++r) {
        defect_scale_[tr_->defect_row(p, i) + r] =
            1.0 / scale_[lay.state(p, 0) + r];
      }
    }
  }
}

// Routes emitted entries either into the triplet lists (setup) or into the
// value arrays (update), in the same order every time.
class Subproblem::Builder : public transcription::EntrySink {
 public:
  Builder(Subproblem* s, bool setup) : s_(s), setup_(setup) {}

  void P(int i, int j, double v) {
    if (i > j) std::swap(i, j);
    Put(&s_->qp_.P, &s_->trip_P_, &s_->slot_P_, &s_->cursor_P_, i, j, v);
  }
  void A(int r, int c, double v) {
    Put(&s_->qp_.A, &s_->trip_A_, &s_->slot_A_, &s_->cursor_A_, r, c, v);
  }
  void G(int r, int c, double v) {
    Put(&s_->qp_.G, &s_->trip_G_, &s_->slot_G_, &s_->cursor_G_, r, c, v);
  }
  int EqRow(double rhs) { return Row(&s_->b_, &s_->qp_.b, &s_->row_A_, rhs); }
  int InRow(double rhs) { return Row(&s_->h_, &s_->qp_.h, &s_->row_G_, rhs); }

  // Defect entries from the transcription: physical column, scaled row.
  void Add(int row, int col, double value) override {
    A(defect_row0_ + row, col,
      value * s_->scale_[col] * s_->defect_scale_[row]);
  }
  int defect_row0_ = 0;

 private:
  void Put(conic::SparseMatrix* m, std::vector<Eigen::Triplet<double>>* trip,
           std::vector<int>* slots, int* cursor, int r, int c, double v) {
    if (setup_) {
      trip->emplace_back(r, c, v);
    } else {
      m->valuePtr()[(*slots)[(*cursor)++]] += v;
    }
  }
  int Row(std::vector<double>* list, Eigen::VectorXd* vec, int* row,
          double rhs) {
    if (setup_) {
      list->push_back(rhs);
    } else {
      (*vec)[*row] = rhs;
    }
    return (*row)++;
  }
  Subproblem* s_;
  bool setup_;
};

void Subproblem::Assemble(const Eigen::VectorXd& zbar, double radius_factor) {
  if (cost_scale_ == 0.0) {
    cost_scale_ = options_.cost_scale > 0.0 ? options_.cost_scale
                                            : std::abs(tr_->Cost(zbar));
    if (!(cost_scale_ > 0.0) || !std::isfinite(cost_scale_)) cost_scale_ = 1.0;
  }
  const int n = nz_ + nv_ + nw_;
  cursor_P_ = cursor_A_ = cursor_G_ = row_A_ = row_G_ = 0;
  if (!assembled_) {
    qp_.q = Eigen::VectorXd::Zero(n);
    qp_.objective_constant = 0.0;
    Emit(zbar, radius_factor);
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
    qp_.cones.nonnegative = nonneg_rows_;
    qp_.cones.soc = soc_dims_;
    assembled_ = true;
  } else {
    std::fill_n(qp_.P.valuePtr(), qp_.P.nonZeros(), 0.0);
    std::fill_n(qp_.A.valuePtr(), qp_.A.nonZeros(), 0.0);
    std::fill_n(qp_.G.valuePtr(), qp_.G.nonZeros(), 0.0);
    qp_.q.setZero();
    qp_.objective_constant = 0.0;
    Emit(zbar, radius_factor);
  }
}

void Subproblem::Emit(const Eigen::VectorXd& zbar, double radius_factor) {
  Builder bld(this, !assembled_);
  const auto& prob = tr_->problem();
  const auto& lay = tr_->layout();
  const Eigen::VectorXd& s = scale_;
  const double inf = std::numeric_limits<double>::infinity();

  // ---- Equalities. Linearised defects (+ v+ - v-).
  bld.defect_row0_ = row_A_;
  tr_->EmitLinearizedDefects(zbar, 0, bld, defect_rhs_);
  for (int r = 0; r < tr_->num_defects(); ++r) {
    const int row = bld.EqRow(defect_rhs_[r] * defect_scale_[r]);
    if (nv_ > 0) {
      bld.A(row, nz_ + 2 * r, 1.0);
      bld.A(row, nz_ + 2 * r + 1, -1.0);
    }
  }
  // Fixed boundary states.
  for (int p = 0; p < lay.num_phases(); ++p) {
    const ocp::Phase& ph = prob.phases[p];
    for (int end = 0; end < 2; ++end) {
      const ocp::BoundaryCondition& bc = end == 0 ? ph.initial : ph.final;
      const int k = end == 0 ? 0 : lay.num_nodes(p) - 1;
      for (int j = 0; j < lay.nx(p); ++j) {
        if (!bc.is_fixed(j)) continue;
        const int c = lay.state(p, k) + j;
        bld.A(bld.EqRow(bc.lower[j] / s[c]), c, 1.0);
      }
    }
  }
  // Linkages (14).
  for (const ocp::Linkage& l : prob.linkages) {
    for (int j : l.states) {
      const int a = lay.state(l.to_phase, 0) + j;
      const int b =
          lay.state(l.from_phase, lay.num_nodes(l.from_phase) - 1) + j;
      const double m = std::max(s[a], s[b]);
      const int row = bld.EqRow(0.0);
      bld.A(row, a, s[a] / m);
      bld.A(row, b, -s[b] / m);
    }
  }
  // Fixed durations and equality duration constraints (62).
  for (int p = 0; p < lay.num_phases(); ++p) {
    const ocp::Duration& d = prob.phases[p].duration;
    if (!d.is_fixed()) continue;
    const int c = lay.duration(p);
    bld.A(bld.EqRow(d.lower / s[c]), c, 1.0);
  }
  for (const ocp::DurationConstraint& dc : prob.duration_constraints) {
    double m = 0.0;
    for (int p = 0; p < lay.num_phases(); ++p) {
      m = std::max(m, std::abs(dc.coefficients[p]) * s[lay.duration(p)]);
    }
    if (m == 0.0) continue;
    auto emit_row = [&](int row, double sign) {
      for (int p = 0; p < lay.num_phases(); ++p) {
        const int c = lay.duration(p);
        if (dc.coefficients[p] != 0.0) {
          const double v = sign * dc.coefficients[p] * s[c] / m;
          if (sign == 0.0) {
            bld.A(row, c, dc.coefficients[p] * s[c] / m);
          } else {
            bld.G(row, c, v);
          }
        }
      }
    };
    if (dc.lower == dc.upper) {
      emit_row(bld.EqRow(dc.lower / m), 0.0);
    } else {
      if (Finite(dc.upper)) emit_row(bld.InRow(dc.upper / m), 1.0);
      if (Finite(dc.lower)) emit_row(bld.InRow(-dc.lower / m), -1.0);
    }
  }

  // ---- Nonnegative-orthant inequalities.
  const bool merge = robust_;
  auto bound = [&](int c, double lo, double hi) {
    if (Finite(hi)) bld.G(bld.InRow(hi / s[c]), c, 1.0);
    if (Finite(lo)) bld.G(bld.InRow(-lo / s[c]), c, -1.0);
  };
  for (int p = 0; p < lay.num_phases(); ++p) {
    const ocp::Phase& ph = prob.phases[p];
    const int nx = lay.nx(p), nu = lay.nu(p);
    for (int k = 0; k < lay.num_nodes(p); ++k) {
      // Robust mode: state box and trust region (47), |x - xbar| <= r
      // delta, as one interval, their intersection: two rows instead of
      // four. (The paper mode keeps the rows as published.)
      for (int j = 0; j < nx; ++j) {
        const int c = lay.state(p, k) + j;
        const double d = radius_factor * options_.trust_region_state[p][j];
        double lo = ph.state_lower[j], hi = ph.state_upper[j];
        if (merge && Finite(d)) {
          lo = std::max(lo, zbar[c] - d);
          hi = std::min(hi, zbar[c] + d);
        }
        bound(c, lo, hi);
      }
      for (int j = 0; j < nu; ++j) {
        bound(lay.control(p, k) + j, ph.control_lower[j], ph.control_upper[j]);
      }
      for (const ocp::LinearPathConstraint& lc : ph.linear_constraints) {
        for (int r = 0; r < lc.rows(); ++r) {
          double m = 0.0;
          for (int j = 0; j < nx; ++j) {
            m = std::max(m, std::abs(lc.Cx(r, j)) * s[lay.state(p, k) + j]);
          }
          for (int j = 0; j < nu; ++j) {
            m = std::max(m, std::abs(lc.Cu(r, j)) * s[lay.control(p, k) + j]);
          }
          if (m == 0.0) continue;
          for (double sign : {1.0, -1.0}) {
            const double rhs = sign > 0 ? lc.upper[r] : -lc.lower[r];
            if (!Finite(rhs)) continue;
            const int row = bld.InRow(rhs / m);
            for (int j = 0; j < nx; ++j) {
              const int c = lay.state(p, k) + j;
              if (lc.Cx(r, j) != 0.0)
                bld.G(row, c, sign * lc.Cx(r, j) * s[c] / m);
            }
            for (int j = 0; j < nu; ++j) {
              const int c = lay.control(p, k) + j;
              if (lc.Cu(r, j) != 0.0)
                bld.G(row, c, sign * lc.Cu(r, j) * s[c] / m);
            }
          }
        }
      }
    }
    // Ranged boundary conditions.
    for (int end = 0; end < 2; ++end) {
      const ocp::BoundaryCondition& bc = end == 0 ? ph.initial : ph.final;
      const int k = end == 0 ? 0 : lay.num_nodes(p) - 1;
      for (int j = 0; j < nx; ++j) {
        if (bc.is_fixed(j)) continue;
        bound(lay.state(p, k) + j, bc.lower[j], bc.upper[j]);
      }
    }
    // Duration bounds and its trust region, intersected likewise.
    if (!ph.duration.is_fixed()) {
      const int c = lay.duration(p);
      const double d = radius_factor * options_.trust_region_duration[p];
      double lo = ph.duration.lower, hi = ph.duration.upper;
      if (merge && Finite(d)) {
        lo = std::max(lo, zbar[c] - d);
        hi = std::min(hi, zbar[c] + d);
      }
      bound(c, lo, hi);
    }
    if (!merge) {
      // Trust region (47) as its own rows, on the states and on sigma.
      for (int k = 0; k < lay.num_nodes(p); ++k) {
        for (int j = 0; j < nx; ++j) {
          const double d = radius_factor * options_.trust_region_state[p][j];
          if (!Finite(d)) continue;
          const int c = lay.state(p, k) + j;
          bound(c, zbar[c] - d, zbar[c] + d);
        }
      }
      const double dsig = radius_factor * options_.trust_region_duration[p];
      if (Finite(dsig) && !ph.duration.is_fixed()) {
        const int c = lay.duration(p);
        bound(c, zbar[c] - dsig, zbar[c] + dsig);
      }
    }
  }
  if (virtual_control_) {
    for (int v = 0; v < nv_ + nw_; ++v) bld.G(bld.InRow(0.0), nz_ + v, -1.0);
  }
  // Continuous-time path rows of the transcription (with a slack in robust
  // mode).
  if (tr_->num_path_rows() > 0) {
    struct PathSink : transcription::EntrySink {
      Builder* b;
      const Eigen::VectorXd* s;
      int row0;
      void Add(int row, int col, double value) override {
        b->G(row0 + row, col, value * (*s)[col]);
      }
    } sink;
    sink.b = &bld;
    sink.s = &scale_;
    sink.row0 = row_G_;
    tr_->EmitLinearizedPathRows(zbar, 0, sink, path_rhs_);
    for (int r = 0; r < tr_->num_path_rows(); ++r) {
      const int row = bld.InRow(path_rhs_[r]);
      if (nw_ > 0) bld.G(row, nz_ + nv_ + r, -1.0);
    }
  }
  if (!assembled_) nonneg_rows_ = row_G_;

  // ---- Second-order cones: t = cx'x + cu'u + d first, then the vector.
  if (!assembled_) soc_dims_.clear();
  for (int p = 0; p < lay.num_phases(); ++p) {
    const ocp::Phase& ph = prob.phases[p];
    const int nx = lay.nx(p), nu = lay.nu(p);
    for (const ocp::SocPathConstraint& sc : ph.soc_constraints) {
      for (int k = 0; k < lay.num_nodes(p); ++k) {
        const int xs = lay.state(p, k), us = lay.control(p, k);
        double m = std::abs(sc.d);
        for (int j = 0; j < nx; ++j) {
          m = std::max(m, std::abs(sc.cx[j]) * s[xs + j]);
          for (int r = 0; r < sc.dim(); ++r) {
            m = std::max(m, std::abs(sc.Ax(r, j)) * s[xs + j]);
          }
        }
        for (int j = 0; j < nu; ++j) {
          m = std::max(m, std::abs(sc.cu[j]) * s[us + j]);
          for (int r = 0; r < sc.dim(); ++r) {
            m = std::max(m, std::abs(sc.Au(r, j)) * s[us + j]);
          }
        }
        if (m == 0.0) m = 1.0;
        for (int r = -1; r < sc.dim(); ++r) {
          const int row = bld.InRow((r < 0 ? sc.d : sc.a[r]) / m);
          for (int j = 0; j < nx; ++j) {
            const double v = r < 0 ? sc.cx[j] : sc.Ax(r, j);
            if (v != 0.0) bld.G(row, xs + j, -v * s[xs + j] / m);
          }
          for (int j = 0; j < nu; ++j) {
            const double v = r < 0 ? sc.cu[j] : sc.Au(r, j);
            if (v != 0.0) bld.G(row, us + j, -v * s[us + j] / m);
          }
        }
        if (!assembled_) soc_dims_.push_back(sc.dim() + 1);
      }
    }
  }

  // ---- Objective (53)/(61): sigma_bar * int L(z) + (sigma - sigma_bar) *
  // int L(zbar), quadratic L kept exact; other L linearised.
  const double js = cost_scale_;
  for (int p = 0; p < lay.num_phases(); ++p) {
    const ocp::Phase& ph = prob.phases[p];
    const int nx = lay.nx(p), nu = lay.nu(p);
    const int cs = lay.duration(p);
    const double sbar = zbar[cs];
    if (ph.running_cost) {
      const ocp::QuadraticForm* qf = ph.running_cost->quadratic();
      const Eigen::VectorXd& w = tr_->weights(p);
      for (int k = 0; k < lay.num_nodes(p); ++k) {
        const double a = sbar * w[k] / js;
        auto col = [&](int i) {
          return i < nx ? lay.state(p, k) + i : lay.control(p, k) + i - nx;
        };
        if (qf) {
          for (int i = 0; i < nx + nu; ++i) {
            if (qf->w[i] != 0.0) qp_.q[col(i)] += a * qf->w[i] * s[col(i)];
            for (int j = i; j < nx + nu; ++j) {
              if (qf->W(i, j) == 0.0) continue;
              // Upper triangle of the symmetric W, both halves folded in.
              const double wij =
                  i == j ? qf->W(i, i) : qf->W(i, j) + qf->W(j, i);
              bld.P(col(i), col(j), a * wij * s[col(i)] * s[col(j)]);
            }
          }
          qp_.objective_constant += a * qf->c;
        } else {
          const int n = nx + nu;
          ocp::Ad1Vector xa(nx), ua(nu), pa(ph.parameters.size());
          for (int i = 0; i < nx; ++i) {
            xa[i] = ocp::Ad1(zbar[col(i)], Eigen::VectorXd::Unit(n, i));
          }
          for (int i = 0; i < nu; ++i) {
            ua[i] =
                ocp::Ad1(zbar[col(nx + i)], Eigen::VectorXd::Unit(n, nx + i));
          }
          for (int i = 0; i < pa.size(); ++i) {
            pa[i] = ocp::Ad1(ph.parameters[i], Eigen::VectorXd::Zero(n));
          }
          const ocp::Ad1 L = ph.running_cost->Evaluate(xa, ua, pa);
          double lin = L.value();
          for (int i = 0; i < n && i < L.derivatives().size(); ++i) {
            qp_.q[col(i)] += a * L.derivatives()[i] * s[col(i)];
            lin -= L.derivatives()[i] * zbar[col(i)];
          }
          qp_.objective_constant += a * lin;
        }
      }
      const double integral = tr_->RunningIntegral(zbar, p);
      qp_.q[cs] += integral * s[cs] / js;
      qp_.objective_constant -= sbar * integral / js;
    }
    if (ph.mayer.final_state_weights.size() == nx) {
      const int xs = lay.state(p, lay.num_nodes(p) - 1);
      for (int j = 0; j < nx; ++j) {
        qp_.q[xs + j] += ph.mayer.final_state_weights[j] * s[xs + j] / js;
      }
    }
    qp_.q[cs] += ph.mayer.duration_weight * s[cs] / js;
  }
  for (int v = 0; v < nv_ + nw_; ++v) {
    qp_.q[nz_ + v] = options_.virtual_control_weight;
  }
  proximal_constant_ = 0.0;
  if (robust_ && options_.proximal_weight > 0.0) {
    const double w = options_.proximal_weight;
    for (int p = 0; p < lay.num_phases(); ++p) {
      for (int k = 0; k < lay.num_nodes(p); ++k) {
        for (int j = 0; j < lay.nx(p); ++j) {
          const int c = lay.state(p, k) + j;
          const double xb = zbar[c] / s[c];
          bld.P(c, c, 2.0 * w);
          qp_.q[c] -= 2.0 * w * xb;
          proximal_constant_ += w * xb * xb;
        }
      }
    }
    qp_.objective_constant += proximal_constant_;
  }
  (void)inf;
}

void Subproblem::Extract(const Eigen::VectorXd& x, Eigen::VectorXd& z) const {
  z = x.head(nz_).cwiseProduct(scale_);
}

double Subproblem::VirtualControlL1(const Eigen::VectorXd& x) const {
  if (!virtual_control_) return 0.0;
  double sum = 0.0;
  for (int r = 0; r < nv_ / 2; ++r) {
    sum += std::abs(x[nz_ + 2 * r] - x[nz_ + 2 * r + 1]);
  }
  for (int r = 0; r < nw_; ++r) sum += std::max(0.0, x[nz_ + nv_ + r]);
  return sum;
}

double Subproblem::ProximalTerm(const Eigen::VectorXd& x,
                                const Eigen::VectorXd& zbar) const {
  if (!robust_ || options_.proximal_weight <= 0.0) return 0.0;
  double sum = 0.0;
  const auto& lay = tr_->layout();
  for (int p = 0; p < lay.num_phases(); ++p) {
    for (int k = 0; k < lay.num_nodes(p); ++k) {
      for (int j = 0; j < lay.nx(p); ++j) {
        const int c = lay.state(p, k) + j;
        const double d = x[c] - zbar[c] / scale_[c];
        sum += d * d;
      }
    }
  }
  return options_.proximal_weight * sum;
}

double Subproblem::Objective(const Eigen::VectorXd& x) const {
  // P holds the upper triangle only.
  double quad = 0.0;
  for (int c = 0; c < qp_.P.outerSize(); ++c) {
    for (conic::SparseMatrix::InnerIterator it(qp_.P, c); it; ++it) {
      const double v = it.value() * x[it.row()] * x[c];
      quad += it.row() == c ? 0.5 * v : v;
    }
  }
  return quad + qp_.q.dot(x) + qp_.objective_constant;
}

}  // namespace vertiplan::scp
