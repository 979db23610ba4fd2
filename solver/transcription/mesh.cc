#include "solver/transcription/mesh.h"

namespace vertiplan::transcription {

Mesh Mesh::Uniform(const std::vector<int>& segments) {
  Mesh m;
  for (int n : segments) {
    m.tau.push_back(Eigen::VectorXd::LinSpaced(n + 1, 0.0, 1.0));
  }
  return m;
}

std::string Mesh::Validate() const {
  for (int p = 0; p < num_phases(); ++p) {
    const Eigen::VectorXd& t = tau[p];
    const std::string f = "mesh.tau[" + std::to_string(p) + "]";
    if (t.size() < 2) return f + ": need at least 2 nodes";
    if (t[0] != 0.0 || t[t.size() - 1] != 1.0) {
      return f + ": must start at 0 and end at 1";
    }
    for (int k = 1; k < t.size(); ++k) {
      if (!(t[k] > t[k - 1])) return f + ": must increase strictly";
    }
  }
  return "";
}

}  // namespace vertiplan::transcription
