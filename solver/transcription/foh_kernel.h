#pragma once

#include <Eigen/Dense>
#include <memory>

#include "solver/ocp/dynamics_model.h"
#include "solver/transcription/foh.h"

namespace vertiplan::transcription::detail {

// The propagation kernel behind FohDiscretizer: RK4 on the state, the
// variational equations and the constraint integrals of one interval.
class FohKernel {
 public:
  virtual ~FohKernel() = default;
  virtual void Discretize(const Eigen::VectorXd& xk, const Eigen::VectorXd& uk,
                          const Eigen::VectorXd& uk1, double s, int substeps,
                          FohInterval* out) = 0;
  virtual void Propagate(const Eigen::VectorXd& xk, const Eigen::VectorXd& uk,
                         const Eigen::VectorXd& uk1, double s, int substeps,
                         Eigen::VectorXd* x_end, Eigen::VectorXd* y_end) = 0;
};

// A fixed-size kernel when allow_fixed and (nx, nu) is compiled in (13, 4;
// 4, 2 and 4, 3 with two leading zero columns), else the dynamic one;
// *fixed says which.
std::unique_ptr<FohKernel> MakeFohKernel(const ocp::DynamicsModel& model,
                                         Eigen::VectorXd parameters,
                                         const ContinuousConstraint* continuous,
                                         bool allow_fixed, bool* fixed);

}  // namespace vertiplan::transcription::detail
