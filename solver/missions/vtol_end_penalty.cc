#include "solver/missions/vtol_end_penalty.h"

#include <algorithm>
#include <cmath>

namespace vertiplan::missions {
namespace {

double ValueOf(double v) { return v; }
double ValueOf(const ocp::Ad1& v) { return v.value(); }
double ValueOf(const ocp::Ad2& v) { return v.value().value(); }

}  // namespace

template <class S>
S VtolEndPenalty::Eval(const Eigen::Matrix<S, -1, 1>& e) const {
  using std::sqrt;
  // Start from a term that carries e's derivative vectors (nested AutoDiff
  // mis-sizes sums with constants): 0 * duration.
  S acc = 0.0 * e[2 * nx_];
  for (const VtolEndTarget& t : targets_) {
    S v;
    if (t.state == VtolEndTarget::kAirspeed) {
      const S& u = e[nx_ + models::kU];
      const S& vv = e[nx_ + models::kV];
      const S& w = e[nx_ + models::kW];
      v = sqrt(u * u + vv * vv + w * w + 1e-6);
    } else {
      v = e[nx_ + t.state];
    }
    const double val = ValueOf(v);
    if (val < t.lower) {
      const S d = (v - t.lower) / t.scale;
      acc = acc + d * d;
    } else if (val > t.upper) {
      const S d = (v - t.upper) / t.scale;
      acc = acc + d * d;
    }
  }
  return weight_ * acc;
}

double VtolEndPenalty::Evaluate(const Eigen::VectorXd& e) const {
  return Eval<double>(e);
}
ocp::Ad1 VtolEndPenalty::Evaluate(const ocp::Ad1Vector& e) const {
  return Eval<ocp::Ad1>(e);
}
ocp::Ad2 VtolEndPenalty::Evaluate(const ocp::Ad2Vector& e) const {
  return Eval<ocp::Ad2>(e);
}

double VtolEndPenalty::MaxScaledViolation(const Eigen::VectorXd& xf) const {
  double worst = 0.0;
  for (const VtolEndTarget& t : targets_) {
    const double v =
        t.state == VtolEndTarget::kAirspeed ? xf.head(3).norm() : xf[t.state];
    worst = std::max({worst, (t.lower - v) / t.scale, (v - t.upper) / t.scale});
  }
  return worst;
}

}  // namespace vertiplan::missions
