#include "solver/guess/ramp_hold_ramp.h"

#include <algorithm>
#include <cmath>

namespace vertiplan::guess {
namespace {

// Piecewise-linear velocity v(s), s in [0, 1] of a phase of duration T:
// v0 -> vc over [0, fa], vc until 1 - fd, vc -> v1 over [1 - fd, 1].
struct Profile {
  double v0, vc, v1, fa, fd;
  double Velocity(double s) const {
    if (s < fa) return v0 + (vc - v0) * s / fa;
    if (s > 1.0 - fd) return vc + (v1 - vc) * (s - (1.0 - fd)) / fd;
    return vc;
  }
  // Integral of v over [0, s] (in units of T).
  double Distance(double s) const {
    const double a = std::min(s, fa);
    double d = v0 * a + 0.5 * (vc - v0) * a * a / fa;
    if (s > fa) d += vc * (std::min(s, 1.0 - fd) - fa);
    if (s > 1.0 - fd) {
      const double b = s - (1.0 - fd);
      d += vc * b + 0.5 * (v1 - vc) * b * b / fd;
    }
    return d;
  }
};

Profile Solve(double v0, double v1, double displacement, double T, double accel,
              double min_frac) {
  Profile pr{v0, displacement / T, v1, 0.25, 0.25};
  for (int it = 0; it < 5; ++it) {
    pr.fa = std::clamp(std::abs(pr.vc - v0) / accel / T, min_frac, 0.25);
    pr.fd = std::clamp(std::abs(pr.vc - v1) / accel / T, min_frac, 0.25);
    pr.vc = (displacement / T - 0.5 * pr.fa * v0 - 0.5 * pr.fd * v1) /
            (1.0 - 0.5 * pr.fa - 0.5 * pr.fd);
  }
  return pr;
}

}  // namespace

ocp::Trajectory RampHoldRamp(
    const ocp::MultiPhaseProblem& problem, const std::vector<PhaseEnds>& ends,
    const std::vector<int>& nodes,
    const std::vector<std::pair<int, int>>& position_velocity,
    double ramp_accel, double min_ramp_fraction) {
  ocp::Trajectory out = StraightLine(problem, ends, nodes);
  for (size_t p = 0; p < ends.size(); ++p) {
    const PhaseEnds& e = ends[p];
    ocp::PhaseTrajectory& ph = out.phases[p];
    const int n = ph.num_nodes();
    const double T = e.duration;
    for (auto [ip, iv] : position_velocity) {
      const Profile pr = Solve(e.start_state[iv], e.end_state[iv],
                               e.end_state[ip] - e.start_state[ip], T,
                               ramp_accel, min_ramp_fraction);
      for (int k = 0; k < n; ++k) {
        const double s = n > 1 ? static_cast<double>(k) / (n - 1) : 0.0;
        ph.x(ip, k) = e.start_state[ip] + T * pr.Distance(s);
        ph.x(iv, k) = pr.Velocity(s);
      }
    }
  }
  return out;
}

}  // namespace vertiplan::guess
