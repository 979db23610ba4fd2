#pragma once

#include <string>
#include <vector>

namespace vertiplan::transcription {

// Intervals of one phase as fractions of its duration (they sum to 1).
struct PhaseMesh {
  std::vector<double> fractions;

  static PhaseMesh Uniform(int intervals);
  int num_intervals() const { return static_cast<int>(fractions.size()); }
  // Start of each interval in [0, 1], plus the final 1 (size intervals + 1).
  std::vector<double> Breakpoints() const;
  // Interval k split into pieces[k] equal parts (pieces[k] >= 1).
  PhaseMesh Split(const std::vector<int>& pieces) const;
  std::string Validate() const;
};

}  // namespace vertiplan::transcription
