#pragma once

#include <Eigen/Dense>
#include <Eigen/Sparse>
#include <vector>

#include "solver/conic/problem.h"
#include "solver/scp/options.h"
#include "solver/transcription/transcription.h"

namespace vertiplan::scp {

// The convex subproblem about a reference zbar, in scaled variables
// xhat = z / scale (then, in robust mode, virtual controls v+ and v- >= 0 on
// every defect row). The first Assemble() records the sparsity; later calls
// overwrite values in place (same pattern, no allocation), so a conic solver
// set up once can be updated.
class Subproblem {
 public:
  // Which rows get penalised slacks (robust mode): the defects (virtual
  // control v+ - v-) and the transcription's path rows. The paper mode has
  // neither.
  struct Soft {
    bool defects = true;
    bool path_rows = true;
  };
  Subproblem(const transcription::Transcription& transcription,
             const Options& options);
  Subproblem(const transcription::Transcription& transcription,
             const Options& options, Soft soft);

  // The transcription must be linearised at zbar.
  void Assemble(const Eigen::VectorXd& zbar, double radius_factor);

  const conic::Problem& problem() const { return qp_; }
  bool assembled() const { return assembled_; }
  // Any penalised slack (robust mode).
  bool virtual_control() const { return virtual_control_; }
  bool soft_defects() const { return nv_ > 0; }
  bool soft_path_rows() const { return nw_ > 0; }
  double cost_scale() const { return cost_scale_; }
  int num_variables() const { return static_cast<int>(qp_.q.size()); }
  int num_z() const { return nz_; }
  // Scaling of each defect row (multiplies the physical defect).
  const Eigen::VectorXd& defect_row_scale() const { return defect_scale_; }

  // Physical decision vector from the conic primal.
  void Extract(const Eigen::VectorXd& x, Eigen::VectorXd& z) const;
  // Sum of |virtual control| plus path-row slacks (scaled units).
  double VirtualControlL1(const Eigen::VectorXd& x) const;
  // 0.5 x'Px + q'x + constant: the subproblem's objective (scaled units).
  double Objective(const Eigen::VectorXd& x) const;
  // The proximal part of Objective() (robust mode), about zbar.
  double ProximalTerm(const Eigen::VectorXd& x,
                      const Eigen::VectorXd& zbar) const;

 private:
  class Builder;
  void Emit(const Eigen::VectorXd& zbar, double radius_factor);

  const transcription::Transcription* tr_;
  Options options_;
  bool virtual_control_;
  bool robust_;
  int nz_ = 0;
  int nv_ = 0;
  int nw_ = 0;  // slacks of the transcription's path rows (robust mode)
  double cost_scale_ = 0.0;
  double proximal_constant_ = 0.0;
  bool assembled_ = false;
  conic::Problem qp_;
  Eigen::VectorXd scale_, defect_scale_, defect_rhs_, path_rhs_;
  // Recorded entries: triplets at setup, their value slots afterwards.
  std::vector<Eigen::Triplet<double>> trip_P_, trip_A_, trip_G_;
  std::vector<int> slot_P_, slot_A_, slot_G_;
  std::vector<double> b_, h_;
  int cursor_P_ = 0, cursor_A_ = 0, cursor_G_ = 0, row_A_ = 0, row_G_ = 0;
  std::vector<int> soc_dims_;
  int nonneg_rows_ = 0;
};

}  // namespace vertiplan::scp
