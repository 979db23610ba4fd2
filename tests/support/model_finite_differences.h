#pragma once

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>

#include "solver/ocp/dynamics_model.h"

namespace vertiplan::test_support {

// Central differences of a model's f about (x, u) with no parameters: the
// independent check of every analytic or AD Jacobian. Step 1e-6 relative.
inline void ModelFiniteDifferences(const ocp::DynamicsModel& m,
                                   const Eigen::VectorXd& x,
                                   const Eigen::VectorXd& u, Eigen::MatrixXd* A,
                                   Eigen::MatrixXd* B) {
  const Eigen::VectorXd p(0);
  const int nx = m.num_states(), nu = m.num_controls();
  A->resize(nx, nx);
  B->resize(nx, nu);
  Eigen::VectorXd fp(nx), fm(nx);
  for (int j = 0; j < nx + nu; ++j) {
    Eigen::VectorXd xp = x, xm = x, up = u, um = u;
    const double h = 1e-6 * std::max(1.0, std::abs(j < nx ? x[j] : u[j - nx]));
    if (j < nx) {
      xp[j] += h;
      xm[j] -= h;
    } else {
      up[j - nx] += h;
      um[j - nx] -= h;
    }
    m.Evaluate(xp, up, p, fp);
    m.Evaluate(xm, um, p, fm);
    const Eigen::VectorXd col = (fp - fm) / (2 * h);
    if (j < nx) {
      A->col(j) = col;
    } else {
      B->col(j - nx) = col;
    }
  }
}

}  // namespace vertiplan::test_support
