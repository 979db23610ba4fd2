#pragma once

#include <Eigen/Dense>
#include <string>
#include <vector>

namespace vertiplan::transcription {

// Normalised node positions tau in [0, 1] per phase (tau_0 = 0, tau_N = 1,
// strictly increasing). Physical time t = t0 + sigma * tau, sigma the phase
// duration (time dilation, eq. 51 of the cruise/descent paper).
struct Mesh {
  std::vector<Eigen::VectorXd> tau;

  // N segments (N + 1 nodes) per phase, uniform.
  static Mesh Uniform(const std::vector<int>& segments);
  int num_phases() const { return static_cast<int>(tau.size()); }
  int num_nodes(int phase) const { return static_cast<int>(tau[phase].size()); }
  // Empty when valid; otherwise names the phase and the rule.
  std::string Validate() const;
};

}  // namespace vertiplan::transcription
