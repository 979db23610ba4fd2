#pragma once

#include <Eigen/Dense>

#include "solver/ocp/autodiff.h"
#include "solver/ocp/dynamics_model.h"

namespace vertiplan::ocp {

// L = 0.5 z'Wz + w'z + c with z = [x; u]; W symmetric positive semidefinite.
struct QuadraticForm {
  Eigen::MatrixXd W;
  Eigen::VectorXd w;
  double c = 0.0;
};

// Lagrange integrand L(x, u, p) per unit of physical time. Phase cost is the
// integral of L over the phase.
class RunningCost {
 public:
  virtual ~RunningCost() = default;
  virtual double Evaluate(ConstVectorRef x, ConstVectorRef u,
                          ConstVectorRef p) const = 0;
  virtual Ad1 Evaluate(const Ad1Vector& x, const Ad1Vector& u,
                       const Ad1Vector& p) const = 0;
  virtual Ad2 Evaluate(const Ad2Vector& x, const Ad2Vector& u,
                       const Ad2Vector& p) const = 0;
  // The convex quadratic form when L is one (SCP keeps it exact in the
  // subproblem); nullptr for a general (to be linearised) integrand.
  virtual const QuadraticForm* quadratic() const { return nullptr; }
};

// A convex quadratic running cost.
class QuadraticRunningCost final : public RunningCost {
 public:
  explicit QuadraticRunningCost(QuadraticForm form) : form_(std::move(form)) {}
  double Evaluate(ConstVectorRef x, ConstVectorRef u,
                  ConstVectorRef p) const override {
    return Eval<double>(x, u);
  }
  Ad1 Evaluate(const Ad1Vector& x, const Ad1Vector& u,
               const Ad1Vector& p) const override {
    return Eval<Ad1>(x, u);
  }
  Ad2 Evaluate(const Ad2Vector& x, const Ad2Vector& u,
               const Ad2Vector& p) const override {
    return Eval<Ad2>(x, u);
  }
  const QuadraticForm* quadratic() const override { return &form_; }

 private:
  template <class S, class X, class U>
  S Eval(const X& x, const U& u) const {
    const int nx = static_cast<int>(x.size());
    const int n = static_cast<int>(form_.w.size());
    S out = S(form_.c);
    for (int i = 0; i < n; ++i) {
      const S zi = i < nx ? S(x[i]) : S(u[i - nx]);
      if (form_.w[i] != 0.0) out += form_.w[i] * zi;
      for (int j = 0; j < n; ++j) {
        if (form_.W(i, j) == 0.0) continue;
        const S zj = j < nx ? S(x[j]) : S(u[j - nx]);
        out += 0.5 * form_.W(i, j) * zi * zj;
      }
    }
    return out;
  }
  QuadraticForm form_;
};

// Mayer term, linear: c_x' x(t_f) + c_t * duration. (Nonlinear terminal costs
// are not representable yet.)
struct MayerCost {
  Eigen::VectorXd final_state_weights;  // empty: none
  double duration_weight = 0.0;
};

}  // namespace vertiplan::ocp
