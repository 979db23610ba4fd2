#include "solver/ocp/dynamics_model.h"

namespace vertiplan::ocp {

void DynamicsModel::Linearize(ConstVectorRef x, ConstVectorRef u,
                              ConstVectorRef p, VectorRef f, MatrixRef A,
                              MatrixRef B) const {
  const int nx = num_states();
  const int nu = num_controls();
  const int n = nx + nu;
  Ad1Vector xa(nx), ua(nu), pa(p.size()), out(nx);
  for (int i = 0; i < nx; ++i) {
    xa[i] = Ad1(x[i], Eigen::VectorXd::Unit(n, i));
  }
  for (int i = 0; i < nu; ++i) {
    ua[i] = Ad1(u[i], Eigen::VectorXd::Unit(n, nx + i));
  }
  for (int i = 0; i < p.size(); ++i) {
    pa[i] = Ad1(p[i], Eigen::VectorXd::Zero(n));
  }
  Evaluate(xa, ua, pa, out);
  for (int r = 0; r < nx; ++r) {
    f[r] = out[r].value();
    const auto& d = out[r].derivatives();
    for (int c = 0; c < n; ++c) {
      const double v = d.size() == n ? d[c] : 0.0;
      if (c < nx) {
        A(r, c) = v;
      } else {
        B(r, c - nx) = v;
      }
    }
  }
}

}  // namespace vertiplan::ocp
