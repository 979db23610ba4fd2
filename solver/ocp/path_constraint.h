#pragma once

#include <Eigen/Dense>
#include <string>

#include "solver/ocp/autodiff.h"
#include "solver/ocp/dynamics_model.h"

namespace vertiplan::ocp {

// Convex, enforced at every node: lower <= Cx x + Cu u <= upper
// (+-infinity for a one-sided row).
struct LinearPathConstraint {
  std::string name;
  Eigen::MatrixXd Cx;  // rows x nx
  Eigen::MatrixXd Cu;  // rows x nu
  Eigen::VectorXd lower, upper;
  int rows() const { return static_cast<int>(lower.size()); }
};

// Convex, enforced at every node: || Ax x + Au u + a ||_2 <= cx'x + cu'u + d.
struct SocPathConstraint {
  std::string name;
  Eigen::MatrixXd Ax;  // k x nx
  Eigen::MatrixXd Au;  // k x nu
  Eigen::VectorXd a;   // k
  Eigen::VectorXd cx;  // nx
  Eigen::VectorXd cu;  // nu
  double d = 0.0;
  int dim() const { return static_cast<int>(a.size()); }
};

// Nonconvex g(x, u, p) in [lower, upper], linearised by SCP and exact in NLP.
class NonconvexPathConstraint {
 public:
  virtual ~NonconvexPathConstraint() = default;
  virtual std::string_view name() const = 0;
  virtual int size() const = 0;
  virtual Eigen::VectorXd lower() const = 0;
  virtual Eigen::VectorXd upper() const = 0;
  virtual void Evaluate(ConstVectorRef x, ConstVectorRef u, ConstVectorRef p,
                        VectorRef g) const = 0;
  virtual void Evaluate(const Ad1Vector& x, const Ad1Vector& u,
                        const Ad1Vector& p, Ad1Vector& g) const = 0;
  virtual void Evaluate(const Ad2Vector& x, const Ad2Vector& u,
                        const Ad2Vector& p, Ad2Vector& g) const = 0;
};

}  // namespace vertiplan::ocp
