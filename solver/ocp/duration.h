#pragma once

namespace vertiplan::ocp {

// Phase duration in seconds: fixed when lower == upper, else free in
// [lower, upper]. guess seeds the initial trajectory.
struct Duration {
  double lower = 0.0;
  double upper = 0.0;
  double guess = 0.0;

  static Duration Fixed(double value) { return {value, value, value}; }
  static Duration Free(double lower, double upper, double guess) {
    return {lower, upper, guess};
  }
  bool is_fixed() const { return lower == upper; }
};

}  // namespace vertiplan::ocp
