#pragma once

#include <Eigen/Dense>
#include <vector>

#include "solver/ocp/autodiff.h"

namespace vertiplan::transcription {

// The per-node functions of one phase, evaluated at z = [x; u]:
//   out = [ f(x, u) (nx) ; L(x, u) (1) ; g(x, u) (ng) ]
// f is the dynamics x' = f, L the Lagrange integrand (0 if the phase has none),
// g the path constraints. Dynamics are autonomous (time enters only through the
// phase duration). Every overload must compute the same function: the double
// one gives values, Ad1 exact Jacobians, Ad2 exact Hessians.
class NodeFunctions {
 public:
  virtual ~NodeFunctions() = default;
  virtual int num_states() const = 0;
  virtual int num_controls() const = 0;
  virtual int num_path() const = 0;
  int num_outputs() const { return num_states() + 1 + num_path(); }
  virtual void Evaluate(const Eigen::VectorXd& z,
                        Eigen::VectorXd& out) const = 0;
  virtual void Evaluate(const ocp::Ad1Vector& z, ocp::Ad1Vector& out) const = 0;
  virtual void Evaluate(const ocp::Ad2Vector& z, ocp::Ad2Vector& out) const = 0;
  // h (resized to nz x nz, nz = nx + nu) = the Hessian of w' out at z
  // (w has num_outputs() entries) in the rows and columns `cols` (zero
  // elsewhere), exact, by forward-over-reverse mode, when every part of the
  // functions can be taped; false (h untouched) otherwise.
  virtual bool WeightedHessian(const double* /*z*/, const double* /*w*/,
                               const std::vector<int>& /*cols*/,
                               Eigen::MatrixXd& /*h*/) const {
    return false;
  }
};

// A Mayer term of one phase, phi(e) with e = [x(t0); x(tf); duration].
class EndpointFunction {
 public:
  virtual ~EndpointFunction() = default;
  virtual int num_states() const = 0;
  virtual double Evaluate(const Eigen::VectorXd& e) const = 0;
  virtual ocp::Ad1 Evaluate(const ocp::Ad1Vector& e) const = 0;
  virtual ocp::Ad2 Evaluate(const ocp::Ad2Vector& e) const = 0;
};

// Adapters so a model is written once as a template on the scalar:
//   struct Impl { template <class S> void operator()(const
//   Eigen::Matrix<S,-1,1>& z,
//                                                    Eigen::Matrix<S,-1,1>&
//                                                    out) const; };
template <class Impl>
class NodeFunctionsOf final : public NodeFunctions {
 public:
  NodeFunctionsOf(Impl impl, int nx, int nu, int ng)
      : impl_(std::move(impl)), nx_(nx), nu_(nu), ng_(ng) {}
  int num_states() const override { return nx_; }
  int num_controls() const override { return nu_; }
  int num_path() const override { return ng_; }
  void Evaluate(const Eigen::VectorXd& z, Eigen::VectorXd& out) const override {
    impl_(z, out);
  }
  void Evaluate(const ocp::Ad1Vector& z, ocp::Ad1Vector& out) const override {
    impl_(z, out);
  }
  void Evaluate(const ocp::Ad2Vector& z, ocp::Ad2Vector& out) const override {
    impl_(z, out);
  }

 private:
  Impl impl_;
  int nx_, nu_, ng_;
};

//   struct Impl { template <class S> S operator()(const Eigen::Matrix<S,-1,1>&
//   e) const; };
template <class Impl>
class EndpointFunctionOf final : public EndpointFunction {
 public:
  EndpointFunctionOf(Impl impl, int nx) : impl_(std::move(impl)), nx_(nx) {}
  int num_states() const override { return nx_; }
  double Evaluate(const Eigen::VectorXd& e) const override { return impl_(e); }
  ocp::Ad1 Evaluate(const ocp::Ad1Vector& e) const override { return impl_(e); }
  ocp::Ad2 Evaluate(const ocp::Ad2Vector& e) const override { return impl_(e); }

 private:
  Impl impl_;
  int nx_;
};

}  // namespace vertiplan::transcription
