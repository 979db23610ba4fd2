#pragma once

#include <Eigen/Dense>
#include <string>
#include <vector>

#include "solver/ocp/multi_phase_problem.h"
#include "solver/ocp/trajectory.h"
#include "solver/transcription/entry_sink.h"
#include "solver/transcription/mesh.h"
#include "solver/transcription/variable_layout.h"

namespace vertiplan::transcription {

// Trapezoidal collocation in normalised time with per-phase dilation sigma
// (eqs. 54-60 of the cruise/descent paper). Defect of interval i:
//   d_i = x_i - x_{i-1} - (dtau_i / 2) sigma (f(x_{i-1}, u_{i-1}) + f(x_i,
//   u_i))
// Controls are piecewise linear between nodes. The problem must outlive this.
class Trapezoidal {
 public:
  Trapezoidal(const ocp::MultiPhaseProblem& problem, const Mesh& mesh);

  // Empty when problem and mesh agree; otherwise the rule broken.
  std::string Validate() const;

  const ocp::MultiPhaseProblem& problem() const { return *problem_; }
  const Mesh& mesh() const { return mesh_; }
  const VariableLayout& layout() const { return layout_; }
  int num_variables() const { return layout_.size(); }
  int num_defects() const { return num_defects_; }
  // First row of the nx defects of interval i (1..N-1) of phase p.
  int defect_row(int p, int i) const {
    return defect_offset_[p] + (i - 1) * layout_.nx(p);
  }
  // Characteristic magnitude of every variable (from the phase scales).
  const Eigen::VectorXd& variable_scale() const { return scale_; }
  // Trapezoid quadrature weights on tau in [0, 1] of phase p.
  const Eigen::VectorXd& weights(int p) const { return weights_[p]; }

  // Evaluates and caches f, A, B at every node of z (no allocation).
  void Linearize(const Eigen::VectorXd& z);
  const Eigen::VectorXd& f(int p, int k) const { return f_[p][k]; }
  const Eigen::MatrixXd& A(int p, int k) const { return A_[p][k]; }
  const Eigen::MatrixXd& B(int p, int k) const { return B_[p][k]; }

  // The defects linearised about the cached point zbar, as rows
  // row_offset + defect_row(p, i) + j: emits the coefficients (fixed order,
  // structural pattern of the model, zeros included) and writes the right-hand
  // side so that  sum coeff * z = rhs  is the linearised d = 0.
  void EmitLinearizedDefects(const Eigen::VectorXd& zbar, int row_offset,
                             EntrySink& sink,
                             Eigen::Ref<Eigen::VectorXd> rhs) const;

  // Nonlinear defects at z (size num_defects()). Reuses a workspace.
  void Defects(const Eigen::VectorXd& z, Eigen::Ref<Eigen::VectorXd> d) const;

  // Integral over tau in [0, 1] of the running cost of phase p (0 without).
  double RunningIntegral(const Eigen::VectorXd& z, int p) const;
  // Cost = sum_p sigma_p * RunningIntegral(p) + Mayer terms.
  double Cost(const Eigen::VectorXd& z) const;

  ocp::Trajectory ToTrajectory(const Eigen::VectorXd& z) const;
  // Samples a trajectory (any mesh) at this mesh; durations are taken over.
  Eigen::VectorXd FromTrajectory(const ocp::Trajectory& trajectory) const;

 private:
  const ocp::MultiPhaseProblem* problem_;
  Mesh mesh_;
  VariableLayout layout_;
  int num_defects_ = 0;
  std::vector<int> defect_offset_;
  Eigen::VectorXd scale_;
  std::vector<Eigen::VectorXd> weights_;
  std::vector<Eigen::MatrixXi> pattern_A_, pattern_B_;
  std::vector<std::vector<Eigen::VectorXd>> f_;
  std::vector<std::vector<Eigen::MatrixXd>> A_, B_;
  mutable std::vector<Eigen::VectorXd> work_f0_, work_f1_;
};

}  // namespace vertiplan::transcription
