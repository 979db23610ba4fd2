#pragma once

#include <Eigen/Dense>
#include <memory>
#include <vector>

#include "solver/transcription/foh.h"
#include "solver/transcription/transcription.h"

namespace vertiplan::transcription {

// First-order-hold exact discretisation (multiple shooting): controls linear
// between nodes, the defect of interval i is
//   d_i = x_i - F(x_{i-1}, u_{i-1}, u_i, sigma),
// F the flow of x' = sigma f(x, u(tau)) over the interval; the linearisation
// integrates the variational equations for dF/dx, dF/du-, dF/du+ and
// dF/dsigma alongside. Integration: classical RK4 with `substeps` steps per
// interval. The plan then flies as planned (up to the defect tolerance),
// which trapezoidal collocation on long intervals does not.
//
// Continuous-time state bounds (when ctcs): one more integrated quantity per
// interval, v = int sum max(0, g)^2 dt over the scaled box-bound violations
// g of the states, and one path row per interval, v <= epsilon, so bounds
// hold between the nodes too and not only at them.
struct FirstOrderHoldOptions {
  int substeps = 16;
  bool ctcs = true;
  double ctcs_epsilon = 1e-12;  // s (violations scaled by the state scale)
  double ctcs_row_scale = 1e4;  // path rows are row_scale * (v - epsilon)
  // Rows on sqrt(v) instead: row_scale_root * (sqrt(v) - sqrt(epsilon)).
  // v is quadratic in the violation, so its linearisation has a double root
  // and the SCP loop removes a violation only by a constant factor per
  // iteration; sqrt(v) (an L2 norm of the violation) is first order in it
  // and its linearisation removes it at once.
  bool ctcs_root = true;
  double ctcs_root_row_scale = 1.0;
  // v counts max(0, g + m_i)^2: states within m_i (scaled) of a bound
  // already contribute, so a plan that rides a bound (the cruise at z_max)
  // gives the rows a gradient instead of none. m_i = margin_fraction *
  // sqrt(epsilon / T_i), T_i the interval's duration at the phase's duration
  // guess, so that riding a bound stays feasible (v = fraction^2 epsilon).
  double ctcs_margin_fraction = 0.5;
};

class FirstOrderHold final : public Transcription {
 public:
  FirstOrderHold(const ocp::MultiPhaseProblem& problem, const Mesh& mesh,
                 const FirstOrderHoldOptions& options = {});

  std::string_view name() const override { return "first_order_hold"; }
  void Linearize(const Eigen::VectorXd& z) override;
  void EmitLinearizedDefects(const Eigen::VectorXd& zbar, int row_offset,
                             EntrySink& sink,
                             Eigen::Ref<Eigen::VectorXd> rhs) const override;
  void Defects(const Eigen::VectorXd& z,
               Eigen::Ref<Eigen::VectorXd> d) const override;
  int num_path_rows() const override { return num_path_rows_; }
  void EmitLinearizedPathRows(const Eigen::VectorXd& zbar, int row_offset,
                              EntrySink& sink,
                              Eigen::Ref<Eigen::VectorXd> rhs) const override;
  void PathRows(const Eigen::VectorXd& z,
                Eigen::Ref<Eigen::VectorXd> g) const override;
  void DefectsAndPathRows(const Eigen::VectorXd& z,
                          Eigen::Ref<Eigen::VectorXd> d,
                          Eigen::Ref<Eigen::VectorXd> g) const override;
  // The candidate's discretisation (variational equations) into a second
  // cache, its defects and path rows from the same propagation.
  void EvaluateCandidate(const Eigen::VectorXd& z,
                         Eigen::Ref<Eigen::VectorXd> d,
                         Eigen::Ref<Eigen::VectorXd> g) override;
  void AcceptCandidate() override { iv_.swap(iv_candidate_); }

 private:
  struct Interval {
    Eigen::VectorXd F;            // flow end state
    Eigen::MatrixXd Phi, Bm, Bp;  // dF/dx_{i-1}, dF/du_{i-1}, dF/du_i
    Eigen::VectorXd S;            // dF/dsigma
  };
  // The interval kernel is FohDiscretizer (the one the landing missions
  // use); the violation v is the sum of its constraint integrals.
  struct Work {
    std::unique_ptr<StateBoxConstraint> box;  // scaled state bounds (ctcs)
    std::unique_ptr<FohDiscretizer> foh;
    FohInterval out;
    Eigen::VectorXd xk, uk, uk1, x_end, y_end;
  };
  // Flow of interval i of phase p at z into w.x_end (and w.y_end); with
  // full, its discretisation into w.out.
  // One propagation of every interval, writing the defects into d and the
  // path-row values into g where those are not null.
  void Flow(const Eigen::VectorXd& z, double* d, double* g) const;
  // Linearize(z) into iv, and the defects and path-row values into d and g
  // where those are not null.
  void LinearizeInto(const Eigen::VectorXd& z,
                     std::vector<std::vector<Interval>>& iv, double* d,
                     double* g);
  void Propagate(int p, const Eigen::VectorXd& z, int i, bool full,
                 Work& w) const;

  int nxa(int p) const { return layout_.nx(p) + (opt_.ctcs ? 1 : 0); }
  int path_row(int p, int i) const { return path_offset_[p] + i - 1; }
  // The path row of a violation integral v.
  double PathRowValue(double v) const;

  FirstOrderHoldOptions opt_;
  int substeps_;
  int num_path_rows_ = 0;
  std::vector<int> path_offset_;
  std::vector<std::vector<double>> margin_;  // per phase, per interval
  std::vector<std::vector<Interval>> iv_;
  std::vector<std::vector<Interval>> iv_candidate_;  // EvaluateCandidate()
  std::vector<Eigen::MatrixXi> pattern_Phi_, pattern_Bu_;
  mutable std::vector<Work> work_;
};

}  // namespace vertiplan::transcription
