#include "solver/nlp/dormand_prince.h"

#include <algorithm>
#include <cmath>

namespace vertiplan::nlp {

bool IntegrateDormandPrince(const OdeFunction& f, double t0, double t1,
                            Eigen::VectorXd& x,
                            const DormandPrinceSettings& s) {
  const double span = t1 - t0;
  if (span == 0.0) return true;
  const double dir = span > 0 ? 1.0 : -1.0;
  const int n = static_cast<int>(x.size());
  Eigen::VectorXd k1(n), k2(n), k3(n), k4(n), k5(n), k6(n), k7(n), y(n), y5(n),
      err(n);
  double t = t0, h = span / 100.0;
  f(t, x, k1);
  for (int step = 0; step < s.max_steps; ++step) {
    if (dir * (t + h - t1) > 0) h = t1 - t;
    y = x + h * (1.0 / 5) * k1;
    f(t + h / 5, y, k2);
    y = x + h * (3.0 / 40 * k1 + 9.0 / 40 * k2);
    f(t + 3 * h / 10, y, k3);
    y = x + h * (44.0 / 45 * k1 - 56.0 / 15 * k2 + 32.0 / 9 * k3);
    f(t + 4 * h / 5, y, k4);
    y = x + h * (19372.0 / 6561 * k1 - 25360.0 / 2187 * k2 +
                 64448.0 / 6561 * k3 - 212.0 / 729 * k4);
    f(t + 8 * h / 9, y, k5);
    y = x + h * (9017.0 / 3168 * k1 - 355.0 / 33 * k2 + 46732.0 / 5247 * k3 +
                 49.0 / 176 * k4 - 5103.0 / 18656 * k5);
    f(t + h, y, k6);
    y5 = x + h * (35.0 / 384 * k1 + 500.0 / 1113 * k3 + 125.0 / 192 * k4 -
                  2187.0 / 6784 * k5 + 11.0 / 84 * k6);
    f(t + h, y5, k7);
    err = h * (71.0 / 57600 * k1 - 71.0 / 16695 * k3 + 71.0 / 1920 * k4 -
               17253.0 / 339200 * k5 + 22.0 / 525 * k6 - 1.0 / 40 * k7);
    double e = 0.0;
    for (int i = 0; i < n; ++i) {
      const double sc =
          s.atol + s.rtol * std::max(std::abs(x[i]), std::abs(y5[i]));
      e = std::max(e, std::abs(err[i]) / sc);
    }
    if (e <= 1.0 || std::abs(h) < 1e-14 * std::abs(span)) {
      t += h;
      x = y5;
      k1 = k7;  // first same as last
      if (dir * (t - t1) >= 0) return true;
    }
    const double factor =
        e > 0 ? std::clamp(0.9 * std::pow(e, -0.2), 0.2, 5.0) : 5.0;
    h *= factor;
    if (std::abs(h) < 1e-15 * std::abs(span)) return false;
  }
  return false;
}

}  // namespace vertiplan::nlp
