#include "solver/verify/rk45.h"

#include <algorithm>
#include <cmath>

namespace vertiplan::verify {

void IntegrateRk45(const Rhs& rhs, double t0, double t1, Eigen::VectorXd& x,
                   double& h, const Rk45Options& o, Rk45Stats* st) {
  // Dormand-Prince coefficients.
  constexpr double c2 = 1.0 / 5, c3 = 3.0 / 10, c4 = 4.0 / 5, c5 = 8.0 / 9;
  constexpr double a21 = 1.0 / 5;
  constexpr double a31 = 3.0 / 40, a32 = 9.0 / 40;
  constexpr double a41 = 44.0 / 45, a42 = -56.0 / 15, a43 = 32.0 / 9;
  constexpr double a51 = 19372.0 / 6561, a52 = -25360.0 / 2187,
                   a53 = 64448.0 / 6561, a54 = -212.0 / 729;
  constexpr double a61 = 9017.0 / 3168, a62 = -355.0 / 33, a63 = 46732.0 / 5247,
                   a64 = 49.0 / 176, a65 = -5103.0 / 18656;
  constexpr double b1 = 35.0 / 384, b3 = 500.0 / 1113, b4 = 125.0 / 192,
                   b5 = -2187.0 / 6784, b6 = 11.0 / 84;
  constexpr double e1 = 71.0 / 57600, e3 = -71.0 / 16695, e4 = 71.0 / 1920,
                   e5 = -17253.0 / 339200, e6 = 22.0 / 525, e7 = -1.0 / 40;
  const int n = static_cast<int>(x.size());
  Eigen::VectorXd k1(n), k2(n), k3(n), k4(n), k5(n), k6(n), k7(n), y(n), xn(n),
      err(n);
  const double span = t1 - t0;
  if (span <= 0.0) return;
  if (!(h > 0.0)) h = o.initial_step;
  h = std::min(h, span);
  double t = t0;
  rhs(t, x, k1);
  ++st->evaluations;
  while (t < t1) {
    if (st->steps + st->rejected >= o.max_steps || h < 1e-14 * span) {
      st->ok = false;
      return;
    }
    const bool last = t + h >= t1;
    const double hh = last ? t1 - t : h;
    y = x + hh * a21 * k1;
    rhs(t + c2 * hh, y, k2);
    y = x + hh * (a31 * k1 + a32 * k2);
    rhs(t + c3 * hh, y, k3);
    y = x + hh * (a41 * k1 + a42 * k2 + a43 * k3);
    rhs(t + c4 * hh, y, k4);
    y = x + hh * (a51 * k1 + a52 * k2 + a53 * k3 + a54 * k4);
    rhs(t + c5 * hh, y, k5);
    y = x + hh * (a61 * k1 + a62 * k2 + a63 * k3 + a64 * k4 + a65 * k5);
    rhs(t + hh, y, k6);
    xn = x + hh * (b1 * k1 + b3 * k3 + b4 * k4 + b5 * k5 + b6 * k6);
    rhs(t + hh, xn, k7);
    st->evaluations += 6;
    err = hh * (e1 * k1 + e3 * k3 + e4 * k4 + e5 * k5 + e6 * k6 + e7 * k7);
    double en = 0.0;
    for (int i = 0; i < n; ++i) {
      const double atol = o.atol.size() == n ? o.atol[i] : 1e-11;
      const double sc =
          atol + o.rtol * std::max(std::abs(x[i]), std::abs(xn[i]));
      en = std::max(en, std::abs(err[i]) / sc);
    }
    if (en <= 1.0) {
      t = last ? t1 : t + hh;
      x = xn;
      k1 = k7;
      ++st->steps;
      if (!last) {
        h = hh * std::min(5.0, 0.9 * std::pow(std::max(en, 1e-10), -0.2));
      }
    } else {
      ++st->rejected;
      h = hh * std::max(0.1, 0.9 * std::pow(en, -0.2));
    }
  }
}

}  // namespace vertiplan::verify
