#include "solver/ocp/trajectory.h"

#include <algorithm>

#include "solver/ocp/multi_phase_problem.h"

namespace vertiplan::ocp {
namespace {

// Index k of the interval [t_k, t_{k+1}] holding time, and the fraction.
int Locate(const Eigen::VectorXd& t, double time, double* frac) {
  const int n = static_cast<int>(t.size());
  if (n < 2) {
    *frac = 0.0;
    return 0;
  }
  const double* begin = t.data();
  int k =
      static_cast<int>(std::upper_bound(begin, begin + n, time) - begin) - 1;
  k = std::clamp(k, 0, n - 2);
  const double h = t[k + 1] - t[k];
  *frac = h > 0.0 ? std::clamp((time - t[k]) / h, 0.0, 1.0) : 0.0;
  return k;
}

}  // namespace

void PhaseTrajectory::ControlAt(double time, ControlInterpolation interpolation,
                                Eigen::Ref<Eigen::VectorXd> out) const {
  if (num_nodes() == 1) {
    out = u.col(0);
    return;
  }
  double s = 0.0;
  const int k = Locate(t, time, &s);
  switch (interpolation) {
    case ControlInterpolation::kPiecewiseConstant:
      out = s >= 1.0 ? u.col(k + 1) : u.col(k);
      return;
    case ControlInterpolation::kHermiteSimpson:
      if (u_mid.cols() == num_nodes() - 1) {
        // Lagrange quadratic through (0, u_k), (1/2, u_mid), (1, u_k+1).
        const double l0 = 2.0 * (s - 0.5) * (s - 1.0);
        const double l1 = -4.0 * s * (s - 1.0);
        const double l2 = 2.0 * s * (s - 0.5);
        out = l0 * u.col(k) + l1 * u_mid.col(k) + l2 * u.col(k + 1);
        return;
      }
      [[fallthrough]];
    case ControlInterpolation::kPiecewiseLinear:
      out = (1.0 - s) * u.col(k) + s * u.col(k + 1);
      return;
  }
}

void PhaseTrajectory::StateAt(double time,
                              Eigen::Ref<Eigen::VectorXd> out) const {
  if (num_nodes() == 1) {
    out = x.col(0);
    return;
  }
  double s = 0.0;
  const int k = Locate(t, time, &s);
  out = (1.0 - s) * x.col(k) + s * x.col(k + 1);
}

std::string Trajectory::Validate(const MultiPhaseProblem& problem) const {
  if (num_phases() != problem.num_phases()) {
    return "phases: count differs from the problem";
  }
  for (int p = 0; p < num_phases(); ++p) {
    const PhaseTrajectory& ph = phases[p];
    const std::string f = "phases[" + std::to_string(p) + "]";
    const int n = ph.num_nodes();
    if (n < 2) return f + ".t: need at least two nodes";
    if (ph.x.rows() != problem.phases[p].num_states() || ph.x.cols() != n) {
      return f + ".x: must be nx x nodes";
    }
    if (ph.u.rows() != problem.phases[p].num_controls() || ph.u.cols() != n) {
      return f + ".u: must be nu x nodes";
    }
    for (int k = 1; k < n; ++k) {
      if (!(ph.t[k] > ph.t[k - 1])) return f + ".t: must increase strictly";
    }
  }
  return "";
}

}  // namespace vertiplan::ocp
