#include "solver/nlp/ocp_adapter.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <type_traits>
#include <vector>

#include "solver/ocp/reverse_evaluable.h"

namespace vertiplan::nlp {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// Constants with full-size zero derivatives: Eigen's nested AutoDiff
// mis-sizes sums whose right operand has empty derivatives.
template <class S>
S Constant(double value, int n);
template <>
double Constant<double>(double value, int) {
  return value;
}
template <>
ocp::Ad1 Constant<ocp::Ad1>(double value, int n) {
  return ocp::Ad1(value, Eigen::VectorXd::Zero(n));
}
template <>
ocp::Rev Constant<ocp::Rev>(double value, int) {
  return ocp::Rev(value);
}
template <>
ocp::Ad2 Constant<ocp::Ad2>(double value, int n) {
  ocp::Ad1Vector outer(n);
  for (int b = 0; b < n; ++b)
    outer[b] = ocp::Ad1(0.0, Eigen::VectorXd::Zero(n));
  return ocp::Ad2(ocp::Ad1(value, Eigen::VectorXd::Zero(n)), outer);
}

class PhaseFunctions final : public transcription::NodeFunctions {
 public:
  explicit PhaseFunctions(const ocp::Phase& phase) : phase_(phase) {
    nx_ = phase.num_states();
    nu_ = phase.num_controls();
    ng_ = 0;
    for (const auto& c : phase.linear_constraints) ng_ += c.rows();
    for (const auto& c : phase.soc_constraints) {
      ng_ += 1;
      if (c.cx.norm() + c.cu.norm() > 0.0) ng_ += 1;
    }
    for (const auto& c : phase.nonconvex_constraints) ng_ += c->size();
    // Reverse mode only when every nonlinear part can be taped.
    reverse_model_ =
        dynamic_cast<const ocp::ReverseDynamics*>(phase.model.get());
    reverse_ = reverse_model_ != nullptr;
    if (phase.running_cost) {
      reverse_cost_ = dynamic_cast<const ocp::ReverseRunningCost*>(
          phase.running_cost.get());
      reverse_ = reverse_ && reverse_cost_ != nullptr;
    }
    for (const auto& c : phase.nonconvex_constraints) {
      reverse_constraints_.push_back(
          dynamic_cast<const ocp::ReversePathConstraint*>(c.get()));
      reverse_ = reverse_ && reverse_constraints_.back() != nullptr;
    }
  }
  int num_states() const override { return nx_; }
  int num_controls() const override { return nu_; }
  int num_path() const override { return ng_; }
  void Evaluate(const Eigen::VectorXd& z, Eigen::VectorXd& out) const override {
    Eval(z, out);
  }
  void Evaluate(const ocp::Ad1Vector& z, ocp::Ad1Vector& out) const override {
    Eval(z, out);
  }
  void Evaluate(const ocp::Ad2Vector& z, ocp::Ad2Vector& out) const override {
    Eval(z, out);
  }
  bool WeightedHessian(const double* z, const double* w,
                       const std::vector<int>& cols,
                       Eigen::MatrixXd& h) const override {
    if (!reverse_) return false;
    // Per thread: one PhaseFunctions may serve solves on several threads.
    static thread_local ocp::RevTape tape;
    static thread_local ocp::RevVector zr, out;
    const int nz = nx_ + nu_;
    tape.Begin();
    zr.resize(nz);
    for (int a = 0; a < nz; ++a) zr[a] = tape.Variable(z[a]);
    Eval(zr, out);
    tape.End();
    tape.ClearAdjoints();
    for (int k = 0; k < out.size(); ++k) {
      if (w[k] != 0.0) tape.AddSeed(out[k], w[k]);
    }
    tape.Sweep();
    const int first_op = nz > 0 ? zr[nz - 1].i + 1 : 1;
    h.setZero(nz, nz);
    constexpr int kLanes = ocp::RevTape::kLanes;
    const int nc = static_cast<int>(cols.size());
    for (int c0 = 0; c0 < nc; c0 += kLanes) {
      const int lanes = std::min(kLanes, nc - c0);
      tape.ClearTangents();
      for (int l = 0; l < lanes; ++l)
        tape.SetTangent(zr[cols[c0 + l]].i, l, 1.0);
      tape.TangentSweep(first_op);
      for (int l = 0; l < lanes; ++l) {
        for (int b : cols) h(b, cols[c0 + l]) = tape.second(zr[b].i, l);
      }
    }
    return true;
  }

