#pragma once

#include <Eigen/Dense>

#include "solver/ocp/dynamics_model.h"

namespace vertiplan::testing {

// xdot = A x + B u, for exactness tests.
class LinearModel final : public ocp::ModelBase<LinearModel> {
 public:
  LinearModel(Eigen::MatrixXd A, Eigen::MatrixXd B)
      : A_(std::move(A)), B_(std::move(B)) {}
  std::string_view name() const override { return "linear"; }
  int num_states() const override { return static_cast<int>(A_.rows()); }
  int num_controls() const override { return static_cast<int>(B_.cols()); }
  std::vector<std::string> state_names() const override {
    std::vector<std::string> n;
    for (int i = 0; i < num_states(); ++i) n.push_back("x" + std::to_string(i));
    return n;
  }
  std::vector<std::string> control_names() const override {
    std::vector<std::string> n;
    for (int i = 0; i < num_controls(); ++i) {
      n.push_back("u" + std::to_string(i));
    }
    return n;
  }
  template <class S, class X, class U, class P, class O>
  void Dynamics(const X& x, const U& u, const P&, O& xdot) const {
    for (int r = 0; r < num_states(); ++r) {
      S acc = S(0.0);
      for (int c = 0; c < num_states(); ++c) {
        if (A_(r, c) != 0.0) acc += A_(r, c) * S(x[c]);
      }
      for (int c = 0; c < num_controls(); ++c) {
        if (B_(r, c) != 0.0) acc += B_(r, c) * S(u[c]);
      }
      xdot[r] = acc;
    }
  }

 private:
  Eigen::MatrixXd A_, B_;
};

}  // namespace vertiplan::testing
