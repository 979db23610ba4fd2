#include "solver/transcription/collocation_mesh.h"

#include <cmath>

namespace vertiplan::transcription {

PhaseMesh PhaseMesh::Uniform(int intervals) {
  PhaseMesh m;
  m.fractions.assign(intervals > 0 ? intervals : 0,
                     intervals > 0 ? 1.0 / intervals : 0.0);
  return m;
}

std::vector<double> PhaseMesh::Breakpoints() const {
  std::vector<double> b(fractions.size() + 1, 0.0);
  for (size_t k = 0; k < fractions.size(); ++k) b[k + 1] = b[k] + fractions[k];
  b.back() = 1.0;
  return b;
}

PhaseMesh PhaseMesh::Split(const std::vector<int>& pieces) const {
  PhaseMesh m;
  for (size_t k = 0; k < fractions.size(); ++k) {
    const int n = k < pieces.size() && pieces[k] > 1 ? pieces[k] : 1;
    for (int i = 0; i < n; ++i) m.fractions.push_back(fractions[k] / n);
  }
  return m;
}

std::string PhaseMesh::Validate() const {
  if (fractions.empty()) return "mesh.fractions: at least one interval";
  double sum = 0.0;
  for (double f : fractions) {
    if (!(f > 0.0)) return "mesh.fractions: every interval must be > 0";
    sum += f;
  }
  if (std::abs(sum - 1.0) > 1e-9) return "mesh.fractions: must sum to 1";
  return "";
}

}  // namespace vertiplan::transcription
