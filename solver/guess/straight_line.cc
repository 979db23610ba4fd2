#include "solver/guess/straight_line.h"

namespace vertiplan::guess {

ocp::Trajectory StraightLine(const ocp::MultiPhaseProblem& problem,
                             const std::vector<PhaseEnds>& ends,
                             const std::vector<int>& nodes) {
  ocp::Trajectory out;
  out.control_interpolation = ocp::ControlInterpolation::kPiecewiseLinear;
  double t0 = problem.initial_time;
  for (size_t p = 0; p < ends.size(); ++p) {
    const PhaseEnds& e = ends[p];
    const int n = nodes[p];
    ocp::PhaseTrajectory ph;
    ph.t = Eigen::VectorXd::LinSpaced(n, t0, t0 + e.duration);
    ph.x.resize(e.start_state.size(), n);
    ph.u.resize(e.control.size(), n);
    for (int k = 0; k < n; ++k) {
      const double s = n > 1 ? static_cast<double>(k) / (n - 1) : 0.0;
      ph.x.col(k) = (1.0 - s) * e.start_state + s * e.end_state;
      ph.u.col(k) = e.control;
    }
    out.phases.push_back(std::move(ph));
    t0 += e.duration;
  }
  return out;
}

}  // namespace vertiplan::guess