  void Bounds(Eigen::VectorXd& lo, Eigen::VectorXd& hi) const {
    lo.resize(ng_);
    hi.resize(ng_);
    int r = 0;
    for (const auto& c : phase_.linear_constraints) {
      lo.segment(r, c.rows()) = c.lower;
      hi.segment(r, c.rows()) = c.upper;
      r += c.rows();
    }
    for (const auto& c : phase_.soc_constraints) {
      lo[r] = -kInf;
      hi[r++] = 0.0;
      if (c.cx.norm() + c.cu.norm() > 0.0) {
        lo[r] = 0.0;
        hi[r++] = kInf;
      }
    }
    for (const auto& c : phase_.nonconvex_constraints) {
      lo.segment(r, c->size()) = c->lower();
      hi.segment(r, c->size()) = c->upper();
      r += c->size();
    }
  }

  // Typical magnitude of each path row, from the phase's scales.
  Eigen::VectorXd Scales() const {
    Eigen::VectorXd zs = Eigen::VectorXd::Ones(nx_ + nu_);
    if (phase_.state_scale.size() == nx_) zs.head(nx_) = phase_.state_scale;
    if (phase_.control_scale.size() == nu_) zs.tail(nu_) = phase_.control_scale;
    Eigen::VectorXd s(ng_);
    int r = 0;
    for (const auto& c : phase_.linear_constraints) {
      for (int i = 0; i < c.rows(); ++i) {
        s[r++] = std::max(1e-12, c.Cx.row(i).cwiseAbs().dot(zs.head(nx_)) +
                                     c.Cu.row(i).cwiseAbs().dot(zs.tail(nu_)));
      }
    }
    for (const auto& c : phase_.soc_constraints) {
      const double m = std::max(std::abs(c.d), (c.Ax.cwiseAbs() * zs.head(nx_) +
                                                c.Au.cwiseAbs() * zs.tail(nu_))
                                                   .maxCoeff());
      s[r++] = std::max(1e-12, m * m);
      if (c.cx.norm() + c.cu.norm() > 0.0) s[r++] = std::max(1e-12, m);
    }
    for (const auto& c : phase_.nonconvex_constraints) {
      for (int i = 0; i < c->size(); ++i) s[r++] = 1.0;
    }
    return s;
  }

