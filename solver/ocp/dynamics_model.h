#pragma once

#include <Eigen/Dense>
#include <string>
#include <string_view>
#include <vector>

#include "solver/ocp/autodiff.h"

namespace vertiplan::ocp {

using ConstVectorRef = Eigen::Ref<const Eigen::VectorXd>;
using VectorRef = Eigen::Ref<Eigen::VectorXd>;
using MatrixRef = Eigen::Ref<Eigen::MatrixXd>;

// xdot = f(x, u, p) in physical time. x: states, u: controls, p: static
// parameters of the phase (size num_parameters(), usually 0). Every model is
// evaluable on double and on the forward-mode scalars Ad1/Ad2 so that the SCP
// (Jacobians) and the NLP (Jacobians and Hessians) share one set of equations.
class DynamicsModel {
 public:
  virtual ~DynamicsModel() = default;

  virtual std::string_view name() const = 0;
  virtual int num_states() const = 0;
  virtual int num_controls() const = 0;
  virtual int num_parameters() const { return 0; }
  virtual std::vector<std::string> state_names() const = 0;
  virtual std::vector<std::string> control_names() const = 0;

  // xdot must be pre-sized to num_states().
  virtual void Evaluate(ConstVectorRef x, ConstVectorRef u, ConstVectorRef p,
                        VectorRef xdot) const = 0;
  virtual void Evaluate(const Ad1Vector& x, const Ad1Vector& u,
                        const Ad1Vector& p, Ad1Vector& xdot) const = 0;
  virtual void Evaluate(const Ad2Vector& x, const Ad2Vector& u,
                        const Ad2Vector& p, Ad2Vector& xdot) const = 0;

  // f, A = df/dx (nx x nx), B = df/du (nx x nu), all pre-sized. The default
  // uses Ad1 (allocates); models on a hot path override it analytically.
  virtual void Linearize(ConstVectorRef x, ConstVectorRef u, ConstVectorRef p,
                         VectorRef f, MatrixRef A, MatrixRef B) const;

  // Structural nonzeros of A (nx x nx) and B (nx x nu), 1 where an entry
  // may be nonzero anywhere. Default: dense. Lets transcriptions keep a fixed,
  // lean sparsity pattern.
  virtual void JacobianPattern(Eigen::Ref<Eigen::MatrixXi> A,
                               Eigen::Ref<Eigen::MatrixXi> B) const {
    A.setOnes();
    B.setOnes();
  }
};

// Implements the three Evaluate overloads from one template
//   template <class S, class X, class U, class P, class O>
//   void Dynamics(const X& x, const U& u, const P& p, O& xdot) const;
// in Derived, where the element type of X, U, P, O is S.
template <class Derived>
class ModelBase : public DynamicsModel {
 public:
  void Evaluate(ConstVectorRef x, ConstVectorRef u, ConstVectorRef p,
                VectorRef xdot) const final {
    self().template Dynamics<double>(x, u, p, xdot);
  }
  void Evaluate(const Ad1Vector& x, const Ad1Vector& u, const Ad1Vector& p,
                Ad1Vector& xdot) const final {
    self().template Dynamics<Ad1>(x, u, p, xdot);
  }
  void Evaluate(const Ad2Vector& x, const Ad2Vector& u, const Ad2Vector& p,
                Ad2Vector& xdot) const final {
    self().template Dynamics<Ad2>(x, u, p, xdot);
  }

 private:
  const Derived& self() const { return static_cast<const Derived&>(*this); }
};

}  // namespace vertiplan::ocp
