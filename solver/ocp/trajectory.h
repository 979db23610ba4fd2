#pragma once

#include <Eigen/Dense>
#include <string>
#include <vector>

namespace vertiplan::ocp {

struct MultiPhaseProblem;

// How controls vary between nodes; verification re-integrates accordingly.
enum class ControlInterpolation {
  kPiecewiseLinear,    // trapezoidal and first-order hold
  kPiecewiseConstant,  // zero-order hold
  kHermiteSimpson,     // quadratic through node, midpoint (u_mid), node
};

// Nodes of one phase: t (physical time, increasing), x (nx x nodes),
// u (nu x nodes), u_mid (nu x (nodes-1), Hermite-Simpson only).
struct PhaseTrajectory {
  Eigen::VectorXd t;
  Eigen::MatrixXd x;
  Eigen::MatrixXd u;
  Eigen::MatrixXd u_mid;

  int num_nodes() const { return static_cast<int>(t.size()); }
  double start_time() const { return t.size() ? t[0] : 0.0; }
  double end_time() const { return t.size() ? t[t.size() - 1] : 0.0; }
  double duration() const { return end_time() - start_time(); }
  // Control at time t in [start_time, end_time] under the interpolation.
  void ControlAt(double time, ControlInterpolation interpolation,
                 Eigen::Ref<Eigen::VectorXd> out) const;
  // States linearly interpolated at time t (for plotting and re-meshing).
  void StateAt(double time, Eigen::Ref<Eigen::VectorXd> out) const;
};

struct Trajectory {
  std::vector<PhaseTrajectory> phases;
  ControlInterpolation control_interpolation =
      ControlInterpolation::kPiecewiseLinear;

  int num_phases() const { return static_cast<int>(phases.size()); }
  // Empty when the shapes agree with the problem; otherwise the first
  // mismatch.
  std::string Validate(const MultiPhaseProblem& problem) const;
};

}  // namespace vertiplan::ocp