 private:
  template <class S>
  void Eval(const Eigen::Matrix<S, -1, 1>& z,
            Eigen::Matrix<S, -1, 1>& out) const {
    // Constants get as many derivatives as the inputs carry (the
    // differenced Hessian seeds fewer than nx + nu).
    int n = nx_ + nu_;
    constexpr bool kReverse = std::is_same_v<S, ocp::Rev>;
    if constexpr (!std::is_same_v<S, double> && !kReverse) {
      if (z.size() > 0) n = static_cast<int>(z[0].derivatives().size());
    }
    out.resize(nx_ + 1 + ng_);
    Eigen::Matrix<S, -1, 1> x = z.head(nx_), u = z.segment(nx_, nu_), xdot(nx_);
    Eigen::Matrix<S, -1, 1> p(phase_.parameters.size());
    for (int i = 0; i < p.size(); ++i)
      p[i] = Constant<S>(phase_.parameters[i], n);
    if constexpr (std::is_same_v<S, double>) {
      Eigen::VectorXd xd(nx_);
      phase_.model->Evaluate(ocp::ConstVectorRef(x), ocp::ConstVectorRef(u),
                             ocp::ConstVectorRef(p), xd);
      xdot = xd;
    } else if constexpr (kReverse) {
      reverse_model_->EvaluateReverse(x, u, p, xdot);
    } else {
      phase_.model->Evaluate(x, u, p, xdot);
    }
    out.head(nx_) = xdot;
    if (!phase_.running_cost) {
      out[nx_] = Constant<S>(0.0, n);
    } else if constexpr (std::is_same_v<S, double>) {
      out[nx_] = phase_.running_cost->Evaluate(ocp::ConstVectorRef(x),
                                               ocp::ConstVectorRef(u),
                                               ocp::ConstVectorRef(p));
    } else if constexpr (kReverse) {
      out[nx_] = reverse_cost_->EvaluateReverse(x, u, p);
    } else {
      out[nx_] = phase_.running_cost->Evaluate(x, u, p);
    }
    int r = nx_ + 1;
    for (const auto& c : phase_.linear_constraints) {
      for (int i = 0; i < c.rows(); ++i) {
        S acc = Constant<S>(0.0, n);
        for (int j = 0; j < nx_; ++j) {
          if (c.Cx(i, j) != 0.0) acc += c.Cx(i, j) * x[j];
        }
        for (int j = 0; j < nu_; ++j) {
          if (c.Cu(i, j) != 0.0) acc += c.Cu(i, j) * u[j];
        }
        out[r++] = acc;
      }
    }
    for (const auto& c : phase_.soc_constraints) {
      S lhs = Constant<S>(0.0, n);
      for (int i = 0; i < c.dim(); ++i) {
        S v = Constant<S>(c.a[i], n);
        for (int j = 0; j < nx_; ++j) {
          if (c.Ax(i, j) != 0.0) v += c.Ax(i, j) * x[j];
        }
        for (int j = 0; j < nu_; ++j) {
          if (c.Au(i, j) != 0.0) v += c.Au(i, j) * u[j];
        }
        lhs += v * v;
      }
      S rhs = Constant<S>(c.d, n);
      for (int j = 0; j < nx_; ++j) {
        if (c.cx[j] != 0.0) rhs += c.cx[j] * x[j];
      }
      for (int j = 0; j < nu_; ++j) {
        if (c.cu[j] != 0.0) rhs += c.cu[j] * u[j];
      }
      out[r++] = lhs - rhs * rhs;
      if (c.cx.norm() + c.cu.norm() > 0.0) out[r++] = rhs;
    }
    for (size_t ci = 0; ci < phase_.nonconvex_constraints.size(); ++ci) {
      const auto& c = phase_.nonconvex_constraints[ci];
      if constexpr (std::is_same_v<S, double>) {
        Eigen::VectorXd g(c->size());
        c->Evaluate(ocp::ConstVectorRef(x), ocp::ConstVectorRef(u),
                    ocp::ConstVectorRef(p), g);
        out.segment(r, c->size()) = g;
      } else if constexpr (kReverse) {
        Eigen::Matrix<S, -1, 1> g(c->size());
        reverse_constraints_[ci]->EvaluateReverse(x, u, p, g);
        out.segment(r, c->size()) = g;
      } else {
        Eigen::Matrix<S, -1, 1> g(c->size());
        c->Evaluate(x, u, p, g);
        out.segment(r, c->size()) = g;
      }
      r += c->size();
    }
  }

  const ocp::Phase& phase_;
  int nx_ = 0, nu_ = 0, ng_ = 0;
  bool reverse_ = false;
  const ocp::ReverseDynamics* reverse_model_ = nullptr;
  const ocp::ReverseRunningCost* reverse_cost_ = nullptr;
  std::vector<const ocp::ReversePathConstraint*> reverse_constraints_;
};

// c_x' x(tf) + c_t duration, on e = [x0; xf; duration].
class LinearMayer final : public transcription::EndpointFunction {
 public:
  LinearMayer(Eigen::VectorXd cx, double ct) : cx_(std::move(cx)), ct_(ct) {}
  int num_states() const override { return static_cast<int>(cx_.size()); }
  double Evaluate(const Eigen::VectorXd& e) const override { return Eval(e); }
  ocp::Ad1 Evaluate(const ocp::Ad1Vector& e) const override { return Eval(e); }
  ocp::Ad2 Evaluate(const ocp::Ad2Vector& e) const override { return Eval(e); }

 private:
  template <class S>
  S Eval(const Eigen::Matrix<S, -1, 1>& e) const {
    const int nx = num_states();
    S acc = ct_ * e[2 * nx];
    for (int i = 0; i < nx; ++i) {
      if (cx_[i] != 0.0) acc += cx_[i] * e[nx + i];
    }
    return acc;
  }
  Eigen::VectorXd cx_;
  double ct_;
};

}  // namespace

