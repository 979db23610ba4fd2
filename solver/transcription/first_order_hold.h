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
  void Propagate(int p, const Eigen::VectorXd& z, int i, bool full,
                 Work& w) const;

  int nxa(int p) const { return layout_.nx(p) + (opt_.ctcs ? 1 : 0); }
  int path_row(int p, int i) const { return path_offset_[p] + i - 1; }

  FirstOrderHoldOptions opt_;
  int substeps_;
  int num_path_rows_ = 0;
  std::vector<int> path_offset_;
  std::vector<std::vector<Interval>> iv_;
  std::vector<Eigen::MatrixXi> pattern_Phi_, pattern_Bu_;
  mutable std::vector<Work> work_;
};

}  // namespace vertiplan::transcription
