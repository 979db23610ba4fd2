#pragma once

#include <functional>

#include <Eigen/Dense>

namespace vertiplan::nlp {

// Adaptive Dormand-Prince 5(4) for x' = f(t, x) from t0 to t1 (in place on x).
// Error per step: |e_i| <= atol + rtol |x_i|. Returns false if the step size
// underflows or max_steps is exceeded.
struct DormandPrinceSettings {
  double rtol = 1e-10;
  double atol = 1e-10;
  int max_steps = 100000;
};

using OdeFunction = std::function<void(double t, const Eigen::VectorXd& x,
                                       Eigen::VectorXd& xdot)>;

bool IntegrateDormandPrince(const OdeFunction& f, double t0, double t1,
                            Eigen::VectorXd& x,
                            const DormandPrinceSettings& settings = {});

}  // namespace vertiplan::nlp