std::string ToCollocationProblem(const ocp::MultiPhaseProblem& problem,
                                 transcription::CollocationProblem& out) {
  if (std::string msg = problem.Validate(); !msg.empty()) return msg;
  out = transcription::CollocationProblem{};
  for (int p = 0; p < problem.num_phases(); ++p) {
    const ocp::Phase& ph = problem.phases[p];
    const int nx = ph.num_states();
    transcription::CollocationPhase cp;
    cp.name = ph.name;
    auto fn = std::make_shared<PhaseFunctions>(ph);
    fn->Bounds(cp.g_lower, cp.g_upper);
    cp.g_scale = fn->Scales();
    cp.functions = fn;
    if (ph.mayer.final_state_weights.size() != 0 ||
        ph.mayer.duration_weight != 0.0) {
      Eigen::VectorXd cx = ph.mayer.final_state_weights.size() == nx
                               ? ph.mayer.final_state_weights
                               : Eigen::VectorXd::Zero(nx);
      cp.mayer = std::make_shared<LinearMayer>(cx, ph.mayer.duration_weight);
    }
    cp.x_lower = ph.state_lower;
    cp.x_upper = ph.state_upper;
    cp.u_lower = ph.control_lower;
    cp.u_upper = ph.control_upper;
    cp.x0_lower = ph.initial.lower;
    cp.x0_upper = ph.initial.upper;
    cp.xf_lower = ph.final.lower;
    cp.xf_upper = ph.final.upper;
    cp.duration_lower = ph.duration.lower;
    cp.duration_upper = ph.duration.upper;
    if (ph.state_scale.size() == nx) cp.x_scale = ph.state_scale;
    if (ph.control_scale.size() == ph.num_controls())
      cp.u_scale = ph.control_scale;
    out.phases.push_back(std::move(cp));
  }
  for (const ocp::Linkage& l : problem.linkages) {
    out.linkages.push_back({l.from_phase, l.to_phase, l.states});
  }
  for (const ocp::DurationConstraint& d : problem.duration_constraints) {
    out.duration_rows.push_back({d.coefficients, d.lower, d.upper});
  }
  return out.Validate();
}

ocp::Trajectory ToTrajectory(const transcription::CollocationSolution& s,
                             double initial_time, bool all_points) {
  ocp::Trajectory t;
  const bool hs =
      s.scheme == transcription::CollocationScheme::kHermiteSimpson &&
      !all_points;
  t.control_interpolation = hs ? ocp::ControlInterpolation::kHermiteSimpson
                               : ocp::ControlInterpolation::kPiecewiseLinear;
  const int step =
      all_points ? 1 : transcription::StencilFor(s.scheme).points_per_interval;
  for (const auto& ph : s.phases) {
    ocp::PhaseTrajectory pt;
    const int nodes = (ph.num_points() - 1) / step + 1;
    pt.t.resize(nodes);
    pt.x.resize(ph.x.rows(), nodes);
    pt.u.resize(ph.u.rows(), nodes);
    if (hs) pt.u_mid.resize(ph.u.rows(), nodes - 1);
    for (int k = 0; k < nodes; ++k) {
      pt.t[k] = initial_time + ph.t(k * step);
      pt.x.col(k) = ph.x.col(k * step);
      pt.u.col(k) = ph.u.col(k * step);
      if (hs && k + 1 < nodes) pt.u_mid.col(k) = ph.u.col(k * step + 1);
    }
    t.phases.push_back(std::move(pt));
  }
  return t;
}

InitialGuess GuessFromTrajectory(const ocp::Trajectory& trajectory) {
  InitialGuess g;
  for (const auto& ph : trajectory.phases) g.durations.push_back(ph.duration());
  auto traj = std::make_shared<ocp::Trajectory>(trajectory);
  g.function = [traj](int p, double s, Eigen::Ref<Eigen::VectorXd> x,
                      Eigen::Ref<Eigen::VectorXd> u) {
    const ocp::PhaseTrajectory& ph = traj->phases[p];
    const double t = ph.start_time() + s * ph.duration();
    ph.StateAt(t, x);
    ph.ControlAt(t, traj->control_interpolation, u);
  };
  return g;
}

}  // namespace vertiplan::nlp
