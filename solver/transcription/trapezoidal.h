#pragma once

#include <Eigen/Dense>
#include <vector>

#include "solver/transcription/transcription.h"

namespace vertiplan::transcription {

// Trapezoidal collocation in normalised time with per-phase dilation sigma
// (eqs. 54-60 of the cruise/descent paper). Defect of interval i:
//   d_i = x_i - x_{i-1} - (dtau_i / 2) sigma (f(x_{i-1}, u_{i-1}) + f(x_i,
//   u_i))
class Trapezoidal final : public Transcription {
 public:
  Trapezoidal(const ocp::MultiPhaseProblem& problem, const Mesh& mesh);

  std::string_view name() const override { return "trapezoidal"; }
  void Linearize(const Eigen::VectorXd& z) override;
  void EmitLinearizedDefects(const Eigen::VectorXd& zbar, int row_offset,
                             EntrySink& sink,
                             Eigen::Ref<Eigen::VectorXd> rhs) const override;
  void Defects(const Eigen::VectorXd& z,
               Eigen::Ref<Eigen::VectorXd> d) const override;

  // Cached at the last Linearize(): f, A = df/dx, B = df/du per node.
  const Eigen::VectorXd& f(int p, int k) const { return f_[p][k]; }
  const Eigen::MatrixXd& A(int p, int k) const { return A_[p][k]; }
  const Eigen::MatrixXd& B(int p, int k) const { return B_[p][k]; }

 private:
  std::vector<std::vector<Eigen::VectorXd>> f_;
  std::vector<std::vector<Eigen::MatrixXd>> A_, B_;
  mutable std::vector<Eigen::VectorXd> work_f0_, work_f1_;
};

}  // namespace vertiplan::transcription
