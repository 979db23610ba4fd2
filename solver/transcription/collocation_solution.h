#pragma once

#include <vector>

#include <Eigen/Dense>

#include "solver/transcription/collocation_mesh.h"
#include "solver/transcription/collocation_scheme.h"

namespace vertiplan::transcription {

// A transcribed solution: values on every grid point of every phase (for
// Hermite-Simpson the midpoints are grid points too), and the interpolants the
// scheme implies between them.
struct CollocationPhaseSolution {
  double t0 = 0.0;
  double duration = 0.0;
  PhaseMesh mesh;
  std::vector<double> tau;  // grid positions in [0, 1]
  Eigen::MatrixXd x;        // nx x points
  Eigen::MatrixXd u;        // nu x points
  Eigen::MatrixXd f;        // dynamics at the grid points, nx x points

  double t(int point) const { return t0 + duration * tau[point]; }
  int num_points() const { return static_cast<int>(tau.size()); }
};

struct CollocationSolution {
  CollocationScheme scheme = CollocationScheme::kHermiteSimpson;
  std::vector<CollocationPhaseSolution> phases;

  // Interpolated state and control of phase p at s in [0, 1] of its duration.
  void Sample(int p, double s, Eigen::Ref<Eigen::VectorXd> x,
              Eigen::Ref<Eigen::VectorXd> u) const;
  // Same, on interval k of phase p at local position r in [0, 1].
  void SampleInterval(int p, int k, double r, Eigen::Ref<Eigen::VectorXd> x,
                      Eigen::Ref<Eigen::VectorXd> u) const;
  double final_time() const {
    return phases.empty() ? 0.0 : phases.back().t0 + phases.back().duration;
  }
};

}  // namespace vertiplan::transcription
